#include "util/side_by_side.h"

#include <cmath>

#include <gtest/gtest.h>

namespace clvr {
namespace {

TEST(SideBySide, MedianTakesTheMiddleOrTheMeanOfTheMiddleTwo) {
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median({}), 0.0);
}

TEST(SideBySide, ARoundsCommonSlowdownCancelsWhereRawMediansFollowIt) {
  // Two identical candidates, 1 s each on a quiet machine, 5 rounds; the
  // machine runs at half speed from A's run in round 1 to B's in round 3
  // (b), or to A's in round 3 (b2: the phase ends within the round).
  const double s2 = std::sqrt(2.0);
  const std::vector<double> a{1, 2, 2, 2, 1}, b{1, 1, 2, 2, 2}, b2{1, 1, 1, 2, 2};
  // Rounds' geometric means 1, s2, 2, 2, s2 (median s2); A's times over
  // them 1, s2, 1, 1, 1/s2 and B's 1, 1/s2, 1, 1, s2: medians 1, so both
  // are s2 seconds.
  std::vector<double> p = pairedMedians({a, b});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0], s2, 1e-12);
  EXPECT_NEAR(p[1], s2, 1e-12);
  // With b2 the raw medians part (2 s against 1 s), the paired ones do not:
  // means 1, s2, s2, 2, s2; A's relatives 1, s2, s2, 1, 1/s2 and B's
  // 1, 1/s2, 1/s2, 1, s2, both of median 1.
  EXPECT_EQ(median(a), 2.0);
  EXPECT_EQ(median(b2), 1.0);
  p = pairedMedians({a, b2});
  EXPECT_NEAR(p[0], s2, 1e-12);
  EXPECT_NEAR(p[1], s2, 1e-12);
  // A real difference survives: C twice A's time in every round.
  const std::vector<double> c{2, 4, 4, 4, 2};
  p = pairedMedians({a, c});
  EXPECT_NEAR(p[1] / p[0], 2.0, 1e-12);
  // Only the rounds every candidate has count (here round 0: 1 s and 2 s);
  // with none, nothing.
  p = pairedMedians({{1, 2, 3}, {2}});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0], 1.0, 1e-12);
  EXPECT_NEAR(p[1], 2.0, 1e-12);
  EXPECT_TRUE(pairedMedians({{1.0}, {}}).empty());
  EXPECT_TRUE(pairedMedians({}).empty());
}

}  // namespace
}  // namespace clvr
