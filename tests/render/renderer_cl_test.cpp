// The renderer across frames: every frame equals a fresh single-frame render
// of its camera; a working set that fits the budgets is read and uploaded
// once; read-ahead stays within --host-mem; hidden blocks are still not read.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "render/scene/camera_path.h"
#include "render/check/reference_renderer.h"
#include "render/opencl/renderer.h"
#include "support/scenes.h"
#include "support/test_device.h"
#include "util/error.h"

namespace clvr {
namespace {

TEST(Renderer, TurntableFramesEqualFreshRendersAndLaterFramesReadNothing) {
  auto src = test::fieldVolume("marschner-lobb", 96, DType::U8, 16);
  RenderSettings s = test::baseSettings(64, 64);
  s.partition = "uniform:32";  // 27 blocks; the default budget holds them all
  const std::vector<CameraSpec> cams = turntable(s.camera, 4);
  Renderer renderer({src.get()}, test::testDevice(), s);
  for (size_t k = 0; k < cams.size(); ++k) {
    RenderStats st, fresh_st;
    const ImageRGBA img = renderer.render(cams[k], &st);
    RenderSettings fs = s;
    fs.camera = cams[k];
    const ImageRGBA fresh = renderOpenCL(*src, test::testDevice(), fs, &fresh_st);
    const float d = maxAbsDifference(img, fresh);
    std::printf("  frame %zu: max |frame - fresh render| = %.3g; read %llu, uploaded %llu bytes, %d blocks\n", k, d,
                (unsigned long long)st.bytes_read, (unsigned long long)st.bytes_uploaded, st.blocks_rendered);
    EXPECT_LE(d, test::kOneLevel);
    EXPECT_GT(test::meanAlpha(img), 0.05);
    EXPECT_EQ(st.blocks_rendered, fresh_st.blocks_rendered);
    // Each block read this frame says when (from the frame's start): its
    // read's seconds, inside the frame; a resident block read nothing.
    // Its bricks were hinted before the read: during the read of the block
    // before it where nothing gates it (so blocks hinted ahead exist), or at
    // its own read's start.
    int hinted_ahead = 0;
    for (size_t i = 0; i < st.block_times.size(); ++i) {
      const BlockTiming& b = st.block_times[i];
      if (k == 0) {
        EXPECT_GE(b.read_from_s, 0.0) << "leaf " << b.leaf;
        EXPECT_LE(b.read_to_s, st.total_s) << "leaf " << b.leaf;
        EXPECT_NEAR(b.read_to_s - b.read_from_s, b.io_s, 1e-9) << "leaf " << b.leaf;
        EXPECT_GE(b.hinted_at_s, 0.0) << "leaf " << b.leaf;
        EXPECT_LE(b.hinted_at_s, b.read_from_s) << "leaf " << b.leaf;
        hinted_ahead += i > 0 && b.hinted_at_s < st.block_times[i - 1].read_to_s;
      } else {
        EXPECT_EQ(b.read_from_s, 0.0) << "frame " << k << " leaf " << b.leaf;
        EXPECT_EQ(b.read_to_s, 0.0) << "frame " << k << " leaf " << b.leaf;
      }
    }
    if (k == 0) {
      EXPECT_GT(hinted_ahead, 0);
      // Its program load is the frame's one-time set-up, kept out of the
      // blocks' times (which refine the cost model).
      EXPECT_GT(st.setup_s, 0.0);
      EXPECT_EQ(st.bytes_read, fresh_st.bytes_read);
      EXPECT_GT(st.bytes_uploaded, 0u);
    } else {
      EXPECT_EQ(st.bytes_read, 0u) << "frame " << k << " should find every block resident";
      EXPECT_EQ(st.bytes_uploaded, 0u) << "frame " << k;
      EXPECT_EQ(st.partition_s, 0.0) << "the partition is planned once";
      EXPECT_EQ(st.setup_s, 0.0) << "the ray-casting program is loaded once, in the first frame";
    }
  }
}

TEST(Renderer, AWindowOfTheFrameIsThoseOfItsPixelsExactly) {
  // What a rank under MPI reads back (and clears): a window, off the
  // frame's corner and one pixel wide, and the whole frame, each the full
  // render's pixels, in composite mode and in mip (whose empty pixel is its
  // accumulator's identity).
  auto src = test::fieldVolume("marschner-lobb", 48, DType::U8, 16);
  for (const RenderMode mode : {RenderMode::Composite, RenderMode::Mip}) {
    RenderSettings s = test::baseSettings(40, 30);
    s.mode = mode;
    Renderer renderer({src.get()}, test::testDevice(), s);
    const ImageRGBA full = renderer.render(s.camera);
    ASSERT_GT(test::meanAlpha(full), 0.05);
    for (const FrameWindow w : {FrameWindow{7, 5, 21, 13}, FrameWindow{39, 0, 1, 30}, FrameWindow{0, 0, 40, 30},
                                FrameWindow{3, 4, 0, 0}}) {
      const ImageRGBA part = renderer.render(s.camera, nullptr, w);
      ASSERT_EQ(part.width, w.w);
      ASSERT_EQ(part.height, w.h);
      float worst = 0.0f;
      for (int y = 0; y < w.h; ++y)
        for (int x = 0; x < w.w; ++x)
          for (int c = 0; c < 4; ++c)
            worst = std::max(worst, std::abs(part.at(x, y)[c] - full.at(w.x0 + x, w.y0 + y)[c]));
      EXPECT_EQ(worst, 0.0f) << w.x0 << "," << w.y0 << " " << w.w << "x" << w.h;
    }
    EXPECT_THROW(renderer.render(s.camera, nullptr, FrameWindow{30, 0, 11, 1}), std::logic_error)
        << "a window past the frame is a bug of the caller";
  }
}

TEST(Renderer, EachFramesBlocksArePredictedForItsOwnView) {
  // The partition is planned for the settings' camera; a later frame's
  // blocks must be priced for the frame's camera (their rays and samples as
  // a fresh render of that camera predicts them), not for the first view's.
  auto src = test::fieldVolume("marschner-lobb", 96, DType::U8, 16);
  RenderSettings s = test::baseSettings(64, 64);
  s.block_cost_s = 0.0;
  s.cost = CostModel{1e-4, 1e-8, 4e-9, 1e-9, 1e-9, 1e-10, 1e-10};  // fixed, with the view's work
  s.partition = "uniform:32";
  const std::vector<CameraSpec> cams = turntable(s.camera, 3);
  Renderer renderer({src.get()}, test::testDevice(), s);
  std::map<int, double> first_rays;
  int moved = 0;
  for (size_t k = 0; k < cams.size(); ++k) {
    RenderStats st, fresh_st;
    renderer.render(cams[k], &st);
    RenderSettings fs = s;
    fs.camera = cams[k];
    renderOpenCL(*src, test::testDevice(), fs, &fresh_st);
    std::map<int, const BlockTiming*> fresh;
    for (const BlockTiming& b : fresh_st.block_times) fresh[b.leaf] = &b;
    ASSERT_EQ(st.block_times.size(), fresh.size());
    for (const BlockTiming& b : st.block_times) {
      ASSERT_TRUE(fresh.count(b.leaf)) << "leaf " << b.leaf;
      const BlockTiming& f = *fresh[b.leaf];
      EXPECT_NEAR(b.rays, f.rays, 1e-9 * f.rays) << "frame " << k << " leaf " << b.leaf;
      EXPECT_NEAR(b.samples, f.samples, 1e-9 * f.samples) << "frame " << k << " leaf " << b.leaf;
      EXPECT_NEAR(b.skipped, f.skipped, 1e-9 * f.skipped + 1e-9) << "frame " << k << " leaf " << b.leaf;
      if (k == 0) first_rays[b.leaf] = b.rays;
      else moved += first_rays.count(b.leaf) && std::abs(b.rays - first_rays[b.leaf]) > 1.0;
    }
  }
  EXPECT_GT(moved, 0) << "the views should differ in some block's rays";
}

TEST(Renderer, EachBlockCountsItsOwnSamples) {
  // Blocks of 32^3 over a dense field, seen in parallel projection with a
  // faint transfer function (no ray stops early, no cell is empty): the
  // blocks' own counts add up to the frame's, and each block's count is the
  // model's estimate, its owned volume over (step x a pixel's area), which
  // is exact in the continuum limit; the rest is the pixels a footprint
  // covers in part and the samples at its faces.
  auto src = test::fieldVolume("marschner-lobb", 96, DType::U8, 16);
  RenderSettings s = test::baseSettings(96, 96);
  s.tf.points = {{0, 1, 1, 1, 0.01}, {255, 1, 1, 1, 0.01}};
  s.camera = test::orbit(30.0, 20.0, 3.0, 70.0);
  s.block_cost_s = 0.0;
  s.cost = CostModel{1e-4, 1e-8, 4e-9, 1e-9, 1e-9, 1e-10, 1e-10};
  s.partition = "uniform:32";
  RenderStats st;
  renderOpenCL(*src, test::testDevice(), s, &st);
  ASSERT_EQ(st.block_times.size(), 27u);
  uint64_t sum = 0;
  double worst = 0.0;
  for (const BlockTiming& b : st.block_times) {
    sum += b.samples_taken;
    EXPECT_NEAR(double(b.samples_taken), b.samples, 0.02 * b.samples) << "leaf " << b.leaf;
    worst = std::max(worst, std::abs(double(b.samples_taken) / b.samples - 1.0));
  }
  std::printf("  %llu samples in %zu blocks; the worst block's count %.2f%% from its estimate\n",
              (unsigned long long)st.samples, st.block_times.size(), 100.0 * worst);
  EXPECT_EQ(sum, st.samples);
  EXPECT_GT(st.samples, 0u);
}

TEST(Renderer, AFrameReadsWithTheThreadsItsWorkAsksForAndPricesThem) {
  // The same blocks under two fixed models: reads far dearer than casts
  // (page-cache bytes at 20 ns, a block term of 10 us), and casts far dearer
  // than reads (a block term of 5 ms). Beside a CPU device the first frame
  // reads with two threads and the second with one (readAheadThreads); beside
  // a GPU both with two. Each frame's prediction must be pipelinedSeconds of
  // its blocks' work with the threads it ran, not the other count.
  auto src = test::fieldVolume("smooth", 64, DType::U8, 16);
  const bool cpu = test::testDevice().limits().is_cpu;
  for (const bool read_bound : {true, false}) {
    RenderSettings s = test::baseSettings(32, 32);
    s.tf.unit_distance = 1e6;  // all but transparent: every block expected reached, none gated
    s.block_cost_s = 0.0;
    s.cost = read_bound ? CostModel{1e-5, 0.0, 0.0, 0.0, 1e-9, 2e-8, 0.0} : CostModel{5e-3, 0.0, 0.0, 0.0, 1e-9, 1e-10, 0.0};
    s.partition = "uniform:16";
    RenderStats st;
    renderOpenCL(*src, test::testDevice(), s, &st);
    ASSERT_GT(st.block_times.size(), 8u);
    std::vector<BlockWork> works;  // in cast order, as the stats list them
    for (const BlockTiming& b : st.block_times) {
      BlockWork w;
      w.rays = b.rays, w.samples = b.samples, w.skipped = b.skipped;
      w.bytes_read = b.bytes_read, w.bytes_cached = b.bytes_cached, w.bytes_uploaded = b.bytes_uploaded;
      w.disk_reads = b.disk_reads;
      ASSERT_GT(w.bytes_cached, 0u) << "in memory: every block read at the page cache's term";
      works.push_back(w);
    }
    const int expected = !cpu || read_bound ? 2 : 1;
    EXPECT_EQ(st.read_threads, expected) << (read_bound ? "read-bound" : "cast-bound");
    EXPECT_EQ(st.toJson()["cost"]["read_ahead_threads"], expected);
    const double ran = pipelinedSeconds(*s.cost, works, ReadAhead{expected, 0});
    EXPECT_NEAR(st.frame_predicted_s, ran, 1e-9 * ran);
    if (read_bound) {
      const double other = pipelinedSeconds(*s.cost, works, ReadAhead{1, 0});
      EXPECT_GT(std::abs(other - ran), 0.1 * ran) << "the scene must tell the thread counts apart";
    }
  }
}

TEST(Renderer, ReadAheadStaysWithinHostMemoryAndMatchesTheReference) {
  // Many small blocks, a device pool with fewer slots than blocks and a host
  // budget of six blocks: every frame reads and evicts, the read-ahead is
  // bounded by --host-mem.
  auto src = test::fieldVolume("smooth", 128, DType::U8, 16);
  RenderSettings s = test::baseSettings(48, 48);
  s.block_cost_s = 1e-4;
  s.device_mem = test::budgetForBlocks(*src, s, 3 * 36 * 36 * 36);
  s.host_mem = 6 * 36 * 36 * 36;
  const std::vector<CameraSpec> cams = turntable(s.camera, 3);
  Renderer renderer({src.get()}, test::testDevice(), s);
  for (size_t k = 0; k < cams.size(); ++k) {
    RenderStats st;
    const ImageRGBA img = renderer.render(cams[k], &st);
    RenderSettings fs = s;
    fs.camera = cams[k];
    const float d = maxAbsDifference(img, renderReference(*src, fs));
    std::printf("  frame %zu: %d blocks, %d slots, read %llu bytes, host_mem_peak %llu of %llu, max |d| %.3g\n", k,
                st.blocks_rendered, st.slots, (unsigned long long)st.bytes_read,
                (unsigned long long)st.host_mem_peak, (unsigned long long)s.host_mem, d);
    EXPECT_LE(d, test::kOneLevel);
    EXPECT_GT(st.blocks_rendered, st.slots) << "the test wants evictions";
    EXPECT_GT(st.bytes_read, 0u);
    EXPECT_LE(st.host_mem_peak, s.host_mem);
  }
}

TEST(Renderer, HostMemoryBelowAStagingBufferAndABrickIsAClearError) {
  auto src = test::fieldVolume("smooth", 64, DType::U8, 16);
  RenderSettings s = test::baseSettings(32, 32);
  s.host_mem = 20 * 20 * 20;  // one brick with ghosts, no room for a block
  try {
    Renderer r({src.get()}, test::testDevice(), s);
    FAIL() << "expected a BudgetError";
  } catch (const BudgetError& e) {
    EXPECT_NE(std::string(e.what()).find("--host-mem"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace clvr
