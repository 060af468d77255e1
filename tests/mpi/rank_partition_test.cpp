// The rank partition: P disjoint convex regions covering the brick grid,
// balanced by cost and by each rank's speed, ordered front to back as the
// BSP orders them; each rank's own BSP never mixes its bricks with others'.
#include <gtest/gtest.h>

#include <numeric>

#include "mpi/rank_device.h"
#include "mpi/rank_partition.h"
#include "support/scenes.h"

namespace clvr {
namespace {

TEST(RankPartition, RegionsAreDisjointCoverTheGridAndBalanceTheCost) {
  const Index3 grid{6, 5, 4};
  std::vector<double> cost(120);
  for (size_t i = 0; i < cost.size(); ++i) cost[i] = 1.0 + double(i % 7);  // uneven bricks
  for (int p = 1; p <= 9; ++p) {
    const RankPartition part = cutRanks(grid, 16, cost, std::vector<double>(size_t(p), 1.0));
    ASSERT_EQ(part.ranks(), p);
    std::vector<int> owner(120, 0);
    for (int r = 0; r < p; ++r) {
      const Box3& b = part.region(r);
      for (int64_t z = b.lo[2]; z < b.hi[2]; ++z)
        for (int64_t y = b.lo[1]; y < b.hi[1]; ++y)
          for (int64_t x = b.lo[0]; x < b.hi[0]; ++x) owner[size_t((z * 5 + y) * 6 + x)]++;
    }
    for (const int o : owner) ASSERT_EQ(o, 1) << p << " ranks";
    const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
    const double mx = *std::max_element(part.cost.begin(), part.cost.end());
    std::printf("  %d ranks: max/mean cost %.3f\n", p, mx / (total / p));
    EXPECT_LE(mx / (total / p), p <= 4 ? 1.25 : 1.6) << p << " ranks";
  }
}

TEST(RankPartition, AFasterRankGetsMoreWork) {
  const Index3 grid{8, 1, 1};
  const std::vector<double> cost(8, 1.0);
  const RankPartition part = cutRanks(grid, 16, cost, {3.0, 1.0});
  EXPECT_EQ(part.region(0).count(), 6);  // three times the speed: 6 of 8 bricks
  EXPECT_EQ(part.region(1).count(), 2);
}

TEST(RankPartition, TransparentBricksCostNothingSoRanksShareTheOccupiedOnes) {
  const Index3 grid{8, 1, 1};
  std::vector<double> cost(8, 0.0);
  cost[6] = cost[7] = 1.0;
  const RankPartition part = cutRanks(grid, 16, cost, {1.0, 1.0});
  EXPECT_DOUBLE_EQ(part.cost[0], 1.0);
  EXPECT_DOUBLE_EQ(part.cost[1], 1.0);
}

TEST(RankPartition, MoreRanksThanBricksLeavesSomeEmpty) {
  const RankPartition part = cutRanks({2, 1, 1}, 16, {1.0, 1.0}, std::vector<double>(3, 1.0));
  int64_t bricks = 0;
  for (int r = 0; r < 3; ++r) bricks += part.region(r).empty() ? 0 : part.region(r).count();
  EXPECT_EQ(bricks, 2);
}

TEST(RankPartition, SurvivesSerialization) {
  const RankPartition a = cutRanks({4, 3, 2}, 32, std::vector<double>(24, 0.5), std::vector<double>(5, 1.0));
  const RankPartition b = deserializeRanks(serializeRanks(a));
  ASSERT_EQ(b.ranks(), 5);
  for (int r = 0; r < 5; ++r) EXPECT_EQ(a.region(r), b.region(r));
  EXPECT_EQ(a.tree.frontToBack({10, 70, 5}), b.tree.frontToBack({10, 70, 5}));
}

TEST(RankPartition, EachRanksBspStaysInsideItsRegion) {
  auto src = test::fieldVolume("smooth", 64, DType::U8, 16);  // 4^3 bricks
  const Box3 region{{1, 0, 0}, {3, 4, 2}};
  PartitionLimits lim{uint64_t(1) << 30, {1 << 20, 1 << 20, 1 << 20}};
  lim.region = &region;
  const BspTree t = buildBsp(*src, lim, {});  // no brick transparent: only the region decides
  int inside = 0;
  for (const BspLeaf& l : t.leaves) {
    const Box3 in = intersect(l.bricks, region);
    if (in.empty()) {
      EXPECT_TRUE(l.empty);
    } else {
      EXPECT_EQ(in, l.bricks) << "a leaf mixes this rank's bricks with another's";
      inside += int(l.bricks.count());
    }
  }
  EXPECT_EQ(inside, 16);
}

TEST(RankPartition, RanksPickGpusRoundRobinByLocalRank) {
  EXPECT_EQ(deviceForRank(-1, 0, {1, 3}), 1);
  EXPECT_EQ(deviceForRank(-1, 1, {1, 3}), 3);
  EXPECT_EQ(deviceForRank(-1, 2, {1, 3}), 1);
  EXPECT_EQ(deviceForRank(2, 1, {1, 3}), 2);  // --device wins
  EXPECT_EQ(deviceForRank(-1, 5, {}), -1);    // no GPU: the default device
}

}  // namespace
}  // namespace clvr
