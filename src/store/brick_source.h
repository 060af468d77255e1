// The one interface through which the renderer sees volume data: a grid of
// bricks, each readable alone with its ghost voxels. A bricked store on disk,
// a raw file read in place and an in-memory volume all implement it, so
// in-core and out-of-core data take the same path from here on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/volume_info.h"
#include "store/cell_ranges.h"

namespace clvr {

/// One brick: the samples it owns (`core`, half-open) and the samples stored
/// with it (`data`: core grown by the ghost width, clamped to the volume).
struct BrickInfo {
  Box3 core;
  Box3 data;
  uint64_t offset = 0;  ///< byte offset in the store's data file (stores only)
  uint64_t bytes = 0;   ///< data.count() * dtypeBytes
  bool has_range = false;
  float vmin = 0.0f;    ///< value range over `data`, in the data's own units
  float vmax = 0.0f;
  uint64_t hash = 0;    ///< XXH3-64 of the stored bytes (stores only; 0 = none)
};

/// A volume cut into bricks of `brickSize()` samples per axis (the last brick
/// on an axis may be smaller). Brick (bx, by, bz) has index (bz*gy + by)*gx + bx.
class BrickSource {
 public:
  virtual ~BrickSource() = default;

  virtual const VolumeInfo& info() const = 0;
  /// Core edge length of a brick in samples.
  virtual int64_t brickSize() const = 0;
  /// Ghost width in samples stored on every inner face.
  virtual int ghost() const = 0;
  /// Bricks per axis.
  Index3 brickGrid() const;
  int64_t brickCount() const;
  int64_t brickIndex(const Index3& b) const;
  virtual const BrickInfo& brick(int64_t index) const = 0;
  /// Reads brick `index`'s data box into `out` (x fastest, then y, then z),
  /// resizing it to brick(index).bytes. One sequential read for a store.
  virtual void readBrick(int64_t index, std::vector<std::byte>& out) const = 0;
  /// The ranges of brick `index`'s macro-cells: macroRanges over its core
  /// from its data box (store/cell_ranges.h). A store reads them (format 2);
  /// every other source computes them from the brick once and keeps them.
  /// Safe to call from several threads.
  virtual MacroRanges cellRanges(int64_t index) const = 0;
  /// Whether cellRanges(index) reads no samples (stored, or kept). When not,
  /// a caller holding the brick's samples computes them and hands them to
  /// keepCellRanges, so no brick is read twice.
  virtual bool cellRangesReady(int64_t index) const = 0;
  /// Keeps ranges computed from brick `index`'s own samples (a store that
  /// holds them ignores this).
  virtual void keepCellRanges(int64_t index, const MacroRanges& r) const = 0;
  /// Hints that the bricks of the box `bricks` (brick-grid coordinates) are
  /// about to be read. A store asks the kernel to start reading them all
  /// from disk now, each run of bricks contiguous in its file one request,
  /// so that a block's reads queue at the disk together instead of waiting
  /// one behind another; other sources have nothing to start.
  virtual void willNeed(const Box3& bricks) const { (void)bricks; }
  /// What this source reads from, for messages ("store 'x.clvr'").
  virtual std::string describe() const = 0;
  /// Whether every brick's range was computed from its samples, so that a
  /// brick without one (has_range false) holds no value at all: every
  /// sample of its data box is NaN. False where ranges are unknown.
  virtual bool rangesRecorded() const { return false; }
  /// All samples (x fastest over the whole volume) where the source holds
  /// them in memory (MemorySource), else null: a block is then copied from
  /// them in one pass (assembleBlockFromBricks) rather than brick by brick.
  virtual const std::byte* residentSamples() const { return nullptr; }
};

/// Whether every sample of brick `b`'s data box holds one value, known from
/// its range alone (vmin == vmax), so that the brick need not be read: for
/// integer samples only, since a float brick's range leaves out its NaNs.
bool isConstantBrick(const BrickInfo& b, DType t);
/// That value as a sample of type `t` (dtypeBytes(t) bytes to `out`); `b`
/// must be constant.
void constantBrickSample(const BrickInfo& b, DType t, std::byte* out);

/// Brick infos for a grid of bricks over `v` (core and data boxes only).
std::vector<BrickInfo> layoutBricks(const VolumeInfo& v, int64_t brick_size, int ghost);

}  // namespace clvr
