// The pre-integrated table: constant segments in closed form, a ramp segment
// against fine numerical integration, opacity independent of direction,
// colour dependent on it, and exact empty-space answers.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene/preintegration.h"

namespace clvr {
namespace {

TransferFunction twoPoint() {
  TransferFunction tf;
  tf.points = {{0, 1, 0, 0, 0.1}, {255, 0, 0, 1, 0.8}};
  tf.unit_distance = 2.0;
  return tf;
}

const clvr_float4& entry(const TfTable& t, int front, int back) {
  return t.entries[size_t(back) * size_t(t.size) + size_t(front)];
}

TEST(Preintegration, ConstantSegmentsAreTheOpacityCorrectedTransferFunction) {
  const TransferFunction tf = twoPoint();
  const double step = 0.7;
  const TfTable t = buildPreintTable(tf, step, 256);
  ASSERT_EQ(t.size, 256);
  ASSERT_TRUE(t.preintegrated);
  for (int i : {0, 100, 255}) {
    const auto c = tf.evaluate(255.0 * i / 255.0);
    const double alpha = 1.0 - std::pow(1.0 - c[3], step / tf.unit_distance);
    EXPECT_NEAR(entry(t, i, i).w, alpha, 1e-6) << i;
    EXPECT_NEAR(entry(t, i, i).x, c[0] * alpha, 1e-6) << i;
    EXPECT_NEAR(entry(t, i, i).z, c[2] * alpha, 1e-6) << i;
  }
}

TEST(Preintegration, RampSegmentsMatchFineIntegrationAndOpacityIsSymmetric) {
  const TransferFunction tf = twoPoint();
  const double step = 1.5;
  const TfTable t = buildPreintTable(tf, step, 256);
  const int i = 20, j = 230;
  // Front to back along the segment with 100000 substeps.
  double acc[4] = {0, 0, 0, 0};
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double v = i + (j - i) * (k + 0.5) / n;
    const auto c = tf.evaluate(v);
    const double a = 1.0 - std::pow(1.0 - c[3], step / n / tf.unit_distance), w = (1 - acc[3]) * a;
    for (int q = 0; q < 3; ++q) acc[q] += w * c[size_t(q)];
    acc[3] += w;
  }
  const clvr_float4& e = entry(t, i, j);
  std::printf("  segment 20 -> 230: table (%.5f %.5f %.5f %.5f), fine (%.5f %.5f %.5f %.5f)\n", e.x, e.y, e.z, e.w,
              acc[0], acc[1], acc[2], acc[3]);
  EXPECT_NEAR(e.x, acc[0], 2e-5);
  EXPECT_NEAR(e.z, acc[2], 2e-5);
  EXPECT_NEAR(e.w, acc[3], 2e-5);
  // The optical depth does not depend on direction; the colour does (red
  // in front is seen unattenuated going up, attenuated going down).
  const clvr_float4& back = entry(t, j, i);
  EXPECT_NEAR(back.w, e.w, 1e-6);
  EXPECT_GT(e.x, back.x + 0.01);
  EXPECT_LT(e.z, back.z - 0.01);
}

TEST(Preintegration, TransparentOverIsExactForTheTable) {
  TransferFunction tf;
  tf.points = {{0, 0, 0, 0, 0}, {100, 0, 0, 0, 0}, {101, 1, 1, 1, 0.5}, {255, 1, 1, 1, 0.5}};
  const TfTable t = buildPreintTable(tf, 0.5, 256);
  EXPECT_TRUE(t.transparentOver(0, 99.5));
  EXPECT_TRUE(t.transparentOver(10, 100));
  EXPECT_FALSE(t.transparentOver(10, 100.6));
  EXPECT_FALSE(t.transparentOver(200, 210));
  // Every entry over a range reported transparent is exactly zero.
  for (int a = 0; a <= 100; ++a)
    for (int b = 0; b <= 100; ++b) ASSERT_EQ(entry(t, a, b).w, 0.0f) << a << " " << b;
}

TEST(Preintegration, ClassificationTableFollowsTheSetting) {
  RenderSettings s;
  s.tf = twoPoint();
  EXPECT_FALSE(classificationTable(s, 0.5).preintegrated);
  EXPECT_EQ(classificationTable(s, 0.5).size, 4096);
  s.classify = Classify::Preintegrated;
  const TfTable a = classificationTable(s, 0.5);
  EXPECT_TRUE(a.preintegrated);
  EXPECT_EQ(a.entries.size(), 256u * 256u);
  // A different step is a different table, not the kept one.
  const TfTable b = classificationTable(s, 1.0);
  EXPECT_GT(entry(b, 50, 50).w, entry(a, 50, 50).w);
}

}  // namespace
}  // namespace clvr
