// src/mpi owns clvr's sort-last rendering over MPI: cutting the render-time
// BSP's top levels into one convex region per rank (this file), the
// compositing schemes' pixel schedules and merge rules (composite_schedule.h,
// tile_merge.h: pure, tested without MPI), and the MPI side (mpi_*.h: the
// session, the collective failure protocol, the exchange, the stats and the
// distributed render the CLI calls under mpirun).
//
// The rank partition: the top of the BSP, cut into P convex regions (boxes of
// bricks) by planes on brick boundaries, balanced by the cost model. Node
// (box, ranks [a, b)) gives its low child the first floor(k/2) ranks and
// places the plane, on any axis, where the low child's share of the box's
// cost comes closest to those ranks' share of the speed; ties go to the
// longer axis. A brick costs its non-empty work (samples, skipped samples,
// bytes read and uploaded; nothing when transparent); a rank's speed is the
// inverse of the whole volume's cost under the cost model measured on its
// own device. Leaf r of the tree is rank r's region; every rank builds its
// own BSP inside it (PartitionLimits::region), so the leaves of all ranks
// are the leaves of one BSP, and the order of the regions for a camera
// (rankOrder) is the BSP's front-to-back order.
#pragma once

#include <vector>

#include "partition/bsp.h"
#include "render/scene/camera.h"

namespace clvr {

struct RankPartition {
  BspTree tree;               ///< P leaves; leaves[r].bricks is rank r's region (may be empty)
  std::vector<double> cost;   ///< per rank: the cost of its region's bricks over its speed
  int ranks() const { return int(tree.leaves.size()); }
  const Box3& region(int rank) const { return tree.leaves[size_t(rank)].bricks; }
};

/// Each brick's cost (seconds, by brick index): the samples, skipped samples
/// and bytes terms of `limits.cost` for its work (limits.view, if any); 0 for
/// bricks marked in `empty`.
std::vector<double> brickCosts(const BrickSource& src, const PartitionLimits& limits,
                               const std::vector<uint8_t>& empty);

/// Cuts the brick grid `grid` into speed.size() regions by `brick_cost`
/// (seconds per brick on the reference device, by brick index); speed[r] is
/// rank r's throughput relative to it.
RankPartition cutRanks(const Index3& grid, int64_t brick_size, const std::vector<double>& brick_cost,
                       const std::vector<double>& speed);

/// The ranks front to back for `cam` over a volume `v` (the BSP order).
std::vector<int> rankOrder(const RankPartition& p, const ResolvedCamera& cam, const VolumeInfo& v);

/// The tree as integers (for MPI_Bcast) and back.
std::vector<int64_t> serializeRanks(const RankPartition& p);
RankPartition deserializeRanks(const std::vector<int64_t>& data);

}  // namespace clvr
