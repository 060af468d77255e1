// Cutting the BSP's top levels into one region per rank (rank_partition.h).
#include "mpi/rank_partition.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/error.h"

namespace clvr {
namespace {

struct Cutter {
  Index3 grid;
  const std::vector<double>& cost;
  const std::vector<double>& speed;
  RankPartition& out;

  double costOf(const Box3& b) const {
    double c = 0.0;
    for (int64_t z = b.lo[2]; z < b.hi[2]; ++z)
      for (int64_t y = b.lo[1]; y < b.hi[1]; ++y)
        for (int64_t x = b.lo[0]; x < b.hi[0]; ++x) c += cost[size_t((z * grid[1] + y) * grid[0] + x)];
    return c;
  }
  double speedOf(int a, int b) const { return std::accumulate(speed.begin() + a, speed.begin() + b, 0.0); }

  int build(const Box3& box, int a, int b) {
    const int id = int(out.tree.nodes.size());
    out.tree.nodes.push_back(BspNode{box});
    if (b - a == 1) {
      BspLeaf leaf;
      leaf.bricks = box;
      leaf.empty = box.empty();
      CLVR_CHECK(int(out.tree.leaves.size()) == a);  // leaves come in rank order
      out.tree.nodes[size_t(id)].leaf = a;
      out.tree.leaves.push_back(leaf);
      out.cost.push_back(costOf(box) / std::max(speed[size_t(a)], 1e-30));
      return id;
    }
    const int mid = a + (b - a) / 2;
    const double target = speedOf(a, mid) / std::max(speedOf(a, b), 1e-30);
    const double total = costOf(box);
    // With no cost at all (everything transparent) balance the bricks.
    const auto share = [&](const Box3& lo) {
      return total > 0.0 ? costOf(lo) / total : double(lo.count()) / double(std::max<int64_t>(box.count(), 1));
    };
    int best_axis = -1;
    int64_t best_split = 0;
    double best_err = 1e300;
    int64_t best_len = -1;
    for (int ax = 0; ax < 3; ++ax)
      for (int64_t s = box.lo[ax] + 1; s < box.hi[ax]; ++s) {
        Box3 lo = box;
        lo.hi[ax] = s;
        const double err = std::abs(share(lo) - target);
        const bool better = err < best_err - 1e-12 || (err <= best_err + 1e-12 && box.extent(ax) > best_len);
        if (better) best_err = err, best_axis = ax, best_split = s, best_len = box.extent(ax);
      }
    if (best_axis < 0) {
      // One brick (or none) for several ranks: the first takes it, the rest get nothing.
      best_axis = 0;
      best_split = box.hi[0];
    }
    Box3 lo = box, hi = box;
    lo.hi[best_axis] = best_split;
    hi.lo[best_axis] = best_split;
    const int l = build(lo, a, mid);
    const int h = build(hi, mid, b);
    BspNode& n = out.tree.nodes[size_t(id)];
    n.axis = best_axis;
    n.split = best_split;
    n.child[0] = l;
    n.child[1] = h;
    return id;
  }
};

}  // namespace

std::vector<double> brickCosts(const BrickSource& src, const PartitionLimits& limits,
                               const std::vector<uint8_t>& empty) {
  const Index3 g = src.brickGrid();
  std::vector<double> out(size_t(src.brickCount()), 0.0);
  const CostModel& c = limits.cost;
  for (int64_t z = 0; z < g[2]; ++z)
    for (int64_t y = 0; y < g[1]; ++y)
      for (int64_t x = 0; x < g[0]; ++x) {
        const size_t i = size_t((z * g[1] + y) * g[0] + x);
        if (!empty.empty() && empty[i]) continue;
        const BlockWork w = blockWork(src, limits, Box3{{x, y, z}, {x + 1, y + 1, z + 1}});
        // The additive terms only: a block's fixed and per-ray costs belong
        // to the blocks each rank's own BSP makes, not to bricks.
        out[i] = w.samples * c.sample_s + w.skipped * c.skip_s + w.hits * c.hit_s +
                 double(w.bytes_read) * c.read_byte_s +
                 double(w.bytes_cached) * c.cache_byte_s + double(w.bytes_uploaded) * c.upload_byte_s +
                 w.disk_reads * c.read_op_s;
      }
  return out;
}

RankPartition cutRanks(const Index3& grid, int64_t brick_size, const std::vector<double>& brick_cost,
                       const std::vector<double>& speed) {
  CLVR_CHECK(!speed.empty());
  CLVR_CHECK(int64_t(brick_cost.size()) == grid[0] * grid[1] * grid[2]);
  RankPartition p;
  p.tree.brick_size = brick_size;
  Cutter c{grid, brick_cost, speed, p};
  c.build(Box3{{0, 0, 0}, grid}, 0, int(speed.size()));
  return p;
}

std::vector<int> rankOrder(const RankPartition& p, const ResolvedCamera& cam, const VolumeInfo& v) {
  return castOrder(p.tree, cam, v);  // as the Renderer orders its leaves
}

std::vector<int64_t> serializeRanks(const RankPartition& p) {
  std::vector<int64_t> d{p.tree.brick_size, int64_t(p.tree.nodes.size()), int64_t(p.tree.leaves.size())};
  const auto box = [&](const Box3& b) {
    for (int a = 0; a < 3; ++a) d.push_back(b.lo[a]);
    for (int a = 0; a < 3; ++a) d.push_back(b.hi[a]);
  };
  for (const BspNode& n : p.tree.nodes) {
    box(n.bricks);
    d.insert(d.end(), {n.axis, n.split, n.child[0], n.child[1], n.leaf});
  }
  for (size_t i = 0; i < p.tree.leaves.size(); ++i) {
    box(p.tree.leaves[i].bricks);
    d.push_back(int64_t(std::llround(p.cost[i] * 1e12)));  // picoseconds
  }
  return d;
}

RankPartition deserializeRanks(const std::vector<int64_t>& d) {
  RankPartition p;
  size_t k = 0;
  const auto next = [&] {
    CLVR_CHECK(k < d.size());
    return d[k++];
  };
  const auto box = [&] {
    Box3 b;
    for (int a = 0; a < 3; ++a) b.lo[a] = next();
    for (int a = 0; a < 3; ++a) b.hi[a] = next();
    return b;
  };
  p.tree.brick_size = next();
  const int64_t nodes = next(), leaves = next();
  for (int64_t i = 0; i < nodes; ++i) {
    BspNode n;
    n.bricks = box();
    n.axis = int(next());
    n.split = next();
    n.child[0] = int(next());
    n.child[1] = int(next());
    n.leaf = int(next());
    p.tree.nodes.push_back(n);
  }
  for (int64_t i = 0; i < leaves; ++i) {
    BspLeaf l;
    l.bricks = box();
    l.empty = l.bricks.empty();
    p.tree.leaves.push_back(l);
    p.cost.push_back(double(next()) * 1e-12);
  }
  return p;
}

}  // namespace clvr
