// BSP construction by the scored split rule (bsp.h) and its traversal.
#include "partition/bsp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "partition/alternatives.h"
#include "util/error.h"

namespace clvr {

BlockWork blockWork(const BrickSource& src, const PartitionLimits& limits, const Box3& bricks) {
  BlockWork w;
  Box3 core;
  const int64_t b = src.brickSize();
  for (int a = 0; a < 3; ++a) {
    core.lo[a] = bricks.lo[a] * b;
    core.hi[a] = std::min(src.info().dims[a], bricks.hi[a] * b);
  }
  w.bytes_uploaded =
      uint64_t(growClamped(core, src.ghost(), src.info().dims).count()) * uint64_t(dtypeBytes(src.info().dtype));
  w.bytes_read = w.bytes_uploaded;  // without a view: every byte counts as read at read_byte_s
  if (limits.view) {
    w.rays = limits.view->rays(bricks);
    w.samples = limits.view->samples(bricks);
    w.skipped = limits.view->skipped(bricks);
    w.hits = limits.view->hits(bricks);
    w.bytes_read = uint64_t(limits.view->diskBytes(bricks));
    w.bytes_cached = uint64_t(limits.view->cachedBytes(bricks));
    // Reads: one a block, for the share of its bricks on disk. A block's
    // bricks are hinted to the source together (BrickSource::willNeed), so
    // the disk queues all their runs at once and the block waits one
    // latency, not one per run: counted per run of bricks contiguous in the
    // file, Marschner-Lobb's 8 cubes (16 runs each) were priced 3.4 ms a
    // cold frame over 8 full-width slabs (1-3 runs) and read 1.4 ms faster.
    if (const double on_disk = limits.view->diskReads(bricks); on_disk > 0.0)
      w.disk_reads = on_disk / double(bricks.count());
  }
  return w;
}

std::vector<int> castOrder(const BspTree& tree, const ResolvedCamera& cam, const VolumeInfo& v) {
  return cam.ortho() ? tree.frontToBackParallel(cam.forward / v.spacing)
                     : tree.frontToBack((cam.eye - v.origin) / v.spacing);
}

namespace {

/// The bytes of one residency slot for the tree's rendered leaves (each
/// slot takes the largest shape), and (if asked) how many are rendered.
uint64_t treeSlotBytes(const BspTree& tree, const PartitionLimits& limits, uint64_t* blocks = nullptr) {
  Index3 dims{1, 1, 1};
  uint64_t voxels = 1, rendered = 0;
  for (const BspLeaf& l : tree.leaves) {
    if (l.empty) continue;
    ++rendered;
    for (int a = 0; a < 3; ++a) dims[a] = std::max(dims[a], l.data.extent(a));
    voxels = std::max(voxels, uint64_t(l.data.count()));
  }
  if (blocks) *blocks = rendered;
  return limits.slot_bytes(dims, voxels);
}

}  // namespace

double predictedFrameSeconds(const BspTree& tree, const BrickSource& src, const PartitionLimits& limits) {
  if (!limits.view) {
    double sum = 0.0;
    for (const BspLeaf& l : tree.leaves) sum += l.predicted_s;
    return sum;
  }
  std::vector<BlockWork> works;
  for (const int i : castOrder(tree, limits.view->camera(), src.info()))
    if (!tree.leaves[size_t(i)].empty) works.push_back(tree.leaves[size_t(i)].work);
  const uint64_t staging =
      limits.host_mem > 0 && limits.slot_bytes ? stagingBytes(limits.host_mem, treeSlotBytes(tree, limits)) : 0;
  return pipelinedSeconds(limits.cost, works, ReadAhead{limits.read_threads, staging});
}

double reuploadSeconds(const BspTree& tree, const PartitionLimits& limits) {
  if (!limits.slot_bytes || limits.resident_budget == 0) return 0.0;
  uint64_t blocks = 0;
  const uint64_t slot = treeSlotBytes(tree, limits, &blocks);
  double again = 0.0;
  for (const BspLeaf& l : tree.leaves)
    if (!l.empty) again += double(l.work.bytes_uploaded) * (limits.cost.cache_byte_s + limits.cost.upload_byte_s);
  const uint64_t slots = slot > 0 ? limits.resident_budget / slot : blocks;
  return slots >= blocks ? 0.0 : again;
}

namespace {

void predictLeaf(BspLeaf& l, const BrickSource& src, const PartitionLimits& limits) {
  l.work = leafWork(src, limits, l.bricks, &l.reach);
  l.predicted_s = predictSeconds(limits.cost, l.work);
}

}  // namespace

BlockWork leafWork(const BrickSource& src, const PartitionLimits& limits, const Box3& bricks, double* reach) {
  BlockWork w = blockWork(src, limits, bricks);
  *reach = limits.view && limits.view->attenuated() ? limits.view->reach(bricks) : -1.0;
  // As the renderer gates it (composite mode, where reach is known).
  w.gated = *reach >= 0.0 && *reach < kHiddenReach;
  if (limits.view) w.spread = limits.view->castSpread(bricks, limits.cost, limits.cast);
  return w;
}

void predictLeaves(BspTree& tree, const BrickSource& src, const PartitionLimits& limits) {
  for (BspLeaf& l : tree.leaves)
    if (!l.empty) predictLeaf(l, src, limits);
}

namespace {

// Regular grids with more blocks than this are not priced against the tree
// (pricing is linear in blocks; grids that fine are never the cheapest).
constexpr int64_t kMaxGridCandidateBlocks = 4096;

struct Builder {
  const BrickSource& src;
  const PartitionLimits& limits;
  const std::vector<uint8_t>& brick_empty;
  BspTree& tree;
  Index3 grid;
  // Prefix sums of empty bricks over the grid for O(1) box counts.
  std::vector<int64_t> empty_prefix;

  int64_t prefixAt(int64_t x, int64_t y, int64_t z) const {
    return empty_prefix[size_t((z * (grid[1] + 1) + y) * (grid[0] + 1) + x)];
  }
  int64_t emptyCount(const Box3& b) const {
    const auto& l = b.lo;
    const auto& h = b.hi;
    return prefixAt(h[0], h[1], h[2]) - prefixAt(l[0], h[1], h[2]) - prefixAt(h[0], l[1], h[2]) -
           prefixAt(h[0], h[1], l[2]) + prefixAt(l[0], l[1], h[2]) + prefixAt(l[0], h[1], l[2]) +
           prefixAt(h[0], l[1], l[2]) - prefixAt(l[0], l[1], l[2]);
  }

  Box3 coreOf(const Box3& bricks) const {
    Box3 c;
    const int64_t b = src.brickSize();
    for (int a = 0; a < 3; ++a) {
      c.lo[a] = bricks.lo[a] * b;
      c.hi[a] = std::min(src.info().dims[a], bricks.hi[a] * b);
    }
    return c;
  }
  Box3 dataOf(const Box3& bricks) const { return growClamped(coreOf(bricks), src.ghost(), src.info().dims); }
  uint64_t bytesOf(const Box3& bricks) const {
    return uint64_t(dataOf(bricks).count()) * uint64_t(dtypeBytes(src.info().dtype));
  }
  bool fits(const Box3& bricks) const {
    const Box3 d = dataOf(bricks);
    for (int a = 0; a < 3; ++a)
      if (d.extent(a) > limits.max_block_dims[a]) return false;
    return bytesOf(bricks) <= limits.max_block_bytes;
  }

  BlockWork workOf(const Box3& bricks) const { return blockWork(src, limits, bricks); }

  // The cost of rendering `bricks` as it is: max(1, bytes / max) blocks (a
  // fraction: ceil would favour lopsided cuts of boxes that must be cut
  // again anyway), each with its fixed cost, plus the box's work.
  double asIs(const Box3& bricks) const {
    const double blocks = std::max(1.0, double(bytesOf(bricks)) / double(limits.max_block_bytes));
    return predictSeconds(limits.cost, workOf(bricks)) + (blocks - 1.0) * limits.cost.block_s;
  }

  // The smallest box holding every occupied brick of `bricks` (empty if none).
  Box3 occupiedBox(const Box3& bricks) const {
    Box3 b = bricks;
    for (int a = 0; a < 3; ++a) {
      const auto slabOccupied = [&](int64_t i) {
        Box3 slab = b;
        slab.lo[a] = i;
        slab.hi[a] = i + 1;
        return emptyCount(slab) < slab.count();
      };
      while (b.lo[a] < b.hi[a] && !slabOccupied(b.lo[a])) ++b.lo[a];
      while (b.hi[a] > b.lo[a] && !slabOccupied(b.hi[a] - 1)) --b.hi[a];
      if (b.lo[a] >= b.hi[a]) return Box3{};
    }
    return b;
  }

  // What a box may cost once cut down further: zero when wholly empty, else
  // the box around its occupied bricks rendered as it is. This looks past
  // the next cut, so a plane that helps only together with later planes (a
  // blob in each corner) still scores.
  double potential(const Box3& bricks) const {
    const Box3 occ = occupiedBox(bricks);
    return occ.empty() ? 0.0 : asIs(occ);
  }

  int build(const Box3& bricks) {
    const int id = int(tree.nodes.size());
    tree.nodes.push_back(BspNode{bricks});
    const int64_t n = bricks.count();
    const int64_t empties = emptyCount(bricks);
    const bool fits_here = fits(bricks);
    if (limits.region && empties < n)
      for (int a = 0; a < 3; ++a)
        for (const int64_t plane : {limits.region->lo[a], limits.region->hi[a]})
          if (bricks.lo[a] < plane && plane < bricks.hi[a]) return cut(id, bricks, a, plane);
    const auto make_leaf = [&] {
      BspLeaf leaf{bricks, coreOf(bricks), dataOf(bricks), bytesOf(bricks), empties == n};
      if (!leaf.empty) predictLeaf(leaf, src, limits);
      tree.nodes[size_t(id)].leaf = int(tree.leaves.size());
      tree.leaves.push_back(leaf);
      return id;
    };
    if (empties == n || (fits_here && (empties == 0 || n == 1))) return make_leaf();
    if (n == 1)
      throw BudgetError(fmt("one brick with ghosts (", bytesOf(bricks), " bytes, ", dataOf(bricks).extent(0), "x",
                            dataOf(bricks).extent(1), "x", dataOf(bricks).extent(2),
                            ") exceeds the block limit of ", limits.max_block_bytes, " bytes or ",
                            limits.max_block_dims[0], "x", limits.max_block_dims[1], "x", limits.max_block_dims[2],
                            " voxels"));
    const int64_t longest = std::max({bricks.extent(0), bricks.extent(1), bricks.extent(2)});
    // Lexicographic: cost, then imbalance, then shortness of the axis.
    const double inf = std::numeric_limits<double>::infinity();
    std::array<double, 3> best{inf, inf, inf};
    int best_axis = -1;
    int64_t best_split = 0;
    for (int a = 0; a < 3; ++a) {
      for (int64_t s = bricks.lo[a] + 1; s < bricks.hi[a]; ++s) {
        Box3 lo = bricks, hi = bricks;
        lo.hi[a] = s;
        hi.lo[a] = s;
        const double bl = double(bytesOf(lo)), bh = double(bytesOf(hi));
        const std::array<double, 3> score{potential(lo) + potential(hi), std::max(bl, bh) / double(bytesOf(bricks)),
                                          1.0 - double(bricks.extent(a)) / double(longest)};
        const double tol = best[0] < inf ? 1e-9 * std::max(1.0, best[0]) : 0.0;
        const bool better = best_axis < 0 || score[0] < best[0] - tol ||
                            (score[0] <= best[0] + tol &&
                             (score[1] < best[1] - 1e-12 || (score[1] <= best[1] + 1e-12 && score[2] < best[2])));
        if (better) {
          best = score;
          best_axis = a;
          best_split = s;
        }
      }
    }
    CLVR_CHECK(best_axis >= 0);
    if (fits_here && best[0] >= asIs(bricks) * (1.0 - 1e-9)) return make_leaf();
    return cut(id, bricks, best_axis, best_split);
  }

  // Makes node `id` an inner node cut at brick `split` on `axis`.
  int cut(int id, const Box3& bricks, int axis, int64_t split) {
    Box3 lo = bricks, hi = bricks;
    lo.hi[axis] = split;
    hi.lo[axis] = split;
    const int l = build(lo);
    const int h = build(hi);
    BspNode& node = tree.nodes[size_t(id)];
    node.axis = axis;
    node.split = split;
    node.child[0] = l;
    node.child[1] = h;
    return id;
  }
};

}  // namespace

template <typename NearLow>
void BspTree::visit(int node, const NearLow& near_low, std::vector<int>& out) const {
  const BspNode& n = nodes[size_t(node)];
  if (n.leaf >= 0) {
    out.push_back(n.leaf);
    return;
  }
  const bool low_first = near_low(n.axis, double(n.split * brick_size));
  visit(n.child[low_first ? 0 : 1], near_low, out);
  visit(n.child[low_first ? 1 : 0], near_low, out);
}

std::vector<int> BspTree::frontToBack(const glm::dvec3& eye) const {
  std::vector<int> order;
  order.reserve(leaves.size());
  visit(0, [&](int axis, double plane) { return eye[axis] < plane; }, order);
  return order;
}

std::vector<int> BspTree::frontToBackParallel(const glm::dvec3& dir) const {
  std::vector<int> order;
  order.reserve(leaves.size());
  visit(0, [&](int axis, double) { return dir[axis] >= 0.0; }, order);
  return order;
}

BspTree buildBsp(const BrickSource& src, const PartitionLimits& limits, const std::vector<uint8_t>& brick_empty) {
  BspTree tree;
  tree.brick_size = src.brickSize();
  Builder b{src, limits, brick_empty, tree, src.brickGrid(), {}};
  const Index3 g = b.grid;
  CLVR_CHECK(brick_empty.empty() || int64_t(brick_empty.size()) == g[0] * g[1] * g[2]);
  b.empty_prefix.assign(size_t((g[0] + 1) * (g[1] + 1) * (g[2] + 1)), 0);
  for (int64_t z = 1; z <= g[2]; ++z)
    for (int64_t y = 1; y <= g[1]; ++y)
      for (int64_t x = 1; x <= g[0]; ++x) {
        const int64_t i = ((z - 1) * g[1] + (y - 1)) * g[0] + (x - 1);
        const Box3* r = limits.region;
        const bool outside = r && (x - 1 < r->lo[0] || x - 1 >= r->hi[0] || y - 1 < r->lo[1] || y - 1 >= r->hi[1] ||
                                   z - 1 < r->lo[2] || z - 1 >= r->hi[2]);
        const int64_t e = outside || (!brick_empty.empty() && brick_empty[size_t(i)]) ? 1 : 0;
        b.empty_prefix[size_t((z * (g[1] + 1) + y) * (g[0] + 1) + x)] =
            e + b.prefixAt(x - 1, y, z) + b.prefixAt(x, y - 1, z) + b.prefixAt(x, y, z - 1) -
            b.prefixAt(x - 1, y - 1, z) - b.prefixAt(x - 1, y, z - 1) - b.prefixAt(x, y - 1, z - 1) +
            b.prefixAt(x - 1, y - 1, z - 1);
      }
  b.build(Box3{{0, 0, 0}, g});
  if (!limits.region) {
    // Regular grids are BSP trees too: where the model prices one's frame
    // below the greedy tree's, the grid is the partition (see bsp.h).
    double best = predictedFrameSeconds(tree, src, limits) + reuploadSeconds(tree, limits);
    const int64_t longest = std::max({g[0], g[1], g[2]});
    for (int64_t per = 1; per < longest; per *= 2) {
      if ((g[0] + per - 1) / per * ((g[1] + per - 1) / per) * ((g[2] + per - 1) / per) > kMaxGridCandidateBlocks)
        continue;
      BspTree grid = buildUniform(src, per * src.brickSize(), brick_empty);
      if (!std::all_of(grid.leaves.begin(), grid.leaves.end(),
                       [&](const BspLeaf& l) { return l.empty || b.fits(l.bricks); }))
        continue;
      predictLeaves(grid, src, limits);
      const double cost = predictedFrameSeconds(grid, src, limits) + reuploadSeconds(grid, limits);
      if (cost < best * (1.0 - 1e-9)) {
        best = cost;
        tree = std::move(grid);
      }
    }
  }
  return tree;
}

}  // namespace clvr
