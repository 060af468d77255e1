// The semi-adaptive partition: an axis-aligned BSP (kd) tree over the brick
// grid whose leaves are blocks (boxes of bricks) of different sizes, each
// small enough for the device, and the front-to-back order of its leaves.
//
// Split rule. A node that fits the limits (bytes with ghosts, and the
// device's 3D-image size per axis) and is not wholly empty is a leaf; a wholly
// empty node (every brick transparent under the transfer function) is a
// culled leaf. A node that does not fit is cut by a plane on the brick grid,
// chosen over every axis and every brick boundary by the lowest score
//   max(bytes(left), bytes(right)) / bytes(node)           (balance, 0.5..1)
//   - 0.5 * (bricks in a child that is wholly empty) / bricks(node)
//   + 0.1 * (1 - extent(axis) / longest extent)              (compact blocks)
// so planes fall where they separate empty from occupied space and otherwise
// halve the node, preferring its longest axis. Planes on the brick grid keep
// the tree small and cheap to build, while leaf sizes still adapt.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "store/brick_source.h"

namespace clvr {

/// What one block may be.
struct PartitionLimits {
  uint64_t max_block_bytes = 0;    ///< data box (core + ghosts) in bytes
  Index3 max_block_dims{0, 0, 0};  ///< data box voxels per axis
};

/// A leaf block: the bricks it covers, the samples it owns and stores.
struct BspLeaf {
  Box3 bricks;     ///< in brick-grid coordinates
  Box3 core;       ///< owned samples (half-open; see CONVENTIONS.md)
  Box3 data;       ///< stored samples: core grown by the ghost width, clamped
  uint64_t bytes = 0;
  bool empty = false;  ///< every brick transparent: never read
};

struct BspNode {
  Box3 bricks;
  int axis = -1;       ///< -1 for a leaf
  int64_t split = 0;   ///< brick index of the plane on `axis` (first brick of the high child)
  int child[2] = {-1, -1};
  int leaf = -1;
};

class BspTree {
 public:
  std::vector<BspNode> nodes;  ///< nodes[0] is the root
  std::vector<BspLeaf> leaves;
  int64_t brick_size = 0;

  /// Leaves front to back from a perspective eye at voxel coordinates `eye`:
  /// at each node the child on the eye's side of the plane comes first.
  std::vector<int> frontToBack(const glm::dvec3& eye) const;
  /// Leaves front to back for parallel rays along `dir` (voxel coordinates).
  std::vector<int> frontToBackParallel(const glm::dvec3& dir) const;

 private:
  template <typename NearLow>
  void visit(int node, const NearLow& near_low, std::vector<int>& out) const;
};

/// Builds the tree over `src`'s bricks. `brick_empty[i]` marks brick i as
/// transparent under the transfer function (may be empty: none are).
/// Throws BudgetError if a single brick with ghosts exceeds the limits.
BspTree buildBsp(const BrickSource& src, const PartitionLimits& limits, const std::vector<uint8_t>& brick_empty);

}  // namespace clvr
