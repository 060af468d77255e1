// Macro-cell value ranges computed from samples: the summary a block's
// occupancy is built from (render/macro_cells.h), computed per brick by the
// divider and stored, or computed once per brick by sources that store
// nothing. Cells sit on a grid of kMacroCell samples aligned to the volume's
// origin, so when the brick size is a multiple of kMacroCell every brick's
// cells are cells of every block that holds the brick.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "io/volume_info.h"

namespace clvr {

class BrickSource;

/// Edge of a macro-cell in voxels (of trilinear base positions): a power of
/// two, so the kernel finds a sample's cell with shifts.
constexpr int kMacroShift = 3;
constexpr int kMacroCell = 1 << kMacroShift;

/// Value ranges of the macro-cells over a core: cell c covers base voxels
/// core.lo + [c, c+1) * kMacroCell (within the core), and its range spans
/// every corner those base voxels' trilinear interpolation uses that lies in
/// the data box: samples core.lo + c * kMacroCell up to and including
/// min(core.lo + (c+1) * kMacroCell, core.hi, data.hi - 1) per axis.
/// float32 NaNs are skipped; infinities count.
struct MacroRanges {
  Index3 cells{0, 0, 0};
  std::vector<float> lo, hi;  ///< per cell, x fastest; lo > hi: no value (all NaN)
};

/// Cells per axis over `core`.
Index3 macroCellGrid(const Box3& core);

/// Ranges over the core `core` of samples `data` (type `t`, x fastest) that
/// fill `data_box`, which holds the core with its ghosts.
MacroRanges macroRanges(const std::byte* data, const Box3& data_box, const Box3& core, DType t);
/// The same for a core whose own data box `reach` (inside `data_box`) bounds
/// what its cells read: macroRanges over just the samples of `reach`, read
/// from the larger buffer (a brick's ranges from a block's samples).
MacroRanges macroRanges(const std::byte* data, const Box3& data_box, const Box3& core, DType t, const Box3& reach);

/// The range [lo, hi] of the samples in the inclusive box [from, to] of
/// `data` (lo > hi when all are NaN).
void sampleRange(const std::byte* data, const Box3& data_box, const int64_t from[3], const int64_t to[3], DType t,
                 float& lo, float& hi);

/// Bytes of one brick's record in a store's macro.bin: the cells' lo values,
/// then their hi values (float32, native order), then XXH3-64 of those.
uint64_t cellRecordBytes(const Box3& core);
/// The record of `r`, and back; decodeCellRecord throws CorruptDataError
/// naming `what()` when the record fails its hash (made only then: a plan
/// decodes every brick's record, and formatting each name took a fifth of
/// the decoding).
std::vector<std::byte> encodeCellRecord(const MacroRanges& r);
MacroRanges decodeCellRecord(const std::byte* bytes, const Box3& core, const std::function<std::string()>& what);

/// Cell ranges computed from a source's bricks the first time each is asked
/// for, then kept: for sources that store none (in-place inputs, in-memory
/// volumes, stores written before format version 2). Thread-safe.
class ComputedCellRanges {
 public:
  /// Brick `index`'s ranges, computed by reading the brick if not kept yet.
  MacroRanges get(const BrickSource& src, int64_t index) const;
  /// Whether brick `index`'s ranges are kept (then get reads nothing).
  bool known(const BrickSource& src, int64_t index) const;
  /// Keeps ranges computed from brick `index`'s samples elsewhere.
  void keep(const BrickSource& src, int64_t index, const MacroRanges& r) const;

 private:
  void sizeFor(const BrickSource& src) const;  // with mutex_ held

  mutable std::mutex mutex_;
  mutable std::vector<MacroRanges> cached_;  ///< by brick index
  mutable std::vector<uint8_t> done_;        ///< whether cached_[i] is computed
};

}  // namespace clvr
