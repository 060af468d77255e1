// Macro-cells: a coarse grid over a block whose cells record the value range
// the interpolant takes inside them, so a ray can skip runs of samples the
// transfer function makes transparent. Skipping is exact: a cell is marked
// empty only when every table entry its range touches has zero opacity, so
// each skipped sample would have added exactly nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/volume_info.h"
#include "render/transfer_function.h"

namespace clvr {

/// Edge of a macro-cell in voxels (of trilinear base positions): a power of
/// two, so the kernel finds a sample's cell with shifts.
constexpr int kMacroShift = 3;
constexpr int kMacroCell = 1 << kMacroShift;

/// Value ranges of the macro-cells of a block: cell c covers base voxels
/// core.lo + [c, c+1) * kMacroCell (within the core), and its range spans
/// every corner those cells' trilinear interpolation uses.
struct MacroRanges {
  Index3 cells{0, 0, 0};
  std::vector<float> lo, hi;  ///< per cell, x fastest; lo > hi: no value (all NaN)
};

/// Ranges for a block whose data box `data_box` (x fastest, type `t`) holds
/// its core `core` with ghosts.
MacroRanges macroRanges(const std::byte* data, const Box3& data_box, const Box3& core, DType t);

/// 1 for every cell that may be visible under `table`, 0 for empty ones.
std::vector<uint8_t> macroOccupancy(const MacroRanges& r, const TfTable& table);

}  // namespace clvr
