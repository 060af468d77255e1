// Empty-space decisions made before any voxel is read: which bricks the
// transfer function makes wholly transparent, from the value range each brick
// carries (over its data box, ghosts included). The range is the exact
// summary for this: the values trilinear interpolation reaches in a brick
// form one interval (neighbouring cells share corners), so no finer
// histogram could cull a brick its range keeps.
#pragma once

#include <cstdint>
#include <vector>

#include "render/scene/transfer_function.h"
#include "store/brick_source.h"

namespace clvr {

/// Whether every sample the interpolant can take in brick `b` classifies to
/// zero opacity through `table`. False when the brick has no range.
bool brickTransparent(const BrickInfo& b, const TfTable& table);

/// brickTransparent for every brick of `src`, by brick index.
std::vector<uint8_t> transparentBricks(const BrickSource& src, const TfTable& table);

/// For the cost model, the fraction of each brick's samples the renderer
/// takes rather than skips: 0 for a transparent brick (`empty[i]`), else the
/// fraction of its macro-cells `table` keeps when the source has the cells'
/// ranges without reading a brick (a store of format 2, ranges already kept,
/// or data in memory), else 1.
std::vector<float> brickOccupancy(const BrickSource& src, const std::vector<uint8_t>& empty, const TfTable& table);
/// The same for iso mode: the fraction of each brick's macro-cells whose
/// range may hold `iso` (rangeExcludesIso), which its rays sample; they
/// jump over the others (0 for `empty` bricks, 1 without the ranges).
std::vector<float> brickIsoOccupancy(const BrickSource& src, const std::vector<uint8_t>& empty, double iso);

/// For the cost model's early-termination estimate (Attenuation in
/// cost_model.h): each brick's mean extinction per world unit,
/// -ln(1 - a(v)) / unit_distance of the transfer function averaged over the
/// value range of each of its macro-cells as if uniform in it (0 for a
/// transparent brick or cell), from the same ranges as brickOccupancy (the
/// brick's own range where its cells are not at hand).
std::vector<float> brickExtinction(const BrickSource& src, const std::vector<uint8_t>& empty,
                                   const TransferFunction& tf);

}  // namespace clvr
