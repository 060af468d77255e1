// The semi-adaptive partition: an axis-aligned BSP (kd) tree over the brick
// grid whose leaves are blocks (boxes of bricks) of different sizes, each
// small enough for the device, and the front-to-back order of its leaves.
//
// Split rule: a cost model (cost_model.h). Rendering a set of leaves costs
//   sum over leaves that are not wholly empty of
//     block_s                          (launches, compositing, latency)
//   + rays * ray_s                     (its footprint's rays, for this view)
//   + samples * sample_s + skipped * skip_s  (its samples, for this view)
//   + bytes(leaf) * (read + upload)    (its data, ghosts included)
// and nothing for wholly empty leaves, which are culled unread. Empty bricks
// inside an occupied leaf are paid for as bytes and skipped samples. The tree is built top down
// over the brick grid (split planes on brick boundaries: adaptive positions,
// a bounded number of candidates, cheap to build). At each node every plane
// on every axis is scored by the potential cost of its two children: zero for
// a wholly empty child, else the cost of the box around its occupied bricks
// as max(1, bytes / max_block_bytes) blocks plus its bytes. (Scoring the
// occupied box looks past the next cut, so planes between scattered objects
// score before the planes that finally isolate them.) Ties go to the more
// balanced plane, then the longer axis. A node that does not fit the limits
// (bytes with ghosts, and the device's 3D-image size per axis) is always cut
// at its best plane; a node that fits is cut only when its best plane's
// potential is below the node's own cost as one block - when it separates
// enough empty space to pay for more blocks. A wholly
// empty node is a culled leaf. Last, the finished tree is priced as a frame
// (predictedFrameSeconds: the blocks' reads overlap the casts in front of
// them) against the regular grids of 2^k bricks per block edge that fit the
// limits (BSP trees too): the cheapest frame, with what a later frame pays
// again for blocks that cannot all stay resident (reuploadSeconds), is the
// partition. The greedy planes look for empty space and price blocks one by
// one; a grid's similar blocks can overlap their reads better, on dense
// data its smaller blocks can be cheaper, and its one shape fills the
// device's slots.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "partition/cost_model.h"
#include "store/brick_source.h"

namespace clvr {

/// What one block may be, and what blocks cost.
struct PartitionLimits {
  uint64_t max_block_bytes = 0;    ///< data box (core + ghosts) in bytes
  Index3 max_block_dims{0, 0, 0};  ///< data box voxels per axis
  CostModel cost;
  /// The view's work per brick (samples, rays); null: the bytes and block
  /// terms alone decide (a partition independent of the view).
  const ViewWork* view = nullptr;
  /// Under MPI, this process's region (a box of bricks, mpi/rank_partition.h):
  /// the bricks outside it are other ranks' and count as empty (culled
  /// unread), and a node that straddles it is cut at its faces before
  /// anything else, so no leaf mixes this rank's bricks with another's.
  /// Null: the whole grid is this process's.
  const Box3* region = nullptr;
  /// Device bytes for resident blocks, and the bytes of one residency slot
  /// for blocks up to `dims` voxels per axis and `voxels` in all (the
  /// renderer's rule: every slot takes the largest block's shape). Unset:
  /// residency across frames is not priced (reuploadSeconds is 0).
  uint64_t resident_budget = 0;
  std::function<uint64_t(const Index3& dims, uint64_t voxels)> slot_bytes;
  /// --host-mem, whose half holds the read-ahead's arena, at least one
  /// slot's bytes (stagingBytes): how far reads run ahead of the casts. 0
  /// (or no slot_bytes): unbounded.
  uint64_t host_mem = 0;
  /// The read-ahead's threads (readAheadThreads for the view's non-empty
  /// bricks, as the renderer chooses them for a frame's blocks).
  int read_threads = 1;
  /// How the device deals a cast's work-groups to its threads: with
  /// limits.view, leaves are priced with their spread over them
  /// (ViewWork::castSpread). The greedy planes score blocks without it (it
  /// is O(bricks) a box); the frames the tree is chosen by include it.
  CastSchedule cast;
};

/// A leaf block: the bricks it covers, the samples it owns and stores.
struct BspLeaf {
  Box3 bricks;     ///< in brick-grid coordinates
  Box3 core;       ///< owned samples (half-open; see CONVENTIONS.md)
  Box3 data;       ///< stored samples: core grown by the ghost width, clamped
  uint64_t bytes = 0;
  bool empty = false;  ///< every brick transparent: never read
  BlockWork work;           ///< the cost model's estimate for the view it was built for
  double predicted_s = 0.0; ///< predictSeconds of `work` (0 for empty leaves)
  /// ViewWork::reach of its bricks (the most light that arrives at any of
  /// them) for the view it was built for; -1 where the view or its
  /// attenuation is unknown.
  double reach = -1.0;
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

/// Leaves front to back for the view `cam` of `v` (a perspective eye or
/// parallel rays), the order blocks are cast in.
std::vector<int> castOrder(const BspTree& tree, const ResolvedCamera& cam, const VolumeInfo& v);

/// The model's time for the frame the tree's rendered leaves make: with
/// limits.view, pipelinedSeconds over them in the view's cast order, with
/// the read-ahead arena its slots leave in limits.host_mem; without a view
/// (no order), the sum of their predictions. Leaves must be predicted.
double predictedFrameSeconds(const BspTree& tree, const BrickSource& src, const PartitionLimits& limits);

/// What every frame after the first pays again for the tree's rendered
/// blocks when they cannot all stay resident: with fewer slots
/// (limits.resident_budget / slot_bytes of the largest block's shape) than
/// blocks, LRU residency over blocks cast in (nearly) the same order misses
/// every one of them in every later frame, so each is assembled again from
/// host memory and uploaded again: bytes_uploaded * (cache_byte_s +
/// upload_byte_s) per block. 0 when they fit or without limits.slot_bytes.
/// A renderer lives across frames: the partition is chosen by
/// predictedFrameSeconds + reuploadSeconds (one later frame), so a tree of
/// mixed shapes whose slots hold too few of them loses to one that fits.
double reuploadSeconds(const BspTree& tree, const PartitionLimits& limits);

/// The cost model's work for a block of `bricks` (its bytes, and with
/// limits.view its rays, samples and reads for that view).
BlockWork blockWork(const BrickSource& src, const PartitionLimits& limits, const Box3& bricks);
/// blockWork of a leaf, gated as the renderer gates it: `reach` receives
/// ViewWork::reach of its bricks where limits.view knows attenuation (else
/// -1), and the work is gated when that is below kHiddenReach; with
/// limits.view, its spread over limits.cast's threads.
BlockWork leafWork(const BrickSource& src, const PartitionLimits& limits, const Box3& bricks, double* reach);
/// Fills every non-empty leaf's `work`, `predicted_s` and `reach` (any
/// partition; buildBsp's leaves come predicted).
void predictLeaves(BspTree& tree, const BrickSource& src, const PartitionLimits& limits);

/// Builds the tree over `src`'s bricks. `brick_empty[i]` marks brick i as
/// transparent under the transfer function (may be empty: none are).
/// Leaves the limits force are always cut; with no empty bricks, a volume
/// that fits is one block. The leaves come predicted (predictLeaves).
/// Throws BudgetError if a single brick with ghosts exceeds the limits.
BspTree buildBsp(const BrickSource& src, const PartitionLimits& limits, const std::vector<uint8_t>& brick_empty);

}  // namespace clvr
