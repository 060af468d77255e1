// The host side of the projection modes without a device: the accumulator
// rules of kernels/shared/projection.h, the uncorrected table, and the block
// bounds the value culling relies on (an upper bound of every sample a block
// can take; nothing culled where a brick has no range).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/scene/projection.h"
#include "shared/projection.h"
#include "support/scenes.h"

namespace clvr {
namespace {

TEST(ProjectionAccumulator, MergesInAnyOrderAndSkipsNaN) {
  const float values[] = {3.0f, std::numeric_limits<float>::quiet_NaN(), -2.0f, 7.5f, INFINITY, 1.0f};
  for (const int mode : {CLVR_PROJECT_MIP, CLVR_PROJECT_MINIP, CLVR_PROJECT_AVERAGE}) {
    float v = clvr_project_identity(mode), n = 0;
    for (const float x : values) clvr_project_add(mode, &v, &n, x);
    // Split into two "blocks" merged the other way round.
    float a = clvr_project_identity(mode), an = 0, b = clvr_project_identity(mode), bn = 0;
    for (int i = 0; i < 3; ++i) clvr_project_add(mode, &a, &an, values[i]);
    for (int i = 3; i < 6; ++i) clvr_project_add(mode, &b, &bn, values[i]);
    clvr_project_merge(mode, &b, &bn, a, an);
    EXPECT_EQ(n, 5.0f) << mode;  // the NaN is not taken
    EXPECT_EQ(bn, n);
    EXPECT_EQ(b, v);
    EXPECT_EQ(v, mode == CLVR_PROJECT_MIP ? INFINITY : mode == CLVR_PROJECT_MINIP ? -2.0f : INFINITY);
  }
  float v = clvr_project_identity(CLVR_PROJECT_AVERAGE), n = 0;
  clvr_project_add(CLVR_PROJECT_AVERAGE, &v, &n, INFINITY);
  clvr_project_add(CLVR_PROJECT_AVERAGE, &v, &n, -INFINITY);
  const clvr_float4 table[2] = {{0.5f, 0.5f, 0.5f, 1.0f}, {1.0f, 1.0f, 1.0f, 1.0f}};
  float rgba[4];
  clvr_project_resolve(CLVR_PROJECT_AVERAGE, table, 2, 0.0f, 1.0f, v, n, rgba);
  EXPECT_EQ(rgba[3], 0.0f) << "the mean of +Inf and -Inf is NaN: empty";
  clvr_project_resolve(CLVR_PROJECT_MIP, table, 2, 0.0f, 1.0f, -INFINITY, 0.0f, rgba);
  EXPECT_EQ(rgba[3], 0.0f) << "no sample: 0";
  clvr_project_resolve(CLVR_PROJECT_MIP, table, 2, 0.0f, 1.0f, -INFINITY, 1.0f, rgba);
  EXPECT_EQ(rgba[0], 0.5f) << "a -Inf sample is the table's start";
  EXPECT_TRUE(clvr_project_settled(CLVR_PROJECT_MIP, 5.0f, 1.0f, 5.0f));
  EXPECT_FALSE(clvr_project_settled(CLVR_PROJECT_MIP, 5.0f, 0.0f, 5.0f)) << "a pixel without a sample is open";
  EXPECT_FALSE(clvr_project_settled(CLVR_PROJECT_MIP, 4.9f, 1.0f, 5.0f));
  EXPECT_TRUE(clvr_project_settled(CLVR_PROJECT_MINIP, 5.0f, 1.0f, 5.0f));
  EXPECT_FALSE(clvr_project_settled(CLVR_PROJECT_AVERAGE, 5.0f, 1.0f, 5.0f));
}

TEST(ProjectionTable, HoldsTheTransferFunctionWithoutOpacityCorrection) {
  TransferFunction tf;
  tf.points = {{0, 0.2, 0.4, 0.6, 0.1}, {100, 1.0, 0.5, 0.0, 0.8}};
  tf.unit_distance = 3.0;
  const TfTable t = buildUncorrectedTfTable(tf, 101);
  for (const int i : {0, 37, 100}) {
    const auto c = tf.evaluate(double(i));
    EXPECT_FLOAT_EQ(t.entries[size_t(i)].w, float(c[3])) << i;
    EXPECT_FLOAT_EQ(t.entries[size_t(i)].x, float(c[0] * c[3])) << i;
    EXPECT_FLOAT_EQ(t.entries[size_t(i)].z, float(c[2] * c[3])) << i;
  }
}

TEST(ProjectionBound, BoundsEverySampleOfTheBlockAndCullsNothingWithoutRanges) {
  // Bricks of 4, ghost 2: a block owning [4, 8)^3 reads voxels up to 8 (its
  // bases' +1 neighbours), which the brick ranges (data boxes) cover.
  const auto src = test::indexVolume({16, 16, 16}, DType::F32, 4, [](int64_t i, int64_t j, int64_t k) {
    // The last brick and its ghosts all NaN: no range is recorded for it.
    if (i >= 10 && j >= 10 && k >= 10) return std::numeric_limits<double>::quiet_NaN();
    return double(i + 16 * j + 256 * k);
  });
  const Box3 block{{4, 4, 4}, {8, 8, 8}};
  const float vmax = projectionBound(RenderMode::Mip, *src, block);
  const float vmin = projectionBound(RenderMode::Minip, *src, block);
  EXPECT_GE(vmax, float(8 + 16 * 8 + 256 * 8)) << "the +1 neighbour of the last base voxel";
  EXPECT_LE(vmax, float(10 + 16 * 10 + 256 * 10)) << "no brick beyond the ghosts";
  EXPECT_LE(vmin, float(4 + 16 * 4 + 256 * 4));
  EXPECT_TRUE(std::isinf(projectionBound(RenderMode::Average, *src, block)));
  // The all-NaN brick: a memory source records every range, so a block of
  // it alone takes no sample (NaN: culled), and next to others it adds
  // nothing to their bound.
  const Box3 nan_block{{12, 12, 12}, {16, 16, 16}};
  for (const RenderMode m : {RenderMode::Mip, RenderMode::Minip, RenderMode::Average})
    EXPECT_TRUE(std::isnan(projectionBound(m, *src, nan_block)));
  const float around = projectionBound(RenderMode::Mip, *src, Box3{{8, 8, 8}, {16, 16, 16}});
  EXPECT_LT(around, INFINITY);
  EXPECT_GE(around, float(11 + 16 * 15 + 256 * 9)) << "the largest finite value of the other bricks";
}

}  // namespace
}  // namespace clvr
