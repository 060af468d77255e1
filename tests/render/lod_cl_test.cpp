// Level of detail: a block drawn from pyramid level l samples exactly like a
// render of that level alone (ownership stays exact across levels), and
// --lod auto reads far fewer bytes than full resolution for a volume much
// larger than the image, at a measured PSNR.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "io/memory_region_reader.h"
#include "io/procedural.h"
#include "render/check/reference_renderer.h"
#include "render/scene/projection.h"
#include "store/pyramid.h"
#include "support/scenes.h"
#include "support/temp_dir.h"
#include "support/test_device.h"

namespace clvr {
namespace {

double psnr(const ImageRGBA& a, const ImageRGBA& b) {
  double se = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) se += double(a.rgba[i] - b.rgba[i]) * double(a.rgba[i] - b.rgba[i]);
  const double mse = se / double(a.rgba.size());
  return mse > 0 ? 10.0 * std::log10(1.0 / mse) : INFINITY;
}

struct Pyramid {
  test::TempDir dir;
  std::vector<std::unique_ptr<StoreSource>> levels;
  std::vector<const BrickSource*> ptrs() const {
    std::vector<const BrickSource*> p;
    for (const auto& l : levels) p.push_back(l.get());
    return p;
  }
};

std::unique_ptr<Pyramid> makePyramid(int64_t n, int64_t brick,
                                     const std::function<double(double, double, double)>& field = smoothField) {
  auto p = std::make_unique<Pyramid>();
  VolumeInfo v;
  v.dims = {n, n, n};
  convertToStore(MemoryRegionReader(sampleField(v, field), v), p->dir.file("s"),
                 ConvertOptions{brick, 2, 8u << 20});
  buildPyramid(p->dir.file("s"), 0, ConvertOptions{brick, 2, 8u << 20});
  p->levels = openPyramid(p->dir.file("s"));
  return p;
}

TEST(Lod, ABlockAtLevelOneSamplesLikeLevelOneAlone) {
  // Plain, shaded and iso: a level-1 block is assembled with 2 ghost voxels
  // of level 1 on every inner face, which the gradient's stencil reads.
  auto p = makePyramid(129, 16);  // (dims - 1) even: level 1 spans the same box
  ASSERT_GE(p->levels.size(), 2u);
  for (const int look : {0, 1, 2}) {
    RenderSettings s = test::baseSettings(96, 72);
    s.camera.azimuth = 20;
    s.camera.elevation = 30;
    s.step = 0.7;
    s.lod = 1;
    s.shading = look == 1;
    if (look == 2) s.mode = RenderMode::Iso, s.iso = 80.0;
    s.device_mem = test::budgetForBlocks(*p->levels[0], s, 40 * 40 * 40);
    const ImageRGBA ref = renderReference(*p->levels[1], s);  // the same rays and steps over level 1 alone
    for (const KernelChoice k : {KernelChoice::Cpu, KernelChoice::Gpu}) {
      s.kernel = k;
      RenderStats st;
      const ImageRGBA img = renderOpenCL(p->ptrs(), test::testDevice(), s, &st);
      const float diff = maxAbsDifference(img, ref);
      std::printf("  %s %-6s: %d blocks, all at level %d; max |diff| vs the level-1 reference = %.3g\n",
                  st.kernel.c_str(), look == 0 ? "plain" : look == 1 ? "shaded" : "iso", st.blocks_rendered,
                  st.blocks_by_lod.begin()->first, diff);
      EXPECT_EQ(st.blocks_by_lod.size(), 1u);
      EXPECT_EQ(st.blocks_by_lod.begin()->first, 1);
      EXPECT_GE(st.blocks_rendered, 8);
      EXPECT_LE(diff, 1.0f / 255.0f);
    }
    std::printf("  mean alpha %.3f\n", test::meanAlpha(ref));
    EXPECT_GT(test::meanAlpha(ref), 0.05);
  }
}

TEST(Lod, AutoReadsFarFewerBytesForASmallImage) {
  auto p = makePyramid(256, 32);
  RenderSettings s = test::baseSettings(48, 48);
  s.camera.azimuth = 30;
  s.camera.elevation = 20;
  s.device_mem = 64u << 20;
  RenderStats full, lod, lod_gpu;
  const ImageRGBA a = renderOpenCL(p->ptrs(), test::testDevice(), s, &full);
  s.lod = -1;
  const ImageRGBA b = renderOpenCL(p->ptrs(), test::testDevice(), s, &lod);
  s.kernel = KernelChoice::Gpu;
  const ImageRGBA b_gpu = renderOpenCL(p->ptrs(), test::testDevice(), s, &lod_gpu);
  EXPECT_EQ(lod.kernel, "cpu");
  EXPECT_EQ(lod_gpu.samples, lod.samples) << "the kernel variants take different samples";
  EXPECT_LE(maxAbsDifference(b, b_gpu), 1e-6f);
  const double ratio = double(full.bytes_read) / double(lod.bytes_read);
  std::printf("  --lod 0: %llu bytes, %.3f s; --lod auto: %llu bytes (levels", (unsigned long long)full.bytes_read,
              full.total_s, (unsigned long long)lod.bytes_read);
  for (const auto& [l, n] : lod.blocks_by_lod) std::printf(" %d:%d", l, n);
  std::printf("), %.3f s; %.1fx fewer bytes, PSNR %.1f dB\n", lod.total_s, ratio, psnr(a, b));
  EXPECT_GE(ratio, 8.0);
  EXPECT_GT(psnr(a, b), 25.0);
}

TEST(Lod, IsoCullingAtCoarserLevelsKeepsTheImage) {
  // A ball of radius 0.5 (32 voxels) in 129^3 of 8^3 bricks, its
  // isosurface at half that radius, in a noise of 0 and 1 (so that no brick
  // is constant: those are filled, not read). With --lod 1 and --lod 2 iso
  // mode culls the bricks whose ranges, and those of the bricks round them
  // that the level's tent filter reaches, exclude the value
  // (isoExcludedBricks; before, nothing was culled with levels in use), and
  // the image is --no-cull's. Level 1 then reads fewer bytes; a level-2
  // brick spans 4^3 of level 0's, and every one is under a kept block here.
  // Under --lod auto the partition allows for the store's coarsest level,
  // which reaches past every brick of this one, and each frame culls the
  // blocks whose bricks all hold no hit at the level they are drawn from.
  auto p = makePyramid(129, 8, [](double x, double y, double z) {
    const auto voxel = [](double c) { return int64_t(std::lround((c + 1.0) * 64.0)); };
    const double noise = double((voxel(x) + voxel(y) + voxel(z)) & 1) / 255.0;
    return std::max(noise, 1.0 - glm::length(glm::dvec3(x - 0.2, y + 0.1, z - 0.1)) / 0.5);
  });
  ASSERT_GE(p->levels.size(), 3u);
  RenderSettings s = test::baseSettings(64, 64);
  s.camera.azimuth = 35;
  s.camera.elevation = 25;
  s.mode = RenderMode::Iso;
  s.iso = 128.0;
  s.step = 0.7;
  s.device_mem = test::budgetForBlocks(*p->levels[0], s, 40 * 40 * 40);
  for (const int lod : {1, 2, -1}) {
    s.lod = lod;
    if (lod < 0) s.width = s.height = 24;  // auto draws the blocks from coarse levels
    for (const KernelChoice k : {KernelChoice::Cpu, KernelChoice::Gpu}) {
      s.kernel = k;
      RenderStats culled, full;
      const ImageRGBA a = renderOpenCL(p->ptrs(), test::testDevice(), s, &culled);
      RenderSettings off = s;
      off.cull = false;
      const ImageRGBA b = renderOpenCL(p->ptrs(), test::testDevice(), off, &full);
      const int by_iso = culled.blocks_culled.count("iso_range") ? culled.blocks_culled.at("iso_range") : 0;
      std::printf("  --lod %2d %s: %llu bytes read (%d blocks culled iso_range, levels", lod, culled.kernel.c_str(),
                  (unsigned long long)culled.bytes_read, by_iso);
      for (const auto& [l, n] : culled.blocks_by_lod) std::printf(" %d:%d", l, n);
      std::printf("), %llu with --no-cull; max difference %g\n", (unsigned long long)full.bytes_read,
                  double(maxAbsDifference(a, b)));
      EXPECT_EQ(maxAbsDifference(a, b), 0.0f);
      EXPECT_GT(test::meanAlpha(a), 0.02);
      EXPECT_LE(culled.bytes_read, full.bytes_read);
      EXPECT_GT(by_iso, 0);
      if (lod > 0) {
        EXPECT_EQ(culled.blocks_by_lod.begin()->first, lod);
      } else {
        EXPECT_GT(culled.blocks_by_lod.rbegin()->first, 0);
      }
      if (lod == 1) {
        EXPECT_LT(double(culled.bytes_read), 0.9 * double(full.bytes_read));
      }
    }
  }
}

TEST(Lod, ALevelPastTheSourcesLevelsIsDrawnFromItsCoarsestWithAWarning) {
  // And --lod auto on a source without levels: full resolution, said once.
  auto p = makePyramid(65, 8);
  RenderSettings s = test::baseSettings(32, 32);
  s.lod = int(p->levels.size()) + 2;
  RenderStats st;
  renderOpenCL(p->ptrs(), test::testDevice(), s, &st);
  ASSERT_EQ(st.warnings.size(), 1u);
  EXPECT_NE(st.warnings[0].find("--lod " + std::to_string(s.lod) + ": "), std::string::npos) << st.warnings[0];
  EXPECT_NE(st.warnings[0].find("levels 1 to " + std::to_string(p->levels.size() - 1)), std::string::npos)
      << st.warnings[0];
  EXPECT_EQ(st.blocks_by_lod.begin()->first, int(p->levels.size()) - 1);
  // One level alone: no pyramid at all.
  s.lod = 1;
  RenderStats one;
  renderOpenCL(*p->levels[0], test::testDevice(), s, &one);
  ASSERT_EQ(one.warnings.size(), 1u);
  EXPECT_NE(one.warnings[0].find("has no pyramid levels (clvr convert --levels makes them)"), std::string::npos)
      << one.warnings[0];
  s.lod = -1;
  RenderStats automatic;
  renderOpenCL(*p->levels[0], test::testDevice(), s, &automatic);
  ASSERT_EQ(automatic.warnings.size(), 1u);
  EXPECT_EQ(automatic.warnings[0].rfind("--lod auto: ", 0), 0u) << automatic.warnings[0];
  s.lod = int(p->levels.size()) - 1;
  RenderStats within;
  renderOpenCL(p->ptrs(), test::testDevice(), s, &within);
  EXPECT_TRUE(within.warnings.empty());
}

TEST(Lod, ProjectionsAtLevelOneSampleLikeLevelOneAlone) {
  // The projection modes take LOD as compositing does; their value culling
  // bounds a level-1 block by level 1's brick ranges (the tent filter may
  // spread a value past the level-0 bricks of the block).
  auto p = makePyramid(65, 8);
  ASSERT_GE(p->levels.size(), 2u);
  RenderSettings s = test::baseSettings(64, 48);
  s.tf.points = {{0, 0.1, 0.2, 0.8, 0.3}, {128, 1, 0.6, 0.1, 0.7}, {255, 1, 1, 1, 1}};
  s.camera.azimuth = 20;
  s.camera.elevation = 30;
  s.step = 0.7;
  s.lod = 1;
  s.device_mem = test::budgetForBlocks(*p->levels[0], s, 20 * 20 * 20);
  for (const RenderMode m : {RenderMode::Mip, RenderMode::Minip, RenderMode::Average}) {
    s.mode = m;
    const ImageRGBA ref = renderReference(*p->levels[1], s);
    for (const KernelChoice k : {KernelChoice::Cpu, KernelChoice::Gpu}) {
      s.kernel = k;
      RenderStats st;
      const ImageRGBA img = renderOpenCL(p->ptrs(), test::testDevice(), s, &st);
      const float diff = maxAbsDifference(img, ref);
      std::printf("  %-7s %s: %d blocks rendered at level %d; max |diff| vs the level-1 reference = %.3g\n",
                  projectionName(m), st.kernel.c_str(), st.blocks_rendered, st.blocks_by_lod.begin()->first, diff);
      EXPECT_EQ(st.blocks_by_lod.size(), 1u);
      EXPECT_EQ(st.blocks_by_lod.begin()->first, 1);
      EXPECT_GE(st.blocks_total, 8);
      EXPECT_LE(diff, 1e-5f);
    }
    EXPECT_GT(test::meanAlpha(ref), 0.05);
  }
}

}  // namespace
}  // namespace clvr
