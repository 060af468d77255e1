// Macro-cells: a coarse grid over a block whose cells record the value range
// the interpolant takes inside them, so a ray can skip runs of samples the
// transfer function makes transparent. Skipping is exact: a cell is marked
// empty only when every table entry its range touches has zero opacity, so
// each skipped sample would have added exactly nothing. The ranges
// themselves (store/cell_ranges.h) come from the bricks, not the samples.
// In mip and minip a cell holds its value bound instead: a ray skips it once
// its extreme (with the frame's) passes every value the cell can give; in
// iso mode a cell is empty when its range excludes the iso value.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/scene/render_settings.h"
#include "render/scene/transfer_function.h"
#include "store/brick_source.h"
#include "store/cell_ranges.h"

namespace clvr {

/// The ranges of the block with core `core` of `src` whose samples `data`
/// fill `data_box` (the core with its ghosts): exactly macroRanges(data,
/// data_box, core, dtype), but each cell that spans the same samples in a
/// brick as in the block is taken from that brick's src.cellRanges, so only
/// cells that do not (a coarse level's block edge, bricks not a multiple of
/// kMacroCell, no ghost) read samples.
MacroRanges blockMacroRanges(const BrickSource& src, const std::byte* data, const Box3& data_box, const Box3& core);

/// 1 for every cell that may be visible under `table`, 0 for empty ones.
std::vector<uint8_t> macroOccupancy(const MacroRanges& r, const TfTable& table);

/// 1 for every cell whose range may hold the iso value (rangeExcludesIso,
/// render/scene/shading.h), 0 for the others: iso mode's rays jump over
/// runs of samples in cells of 0, no segment of which can bracket it.
std::vector<uint8_t> isoOccupancy(const MacroRanges& r, double iso);

/// The cells' bounds a mip (minip) ray compares its extreme with to skip
/// a cell (kernels/shared/projection.h, clvr_project_cell_settled): each
/// cell's largest (smallest) value as a sample of `t`, the kernels'
/// VOXEL_T (exact: the ranges are of such samples), NaN for a cell of no
/// value (float data only). Empty for average, which skips nothing.
std::vector<uint8_t> projectionCellBounds(const MacroRanges& r, RenderMode mode, DType t);
/// Bytes per cell of the macro-cell buffer under `mode`: a bound as a
/// sample of `t` in mip and minip, else one occupancy byte.
int macroCellBytes(RenderMode mode, DType t);

}  // namespace clvr
