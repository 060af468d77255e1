// Uniform and octree partitions as BSP trees.
#include "partition/alternatives.h"

#include <algorithm>

#include "util/error.h"

namespace clvr {
namespace {

struct TreeWriter {
  const BrickSource& src;
  const std::vector<uint8_t>& empty;
  BspTree& tree;

  bool allEmpty(const Box3& b, bool* any_empty) const {
    bool all = true;
    *any_empty = false;
    for (int64_t z = b.lo[2]; z < b.hi[2]; ++z)
      for (int64_t y = b.lo[1]; y < b.hi[1]; ++y)
        for (int64_t x = b.lo[0]; x < b.hi[0]; ++x) {
          const bool e = !empty.empty() && empty[size_t(src.brickIndex({x, y, z}))];
          all = all && e;
          *any_empty = *any_empty || e;
        }
    return all;
  }
  int leaf(const Box3& bricks, bool is_empty) {
    const int id = int(tree.nodes.size());
    tree.nodes.push_back(BspNode{bricks});
    BspLeaf l;
    l.bricks = bricks;
    for (int a = 0; a < 3; ++a) {
      l.core.lo[a] = bricks.lo[a] * src.brickSize();
      l.core.hi[a] = std::min(src.info().dims[a], bricks.hi[a] * src.brickSize());
    }
    l.data = growClamped(l.core, src.ghost(), src.info().dims);
    l.bytes = uint64_t(l.data.count()) * uint64_t(dtypeBytes(src.info().dtype));
    l.empty = is_empty;
    tree.nodes[size_t(id)].leaf = int(tree.leaves.size());
    tree.leaves.push_back(l);
    return id;
  }
  int inner(const Box3& bricks, int axis, int64_t split, int lo, int hi) {
    const int id = int(tree.nodes.size());
    BspNode n{bricks};
    n.axis = axis;
    n.split = split;
    n.child[0] = lo;
    n.child[1] = hi;
    tree.nodes.push_back(n);
    return id;
  }
};

// Cuts `bricks` on `axis` at `split` and builds both halves with `f`. The
// root must be node 0, so children are built first into a scratch tree and
// the finished tree is re-rooted by build order (nodes reference indices).
template <typename F>
int cut(TreeWriter& w, const Box3& bricks, int axis, int64_t split, const F& f) {
  Box3 lo = bricks, hi = bricks;
  lo.hi[axis] = split;
  hi.lo[axis] = split;
  const int l = f(lo), h = f(hi);
  return w.inner(bricks, axis, split, l, h);
}

int uniform(TreeWriter& w, const Box3& bricks, int64_t per_block) {
  for (int a = 0; a < 3; ++a) {
    const int64_t blocks = (bricks.extent(a) + per_block - 1) / per_block;
    if (blocks > 1) {
      const int64_t split = bricks.lo[a] + (blocks / 2) * per_block;
      return cut(w, bricks, a, split, [&](const Box3& b) { return uniform(w, b, per_block); });
    }
  }
  bool any = false;
  return w.leaf(bricks, w.allEmpty(bricks, &any));
}

int octree(TreeWriter& w, const Box3& bricks, const PartitionLimits& lim, int axis_from) {
  bool any_empty = false;
  const bool all_empty = w.allEmpty(bricks, &any_empty);
  Box3 core;
  for (int a = 0; a < 3; ++a) {
    core.lo[a] = bricks.lo[a] * w.src.brickSize();
    core.hi[a] = std::min(w.src.info().dims[a], bricks.hi[a] * w.src.brickSize());
  }
  const Box3 data = growClamped(core, w.src.ghost(), w.src.info().dims);
  bool fits = uint64_t(data.count()) * uint64_t(dtypeBytes(w.src.info().dtype)) <= lim.max_block_bytes;
  for (int a = 0; a < 3; ++a) fits = fits && data.extent(a) <= lim.max_block_dims[a];
  if (all_empty || bricks.count() == 1 || (fits && !any_empty)) return w.leaf(bricks, all_empty);
  // One octree level is three kd cuts: x, then y, then z (axes of extent 1 are skipped).
  for (int a = axis_from; a < 3; ++a) {
    if (bricks.extent(a) < 2) continue;
    const int64_t split = bricks.lo[a] + bricks.extent(a) / 2;
    return cut(w, bricks, a, split, [&](const Box3& b) { return octree(w, b, lim, a + 1); });
  }
  return octree(w, bricks, lim, 0);
}

// Rebuilds `t` so that its root is node 0 (the writers above append the root last).
BspTree reroot(const BspTree& t) {
  BspTree out;
  out.brick_size = t.brick_size;
  out.leaves = t.leaves;
  const int root = int(t.nodes.size()) - 1;
  std::vector<int> order{root};
  for (size_t i = 0; i < order.size(); ++i) {
    const BspNode& n = t.nodes[size_t(order[i])];
    if (n.leaf < 0) {
      order.push_back(n.child[0]);
      order.push_back(n.child[1]);
    }
  }
  std::vector<int> new_index(t.nodes.size(), -1);
  for (size_t i = 0; i < order.size(); ++i) new_index[size_t(order[i])] = int(i);
  for (const int old : order) {
    BspNode n = t.nodes[size_t(old)];
    if (n.leaf < 0) {
      n.child[0] = new_index[size_t(n.child[0])];
      n.child[1] = new_index[size_t(n.child[1])];
    }
    out.nodes.push_back(n);
  }
  return out;
}

}  // namespace

BspTree buildUniform(const BrickSource& src, int64_t edge, const std::vector<uint8_t>& brick_empty) {
  if (edge <= 0 || edge % src.brickSize() != 0)
    throw InputError(fmt("--partition uniform:", edge, ": the block edge must be a positive multiple of the brick size ",
                         src.brickSize()));
  BspTree t;
  t.brick_size = src.brickSize();
  TreeWriter w{src, brick_empty, t};
  uniform(w, Box3{{0, 0, 0}, src.brickGrid()}, edge / src.brickSize());
  return reroot(t);
}

BspTree buildOctree(const BrickSource& src, const PartitionLimits& limits, const std::vector<uint8_t>& brick_empty) {
  BspTree t;
  t.brick_size = src.brickSize();
  TreeWriter w{src, brick_empty, t};
  octree(w, Box3{{0, 0, 0}, src.brickGrid()}, limits, 0);
  return reroot(t);
}

void checkPartitionName(const std::string& name) {
  if (name == "semi" || name == "octree") return;
  if (name.rfind("uniform:", 0) == 0) {
    try {
      size_t used = 0;
      const long long e = std::stoll(name.substr(8), &used);
      if (used == name.size() - 8 && e > 0) return;
    } catch (const std::exception&) {
    }
  }
  throw InputError(fmt("--partition '", name, "': expected semi, octree or uniform:EDGE (e.g. uniform:64)"));
}

}  // namespace clvr
