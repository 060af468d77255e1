// Culling is lossless and reads only what the image needs: empty, off-screen
// and hidden blocks are never read, empty macro-cells are skipped, and the
// image stays equal to rendering everything.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/procedural.h"
#include "render/check/reference_renderer.h"
#include "render/opencl/cl_renderer.h"
#include "render/scene/preintegration.h"
#include "store/memory_source.h"
#include "support/scenes.h"
#include "support/test_device.h"

namespace clvr {
namespace {

// A sparse scene: a few small blobs in empty space (about a tenth of the
// bricks hold anything the transfer function shows).
std::unique_ptr<MemorySource> sparseVolume(int64_t n, int64_t brick) {
  VolumeInfo v;
  v.dims = {n, n, n};
  const double centres[][3] = {{-0.6, -0.5, -0.4}, {0.5, -0.6, 0.3}, {0.1, 0.55, -0.5},
                               {-0.4, 0.4, 0.6},   {0.6, 0.5, 0.55}, {0.0, 0.0, 0.0}};
  const auto field = [&](double x, double y, double z) {
    double f = 0;
    for (const auto& c : centres) {
      const double d2 = (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]);
      f = std::max(f, std::exp(-d2 / (2 * 0.06 * 0.06)));
    }
    return f;
  };
  // Faint stripes (0 and 1, transparent under windowTf) where the field is
  // 0: empty space that is not constant must still be read, so what saves
  // the bytes here is culling, not the filling of constant bricks.
  std::vector<std::byte> data = sampleField(v, field);
  for (size_t i = 0; i < data.size(); ++i)
    if (data[i] == std::byte(0)) data[i] = std::byte(i & 1);
  return std::make_unique<MemorySource>(std::move(data), v, brick, 2);
}

TransferFunction windowTf() {
  TransferFunction tf;
  tf.points = {{0, 0, 0, 0, 0}, {40, 0.2, 0.4, 1.0, 0.0}, {120, 1.0, 0.6, 0.2, 0.3}, {255, 1, 1, 1, 0.9}};
  tf.unit_distance = 2.0;
  return tf;
}

struct Pair {
  ImageRGBA culled, all;
  RenderStats culled_stats, all_stats;
};

/// Culled and not, with the default (CPU) ray caster; the culled frame also
/// with the GPU one, which must take the same samples and give the same image.
Pair renderBoth(const BrickSource& src, RenderSettings s) {
  Pair p;
  s.cull = true;
  s.kernel = KernelChoice::Gpu;
  RenderStats gpu_stats;
  const ImageRGBA gpu = renderOpenCL(src, test::testDevice(), s, &gpu_stats);
  s.kernel = KernelChoice::Cpu;
  p.culled = renderOpenCL(src, test::testDevice(), s, &p.culled_stats);
  EXPECT_EQ(p.culled_stats.samples, gpu_stats.samples) << "the kernel variants take different samples";
  EXPECT_EQ(p.culled_stats.blocks_rendered, gpu_stats.blocks_rendered);
  EXPECT_LE(maxAbsDifference(p.culled, gpu), 1e-6f);
  s.cull = false;
  p.all = renderOpenCL(src, test::testDevice(), s, &p.all_stats);
  return p;
}

TEST(Culling, SparseSceneIsLosslessAndReadsOnlyContributingBlocks) {
  auto src = sparseVolume(256, 32);
  RenderSettings s = test::baseSettings(128, 128);
  s.tf = windowTf();
  s.camera.azimuth = 35;
  s.camera.elevation = 25;
  s.device_mem = test::budgetForBlocks(*src, s, 72 * 72 * 72 + 512);
  const Pair p = renderBoth(*src, s);
  const ImageRGBA ref = renderReference(*src, s);
  const float d_all = maxAbsDifference(p.culled, p.all), d_ref = maxAbsDifference(p.culled, ref);
  const auto& c = p.culled_stats;
  const double ratio = double(c.bytes_read) / double(std::max<uint64_t>(1, c.bytes_contributing));
  std::printf("  blocks %d: rendered %d, contributing %d, culled empty %d frustum %d occluded %d\n", c.blocks_total,
              c.blocks_rendered, c.blocks_contributing,
              c.blocks_culled.count("empty") ? c.blocks_culled.at("empty") : 0,
              c.blocks_culled.count("frustum") ? c.blocks_culled.at("frustum") : 0,
              c.blocks_culled.count("occluded") ? c.blocks_culled.at("occluded") : 0);
  std::printf("  bytes read %llu (everything: %llu), contributing %llu, ratio %.3f; samples %llu vs %llu\n",
              (unsigned long long)c.bytes_read, (unsigned long long)p.all_stats.bytes_read,
              (unsigned long long)c.bytes_contributing, ratio, (unsigned long long)c.samples,
              (unsigned long long)p.all_stats.samples);
  std::printf("  max |culled - everything| = %.3g, max |culled - reference| = %.3g\n", d_all, d_ref);
  EXPECT_LE(d_all, test::kOneLevel);
  EXPECT_LE(d_ref, test::kOneLevel);
  EXPECT_GT(test::meanAlpha(ref), 0.01);
  EXPECT_GT(c.blocks_culled.at("empty"), c.blocks_total / 2);
  EXPECT_LE(ratio, 1.2) << "bytes read per frame must stay within 1.2x of the contributing blocks";
  EXPECT_LT(c.samples * 4, p.all_stats.samples) << "macro-cells should skip most empty samples";
  EXPECT_LT(c.bytes_read * 4, p.all_stats.bytes_read);
}

TEST(Culling, BricksWhoseEveryCellIsTransparentAreNeverRead) {
  // Two bricks along x: 200 (opaque) in the first, 0 (transparent) in the
  // second. The second brick's range spans 0-200, as its low ghosts are the
  // first brick's last voxels; no sample it owns interpolates them (its
  // cells' ranges are 0-0), so it takes no sample and is culled unread.
  VolumeInfo v;
  v.dims = {64, 32, 32};
  std::vector<std::byte> data(size_t(v.dims[0] * v.dims[1] * v.dims[2]));
  for (size_t i = 0; i < data.size(); ++i) data[i] = std::byte(int64_t(i) % v.dims[0] < 32 ? 200 : 0);
  MemorySource src(std::move(data), v, 32, 2);
  ASSERT_EQ(src.brickCount(), 2);
  ASSERT_TRUE(src.brick(1).has_range);
  ASSERT_EQ(src.brick(1).vmax, 200.0f) << "the scene's premise: the ghosts put 200 in the second brick's range";
  RenderSettings s = test::baseSettings(64, 64);
  s.tf.points = {{0, 0, 0, 0, 0}, {100, 0.3, 0.3, 0.8, 0.05}, {255, 1, 0.5, 0.2, 0.2}};
  s.camera.azimuth = 35;
  s.camera.elevation = 25;
  const TfTable table = classificationTable(s, s.stepFor(v.spacing));
  EXPECT_EQ(cullBricks(src, s, table, 0).empty, (std::vector<uint8_t>{0, 1}));
  EXPECT_EQ(cullBricks(src, s, table, 1).empty, (std::vector<uint8_t>{0, 0}))
      << "a coarser level's filter mixes the bricks' values";
  s.classify = Classify::Preintegrated;
  EXPECT_EQ(cullBricks(src, s, classificationTable(s, s.stepFor(v.spacing)), 0).empty, (std::vector<uint8_t>{0, 0}))
      << "a pre-integrated segment spans the values between its samples";
  s.classify = Classify::Post;
  s.partition = "uniform:32";  // one block a brick, whatever the model
  const Pair p = renderBoth(src, s);
  const ImageRGBA ref = renderReference(src, s);
  EXPECT_EQ(p.culled_stats.blocks_rendered, 1);
  EXPECT_EQ(p.culled_stats.blocks_culled.at("empty"), 1);
  EXPECT_EQ(p.culled_stats.bytes_read, src.brick(0).bytes) << "only the first brick is read";
  EXPECT_LE(maxAbsDifference(p.culled, p.all), test::kOneLevel);
  EXPECT_LE(maxAbsDifference(p.culled, ref), test::kOneLevel);
  EXPECT_GT(test::meanAlpha(ref), 0.05);
}

/// 128^3: opaque data at x < 20 (it saturates setSlabTf's points to alpha 1 exactly)
/// and a faint pattern beyond.
std::unique_ptr<MemorySource> opaqueSlabVolume() {
  VolumeInfo v;
  v.dims = {128, 128, 128};
  const auto field = [](double x, double y, double z) {
    return x < -1.0 + 2.0 * 20 / 127 ? 1.0 : 0.5 + 0.3 * std::sin(5 * y) * std::cos(4 * z);
  };
  return std::make_unique<MemorySource>(sampleField(v, field), v, 32, 2);
}

/// The opaque slab's points on the settings' transfer function.
void setSlabTf(RenderSettings& s) {
  s.tf.points = {{0, 0, 0, 0, 0}, {100, 0.3, 0.3, 0.8, 0.2}, {250, 1, 0.5, 0.2, 0.6}, {255, 1, 0.9, 0.7, 1.0}};
}

int culledCount(const RenderStats& st, const char* why) {
  return st.blocks_culled.count(why) ? st.blocks_culled.at(why) : 0;
}

TEST(Culling, BlocksBehindAnOpaqueFrontAreNeverRead) {
  // Rays along +x meet the opaque slab first and saturate to alpha 1
  // exactly, so blocks behind are hidden.
  const auto src = opaqueSlabVolume();
  RenderSettings s = test::baseSettings(64, 64);
  setSlabTf(s);
  s.camera.eye = glm::dvec3(-400, 63.5, 63.5);
  s.camera.center = glm::dvec3(63.5, 63.5, 63.5);
  s.camera.up = glm::dvec3(0, 0, 1);
  s.camera.ortho_half_height = 63.5;  // the volume's face fills the image
  s.device_mem = test::budgetForBlocks(*src, s, 36 * 68 * 68 + 200);
  const Pair p = renderBoth(*src, s);
  const auto& c = p.culled_stats;
  const int occluded = culledCount(c, "occluded");
  const double ratio = double(c.bytes_read) / double(std::max<uint64_t>(1, c.bytes_contributing));
  std::printf("  blocks %d: rendered %d, occluded %d; bytes read %llu of %llu, ratio to contributing %.3f\n",
              c.blocks_total, c.blocks_rendered, occluded, (unsigned long long)c.bytes_read,
              (unsigned long long)p.all_stats.bytes_read, ratio);
  EXPECT_LE(maxAbsDifference(p.culled, p.all), test::kOneLevel);
  EXPECT_GT(occluded, c.blocks_total / 2);
  EXPECT_LE(ratio, 1.2);
  EXPECT_GT(test::meanAlpha(p.all), 0.99);
}

TEST(Culling, WhatHidesABlockIsTheFrameWhereItsRaysGoNotItsWholeFootprint) {
  // The opaque slab at x < 20 again, seen in perspective down the x axis
  // with the camera rolled 45 degrees: the slab's face is a diamond on a
  // background, and every ray that reaches a block behind it crosses the
  // slab first. The blocks at the diamond's edges have footprint rectangles
  // whose corners lie on the background, where no ray meets their boxes:
  // they are hidden all the same, and are never read.
  const auto src = opaqueSlabVolume();
  RenderSettings s = test::baseSettings(96, 96);
  setSlabTf(s);
  s.partition = "uniform:32";  // 16 blocks hold the slab, 48 lie behind it
  s.camera.eye = glm::dvec3(-400, 63.5, 63.5);
  s.camera.center = glm::dvec3(63.5, 63.5, 63.5);
  s.camera.up = glm::dvec3(0, 1, 1);
  s.device_mem = test::budgetForBlocks(*src, s, 36 * 36 * 36 + 200);
  const Pair p = renderBoth(*src, s);
  const auto& c = p.culled_stats;
  const int occluded = culledCount(c, "occluded");
  std::printf("  blocks %d: rendered %d, occluded %d; bytes read %llu of %llu\n", c.blocks_total, c.blocks_rendered,
              occluded, (unsigned long long)c.bytes_read, (unsigned long long)p.all_stats.bytes_read);
  EXPECT_EQ(occluded, 48);
  EXPECT_EQ(c.blocks_rendered, 16);
  EXPECT_LE(maxAbsDifference(p.culled, p.all), test::kOneLevel);
  const double mean = test::meanAlpha(p.all);
  EXPECT_GT(mean, 0.3) << "the diamond";
  EXPECT_LT(mean, 0.9) << "and the background round it";
}

/// An opaque slab at x < 20 of a 128^3 volume and, beyond it, small opaque
/// beads in empty space, rendered with `s` (its mode and transfer function)
/// and the view-dependent cost model (fixed costs) from both sides. Looking
/// along +x, the blocks behind the slab are expected hidden, so they still
/// wait for their occlusion test and are not read. Looking along -x, the
/// slab lies behind the beads: their blocks can stop a ray, so the slab's
/// blocks could be hidden, but on average rays cross the beads' blocks, so
/// the slab is read without waiting. Both images equal rendering everything.
void expectHiddenBlocksWaitAndVisibleOnesDoNot(RenderSettings s) {
  VolumeInfo v;
  v.dims = {128, 128, 128};
  const auto field = [](double x, double y, double z) {
    if (x < -1.0 + 2.0 * 20 / 127) return 1.0;
    const auto lattice = [](double c) { return c - 0.5 * std::round(2.0 * c); };
    return std::sqrt(lattice(x) * lattice(x) + lattice(y) * lattice(y) + lattice(z) * lattice(z)) < 0.09 ? 1.0 : 0.0;
  };
  MemorySource src(sampleField(v, field), v, 32, 2);
  s.block_cost_s = 0.0;
  s.cost = CostModel{1e-4, 1e-8, 4e-9, 1e-9, 1e-9, 1e-9, 1e-10};
  s.camera.center = glm::dvec3(63.5, 63.5, 63.5);
  s.camera.up = glm::dvec3(0, 0, 1);
  s.camera.ortho_half_height = 63.5;
  s.device_mem = test::budgetForBlocks(src, s, 36 * 68 * 68 + 200);

  s.camera.eye = glm::dvec3(-400, 63.5, 63.5);  // the slab in front
  Pair p = renderBoth(src, s);
  std::printf("  slab in front: blocks %d, rendered %d, occluded %d, ungated %d; bytes read %llu of %llu\n",
              p.culled_stats.blocks_total, p.culled_stats.blocks_rendered, culledCount(p.culled_stats, "occluded"),
              p.culled_stats.blocks_ungated, (unsigned long long)p.culled_stats.bytes_read,
              (unsigned long long)p.all_stats.bytes_read);
  EXPECT_LE(maxAbsDifference(p.culled, p.all), test::kOneLevel);
  EXPECT_GT(test::meanAlpha(p.all), 0.99) << "every ray stops in the slab";
  EXPECT_GE(culledCount(p.culled_stats, "occluded"), p.culled_stats.blocks_total / 2);
  EXPECT_EQ(p.culled_stats.blocks_ungated, 0);

  s.camera.eye = glm::dvec3(527, 63.5, 63.5);  // the slab behind
  p = renderBoth(src, s);
  std::printf("  slab behind: blocks %d, rendered %d, occluded %d, ungated %d\n", p.culled_stats.blocks_total,
              p.culled_stats.blocks_rendered, culledCount(p.culled_stats, "occluded"), p.culled_stats.blocks_ungated);
  EXPECT_LE(maxAbsDifference(p.culled, p.all), test::kOneLevel);
  EXPECT_EQ(culledCount(p.culled_stats, "occluded"), 0);
  EXPECT_GE(p.culled_stats.blocks_ungated, p.culled_stats.blocks_rendered / 2);
}

TEST(Culling, BlocksTheModelExpectsVisibleAreReadWithoutWaitingAndHiddenOnesStillWait) {
  // Composite: early termination stops rays in the slab, and a bead is opaque.
  RenderSettings s = test::baseSettings(64, 64);
  setSlabTf(s);
  expectHiddenBlocksWaitAndVisibleOnesDoNot(s);
}

TEST(Culling, IsoBlocksTheModelExpectsRaysToReachAreReadWithoutWaitingAndHiddenOnesStillWait) {
  // Iso mode at 128: the slab lies wholly above the value and the space
  // around the beads below, so a ray reaching the blocks behind the slab
  // has crossed the value (the model's iso hits). Before iso mode had an
  // estimate of its hits, every block behind another waited.
  RenderSettings s = test::baseSettings(64, 64);
  s.mode = RenderMode::Iso;
  s.iso = 128.0;
  s.tf.points = {{0, 0.8, 0.7, 0.6, 1.0}, {255, 0.8, 0.7, 0.6, 1.0}};
  expectHiddenBlocksWaitAndVisibleOnesDoNot(s);
}

TEST(Culling, BlocksOutsideTheViewAreNeverRead) {
  auto src = test::fieldVolume("marschner-lobb", 96, DType::U8, 16);
  RenderSettings s = test::baseSettings(96, 96);
  // Inside the volume near a corner, looking out through it: most of the
  // volume is behind the eye or beside the view.
  s.camera.eye = glm::dvec3(20, 20, 75);
  s.camera.center = glm::dvec3(0, 0, 95);
  s.camera.up = glm::dvec3(0, 0, 1);
  s.camera.fov = 40;
  s.device_mem = test::budgetForBlocks(*src, s, 36 * 36 * 36);
  const Pair p = renderBoth(*src, s);
  const auto& c = p.culled_stats;
  const int frustum = c.blocks_culled.count("frustum") ? c.blocks_culled.at("frustum") : 0;
  std::printf("  blocks %d: frustum-culled %d; bytes read %llu of %llu\n", c.blocks_total, frustum,
              (unsigned long long)c.bytes_read, (unsigned long long)p.all_stats.bytes_read);
  EXPECT_LE(maxAbsDifference(p.culled, p.all), test::kOneLevel);
  EXPECT_GT(frustum, c.blocks_total / 2);
  EXPECT_GT(test::meanAlpha(p.all), 0.05);
}

}  // namespace
}  // namespace clvr
