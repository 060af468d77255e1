// The host side of shading and iso mode: the iso step limit, iso range
// culling's rule, the ghost check, and the shared shading functions' closed
// forms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/opencl/cl_renderer.h"
#include "render/scene/shading.h"
#include "render/scene/preintegration.h"
#include "store/memory_source.h"
#include "support/expect_throw.h"
#include "util/error.h"

namespace clvr {
namespace {

/// `stmt` throws E whose message holds `text`.
#define EXPECT_THROW_MSG(stmt, E, text) \
  EXPECT_NE(test::messageOf<E>([&] { stmt; }).find(text), std::string::npos) << #stmt

TEST(Shading, IsoStepAboveNinetyNinePercentOfTheSmallestSpacingIsAnError) {
  RenderSettings s;
  s.mode = RenderMode::Iso;
  s.iso = 10.0;
  const glm::dvec3 spacing(2.0, 0.5, 1.0);
  s.step = 0.495;
  EXPECT_NO_THROW(checkIsoStep(s, spacing));
  s.step = 0.5;
  EXPECT_THROW_MSG(checkIsoStep(s, spacing), InputError, "--step 0.5: --mode iso needs a step of at most");
  s.step = 0.0;  // the default, half the smallest spacing
  EXPECT_NO_THROW(checkIsoStep(s, spacing));
  s.mode = RenderMode::Composite;
  s.step = 5.0;
  EXPECT_NO_THROW(checkIsoStep(s, spacing)) << "composite mode takes any step";
}

TEST(Shading, IsoCullingKeepsEveryBrickWhoseRangeHoldsTheValue) {
  BrickInfo b;
  b.has_range = true;
  b.vmin = 10.0f;
  b.vmax = 20.0f;
  EXPECT_FALSE(brickExcludesIso(b, 10.0));
  EXPECT_FALSE(brickExcludesIso(b, 20.0));
  EXPECT_FALSE(brickExcludesIso(b, 15.0));
  EXPECT_TRUE(brickExcludesIso(b, 9.9));
  EXPECT_TRUE(brickExcludesIso(b, 20.1));
  b.has_range = false;
  EXPECT_FALSE(brickExcludesIso(b, 100.0)) << "a brick without a range is read";
}

/// Four bricks of 16 along x (2 ghosts): 0 or 1, but 200 in x < 4 (brick 0
/// only: brick 1's data box starts at x = 14).
MemorySource fourBricksHotInTheFirst() {
  VolumeInfo v;
  v.dims = {64, 16, 16};
  v.dtype = DType::U8;
  std::vector<std::byte> data(size_t(v.voxelCount()));
  for (int64_t z = 0; z < 16; ++z)
    for (int64_t y = 0; y < 16; ++y)
      for (int64_t x = 0; x < 64; ++x)
        data[size_t((z * 16 + y) * 64 + x)] = std::byte(x < 4 ? 200 : (x + y + z) & 1);
  return MemorySource(std::move(data), v, 16, 2);
}

TEST(Shading, IsoCullingAtCoarserLevelsTakesTheRangesOfTheBricksTheirFilterReaches) {
  // Four bricks of 16 along x, 0 or 1 but for 200 in x < 4 (brick 0 only:
  // brick 1's data box starts at x = 14). At level l a brick takes the
  // ranges of the bricks within 2^(l+1) voxels of its core: 4 at level 1
  // and 16 at level 3 reach one brick, 32 at level 4 two, 64 at level 5 all.
  const MemorySource src = fourBricksHotInTheFirst();
  ASSERT_EQ(src.brickCount(), 4);
  using Culled = std::vector<uint8_t>;
  EXPECT_EQ(isoExcludedBricks(src, 100.0, 0), (Culled{0, 1, 1, 1})) << "level 0: each brick's own range";
  EXPECT_EQ(isoExcludedBricks(src, 100.0, 1), (Culled{0, 0, 1, 1}));
  EXPECT_EQ(isoExcludedBricks(src, 100.0, 3), (Culled{0, 0, 1, 1}));
  EXPECT_EQ(isoExcludedBricks(src, 100.0, 4), (Culled{0, 0, 0, 1}));
  EXPECT_EQ(isoExcludedBricks(src, 100.0, 5), (Culled{0, 0, 0, 0}));
  EXPECT_EQ(isoExcludedBricks(src, 0.5, 1), (Culled{0, 0, 0, 0})) << "every brick holds 0 and 1";
  EXPECT_EQ(isoExcludedBricks(src, 250.0, 5), (Culled{1, 1, 1, 1})) << "no brick reaches 250";
  for (int64_t i = 0; i < 4; ++i)
    EXPECT_EQ(isoExcludedBricks(src, 100.0, 0)[size_t(i)], brickExcludesIso(src.brick(i), 100.0) ? 1 : 0);
}

TEST(Shading, EachModeCullsTheBricksItsRaysCannotUse) {
  // The same four bricks: 200 in brick 0 only, 0 or 1 elsewhere. A transfer
  // function transparent below 100 culls bricks 1-3 in composite mode and
  // nothing in iso mode (which ignores it: iso 0.5 holds in every brick) or
  // in the projections; iso 100 culls by range (and at level 1 by the
  // ranges in reach); --no-cull culls nothing. The planner and, under MPI,
  // the ranks' regions take these same bricks (cullBricks).
  const MemorySource src = fourBricksHotInTheFirst();
  const VolumeInfo& v = src.info();
  RenderSettings s;
  s.tf.points = {{0, 1, 1, 1, 0}, {100, 1, 1, 1, 0}, {101, 1, 1, 1, 0.5}, {255, 1, 1, 1, 0.5}};
  const auto culled = [&](const RenderSettings& r, int level) {
    return cullBricks(src, r, classificationTable(r, r.stepFor(v.spacing)), level).empty;
  };
  using Culled = std::vector<uint8_t>;
  EXPECT_EQ(culled(s, 0), (Culled{0, 1, 1, 1})) << "composite: transparent bricks";
  s.mode = RenderMode::Mip;
  EXPECT_EQ(culled(s, 0), (Culled{0, 0, 0, 0})) << "mip takes every sample";
  s.mode = RenderMode::Iso;
  s.iso = 0.5;
  EXPECT_EQ(culled(s, 0), (Culled{0, 0, 0, 0})) << "iso ignores the transfer function";
  s.iso = 100.0;
  EXPECT_EQ(culled(s, 0), (Culled{0, 1, 1, 1}));
  EXPECT_EQ(culled(s, 1), (Culled{0, 0, 1, 1}));
  const BrickCulling iso = cullBricks(src, s, classificationTable(s, s.stepFor(v.spacing)), 0);
  EXPECT_GT(iso.occupied[0], 0.0f);
  EXPECT_EQ(iso.occupied[1], 0.0f) << "a culled brick has no samples";
  s.cull = false;
  EXPECT_EQ(culled(s, 0), (Culled{0, 0, 0, 0})) << "--no-cull";
  EXPECT_EQ(coarsestLevel(s, 5), 0);
  s.lod = 3;
  EXPECT_EQ(coarsestLevel(s, 5), 3);
  EXPECT_EQ(coarsestLevel(s, 2), 1);
  s.lod = -1;
  EXPECT_EQ(coarsestLevel(s, 5), 4) << "auto may pick any level";
}

TEST(Shading, GradientReadersNeedTwoGhostVoxels) {
  VolumeInfo v;
  v.dims = {16, 16, 16};
  v.dtype = DType::U8;
  const std::vector<std::byte> data(4096, std::byte{7});
  const MemorySource one(data.data(), v, 8, 1), two(data.data(), v, 8, 2);
  RenderSettings s;
  EXPECT_NO_THROW(checkGhostsForGradient(s, {&one})) << "unshaded composite reads no stencil";
  s.shading = true;
  EXPECT_NO_THROW(checkGhostsForGradient(s, {&two}));
  EXPECT_THROW_MSG(checkGhostsForGradient(s, {&one}), InputError, "--shading: ");
  EXPECT_THROW_MSG(checkGhostsForGradient(s, {&one}), InputError, "stores 1 ghost voxel per face");
  s.shading = false;
  s.mode = RenderMode::Iso;
  EXPECT_THROW_MSG(checkGhostsForGradient(s, {&two, &one}), InputError, "--mode iso: ");
}

TEST(Shading, BlinnPhongFactorsMatchTheirClosedForm) {
  ClvrShade sh{};
  sh.spacing = {2.0f, 1.0f, 1.0f, 0.0f};
  sh.material = {0.1f, 0.7f, 0.2f, 10.0f};
  // Direction in voxels (0.25, 0, 0.5): in world units (0.5, 0, 0.5).
  const float d[3] = {0.25f, 0.0f, 0.5f};
  const float g[3] = {0.0f, 0.0f, -3.0f};  // two-sided: the sign does not matter
  float rgba[4] = {0.2f, 0.4f, 0.6f, 0.5f};
  clvr_shade(rgba, g, d, &sh);
  const double c = 1.0 / std::sqrt(2.0), diffuse = 0.1 + 0.7 * c, specular = 0.2 * std::pow(c, 10.0);
  EXPECT_NEAR(rgba[0], 0.2 * diffuse + 0.5 * specular, 1e-6);
  EXPECT_NEAR(rgba[2], 0.6 * diffuse + 0.5 * specular, 1e-6);
  EXPECT_EQ(rgba[3], 0.5f) << "opacity is unchanged";
  // A zero or non-finite gradient: ka + kd, no highlight.
  const float zero[3] = {0.0f, 0.0f, 0.0f}, nan[3] = {std::nanf(""), 0.0f, 1.0f};
  for (const float* z : {zero, nan}) {
    float flat[4] = {0.2f, 0.4f, 0.6f, 0.5f};
    clvr_shade(flat, z, d, &sh);
    EXPECT_FLOAT_EQ(flat[1], 0.4f * 0.8f);
  }
}

TEST(Shading, StencilPointsClampToTheBoxAndGradientIsInWorldUnits) {
  ClvrShade sh{};
  sh.spacing = {2.0f, 1.0f, 0.5f, 0.0f};
  sh.box_hi = {9.0f, 9.0f, 9.0f, 0.0f};
  const float x[3] = {0.5f, 8.6f, 4.0f};
  float p[3];
  clvr_stencil_point(x, 0, -1.0f, &sh, p);
  EXPECT_EQ(p[0], 0.0f);
  EXPECT_EQ(p[1], 8.6f);
  clvr_stencil_point(x, 1, 1.0f, &sh, p);
  EXPECT_EQ(p[1], 9.0f);
  const float fp[3] = {3.0f, 1.0f, 2.0f}, fm[3] = {1.0f, 1.0f, 0.0f};
  float g[3];
  clvr_gradient(fp, fm, &sh, g);
  EXPECT_EQ(g[0], 0.5f);
  EXPECT_EQ(g[1], 0.0f);
  EXPECT_EQ(g[2], 2.0f);
}

TEST(Shading, BracketingFollowsTheConventionsProductRule) {
  EXPECT_TRUE(clvr_iso_brackets(1.0f, 3.0f, 2.0f));
  EXPECT_TRUE(clvr_iso_brackets(3.0f, 1.0f, 2.0f));
  EXPECT_TRUE(clvr_iso_brackets(2.0f, 2.0f, 2.0f)) << "f(n) = V";
  EXPECT_TRUE(clvr_iso_brackets(1.0f, 2.0f, 2.0f));
  EXPECT_FALSE(clvr_iso_brackets(3.0f, 3.0f, 2.0f));
  EXPECT_FALSE(clvr_iso_brackets(1.0f, 1.5f, 2.0f));
  EXPECT_FALSE(clvr_iso_brackets(std::nanf(""), 3.0f, 2.0f)) << "a NaN sample never brackets";
  // Differences whose product would underflow to 0 (and falsely bracket).
  EXPECT_FALSE(clvr_iso_brackets(2.0f + 1e-6f, 2.0f + 2e-6f, 2.0f));
  EXPECT_FALSE(clvr_iso_brackets(1e-30f, 2e-30f, 0.0f));
}

}  // namespace
}  // namespace clvr
