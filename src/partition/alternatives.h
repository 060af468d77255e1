// The partitions clvr's semi-adaptive BSP is measured against
// (tools/partition_compare.cpp): uniform blocks of one fixed size, and a fully
// adaptive octree that subdivides mixed space down to single bricks. Both are
// built as BSP trees so the renderer traverses them the same way.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "partition/bsp.h"

namespace clvr {

/// Blocks of `edge` samples per axis (a multiple of the brick size), aligned
/// to the origin; wholly empty blocks are culled leaves.
BspTree buildUniform(const BrickSource& src, int64_t edge, const std::vector<uint8_t>& brick_empty);

/// Fully adaptive, octree-style subdivision over the brick grid: each level
/// cuts a node at its middle brick in x, then y, then z; a part stops as a
/// leaf as soon as it is wholly empty (culled), wholly occupied and within
/// `limits`, or a single brick. Mixed space is thus refined down to bricks.
BspTree buildOctree(const BrickSource& src, const PartitionLimits& limits, const std::vector<uint8_t>& brick_empty);

/// "semi" (the cost-model BSP), "uniform:EDGE" or "octree"; throws InputError.
void checkPartitionName(const std::string& name);

}  // namespace clvr
