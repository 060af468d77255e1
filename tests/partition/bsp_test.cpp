// The semi-adaptive BSP: leaves tile the volume, respect the limits, adapt
// to empty space, and come out in a valid visibility order from any eye.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "partition/alternatives.h"
#include "partition/bsp.h"
#include "support/scenes.h"
#include "util/error.h"

namespace clvr {
namespace {

PartitionLimits bytesLimit(uint64_t bytes) { return PartitionLimits{bytes, {1 << 20, 1 << 20, 1 << 20}}; }

TEST(Bsp, AVolumeThatFitsIsOneBlock) {
  auto src = test::fieldVolume("smooth", 50, DType::U8, 16);
  const BspTree t = buildBsp(*src, bytesLimit(50 * 50 * 50), {});
  ASSERT_EQ(t.leaves.size(), 1u);
  EXPECT_EQ(t.leaves[0].core, (Box3{{0, 0, 0}, {50, 50, 50}}));
}

TEST(Bsp, LeavesTileTheVolumeAndFitTheLimits) {
  auto src = test::fieldVolume("smooth", 77, DType::U16, 16);
  const PartitionLimits lim{40000, {30, 1 << 20, 1 << 20}};
  const BspTree t = buildBsp(*src, lim, {});
  std::vector<int> owner(size_t(77 * 77 * 77), 0);
  std::set<std::array<int64_t, 3>> sizes;
  for (const BspLeaf& l : t.leaves) {
    EXPECT_LE(l.bytes, lim.max_block_bytes);
    EXPECT_LE(l.data.extent(0), 30);
    EXPECT_EQ(l.data, growClamped(l.core, 2, src->info().dims));
    sizes.insert({l.core.extent(0), l.core.extent(1), l.core.extent(2)});
    for (int64_t z = l.core.lo[2]; z < l.core.hi[2]; ++z)
      for (int64_t y = l.core.lo[1]; y < l.core.hi[1]; ++y)
        for (int64_t x = l.core.lo[0]; x < l.core.hi[0]; ++x) owner[size_t((z * 77 + y) * 77 + x)]++;
  }
  for (int c : owner) ASSERT_EQ(c, 1) << "every sample has exactly one owner block";
  EXPECT_GE(sizes.size(), 2u) << "semi-adaptive: leaves of different sizes";
  std::printf("  %zu leaves, %zu distinct sizes\n", t.leaves.size(), sizes.size());
}

TEST(Bsp, OneBrickThatDoesNotFitIsABudgetError) {
  auto src = test::fieldVolume("smooth", 40, DType::U8, 20);
  EXPECT_THROW(buildBsp(*src, bytesLimit(1000), {}), BudgetError);
}

TEST(Bsp, SplitsSeparateEmptyFromOccupiedBricks) {
  // 4x4x4 bricks; only the bricks with x = 0 are occupied. A budget of half
  // the volume forces splits; the first plane should cut off the empty part
  // so that one leaf holds every occupied brick and the rest is culled.
  auto src = test::fieldVolume("smooth", 64, DType::U8, 16);
  std::vector<uint8_t> empty(64, 1);
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y) empty[size_t((z * 4 + y) * 4)] = 0;
  const BspTree t = buildBsp(*src, bytesLimit(20 * 68 * 68), empty);
  int occupied = 0;
  for (const BspLeaf& l : t.leaves) {
    if (!l.empty) {
      ++occupied;
      EXPECT_EQ(l.bricks.lo[0], 0);
      EXPECT_EQ(l.bricks.hi[0], 1);
    }
  }
  EXPECT_EQ(occupied, 1);
}

// Entry distance of a ray into a box, or -1 when it misses.
double entry(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi) {
  double t0 = 0, t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return -1;
      continue;
    }
    double u = (lo[a] - o[a]) / d[a], v = (hi[a] - o[a]) / d[a];
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return t0 < t1 - 1e-9 ? t0 : -1;  // a proper crossing, not a graze
}

void expectVisibilityOrder(const BspTree& t);

TEST(Bsp, FrontToBackIsAVisibilityOrderFromRandomEyes) {
  auto src = test::fieldVolume("smooth", 90, DType::U8, 10);
  const BspTree t = buildBsp(*src, bytesLimit(30000), {});
  ASSERT_GE(t.leaves.size(), 20u);
  expectVisibilityOrder(t);
}

// Every sample has exactly one owner leaf.
void expectTiles(const BspTree& t, const Index3& dims) {
  std::vector<int> owner(size_t(dims[0] * dims[1] * dims[2]), 0);
  for (const BspLeaf& l : t.leaves)
    for (int64_t z = l.core.lo[2]; z < l.core.hi[2]; ++z)
      for (int64_t y = l.core.lo[1]; y < l.core.hi[1]; ++y)
        for (int64_t x = l.core.lo[0]; x < l.core.hi[0]; ++x) owner[size_t((z * dims[1] + y) * dims[0] + x)]++;
  for (int c : owner) ASSERT_EQ(c, 1);
}

TEST(PartitionAlternatives, UniformBlocksHaveTheirEdgeAndTileTheVolume) {
  auto src = test::fieldVolume("smooth", 90, DType::U8, 10);
  const BspTree t = buildUniform(*src, 30, {});
  EXPECT_EQ(t.leaves.size(), 27u);
  for (const BspLeaf& l : t.leaves)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(l.core.extent(a), 30);
  expectTiles(t, src->info().dims);
  expectVisibilityOrder(t);
  EXPECT_THROW(buildUniform(*src, 25, {}), InputError);
}

TEST(PartitionAlternatives, OctreeSubdividesMixedSpaceDownToBricks) {
  auto src = test::fieldVolume("smooth", 80, DType::U8, 10);  // 8^3 bricks
  std::vector<uint8_t> empty(512, 1);
  empty[0] = 0;  // one occupied corner brick
  const BspTree t = buildOctree(*src, bytesLimit(1u << 30), empty);
  int occupied = 0;
  for (const BspLeaf& l : t.leaves) occupied += l.empty ? 0 : 1;
  EXPECT_EQ(occupied, 1);
  EXPECT_EQ(t.leaves.size(), 1u + 3u * 3u) << "three levels, each cutting off an empty half in x, y and z";
  expectTiles(t, src->info().dims);
  expectVisibilityOrder(t);
}

void expectVisibilityOrder(const BspTree& t) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-100, 190), dir(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const bool parallel = trial % 4 == 3;
    const glm::dvec3 eye(pos(rng), pos(rng), pos(rng));
    const glm::dvec3 view = glm::normalize(glm::dvec3(dir(rng), dir(rng), dir(rng)));
    const std::vector<int> order = parallel ? t.frontToBackParallel(view) : t.frontToBack(eye);
    ASSERT_EQ(order.size(), t.leaves.size());
    std::vector<int> rank(order.size());
    for (size_t i = 0; i < order.size(); ++i) rank[size_t(order[i])] = int(i);
    for (int ray = 0; ray < 50; ++ray) {
      // Perspective rays leave the eye; parallel rays share `view`.
      const glm::dvec3 d = parallel ? view : glm::normalize(glm::dvec3(dir(rng), dir(rng), dir(rng)));
      const glm::dvec3 o = parallel ? glm::dvec3(pos(rng), pos(rng), pos(rng)) - 400.0 * view : eye;
      std::vector<std::pair<double, int>> hits;
      for (size_t i = 0; i < t.leaves.size(); ++i) {
        const Box3& c = t.leaves[i].core;
        const double e = entry(o, d, glm::dvec3(c.lo[0], c.lo[1], c.lo[2]), glm::dvec3(c.hi[0], c.hi[1], c.hi[2]));
        if (e >= 0) hits.push_back({e, rank[i]});
      }
      std::sort(hits.begin(), hits.end());
      for (size_t i = 1; i < hits.size(); ++i) {
        ASSERT_LT(hits[i - 1].second, hits[i].second) << "a block was composited before one in front of it";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 2 * int(t.leaves.size()));
}

}  // namespace
}  // namespace clvr
