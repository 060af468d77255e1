// Macro-cells: a coarse grid over a block whose cells record the value range
// the interpolant takes inside them, so a ray can skip runs of samples the
// transfer function makes transparent. Skipping is exact: a cell is marked
// empty only when every table entry its range touches has zero opacity, so
// each skipped sample would have added exactly nothing. The ranges
// themselves (store/cell_ranges.h) come from the bricks, not the samples.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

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

}  // namespace clvr
