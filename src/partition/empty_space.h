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

/// A macro-cell's mean chord in world units, 4 V / S (Cauchy): the depth a
/// ray crossing it travels in it.
double macroCellChord(const glm::dvec3& spacing);
/// Iso mode's first hits as the same estimate sees them: a ray crossing a
/// macro-cell whose range may hold the value passes it without a hit with
/// probability kIsoCellPass, so a brick's extinction is -ln(kIsoCellPass)
/// times the share of its cells that may hold `iso` over macroCellChord:
/// the expected hits per world unit. 0 for `empty` bricks and where the
/// cells' ranges are not at hand (no estimate: rays are not stopped).
/// Calibrated on Colin27 (README "The cost model"): with the sides'
/// crossings (Attenuation), the ray caster's counted samples over six views
/// fit a taken + b skipped with a = 1 near 0.85 (0.5, 0.7 and 0.85 gave
/// a = 2.39, 1.54 and 0.93): a cell's range may hold the value where the
/// surface only clips a corner of it.
constexpr double kIsoCellPass = 0.85;
std::vector<float> brickIsoExtinction(const BrickSource& src, const std::vector<uint8_t>& empty, double iso);
/// Each brick's shares of macro-cells wholly above (`above`) and wholly
/// below (`below`) `iso`, for Attenuation: 0 for `empty` bricks; where the
/// cells' ranges are not at hand, the brick's own range says 1 or 0.
void brickIsoSides(const BrickSource& src, const std::vector<uint8_t>& empty, double iso, std::vector<float>* above,
                   std::vector<float>* below);

}  // namespace clvr
