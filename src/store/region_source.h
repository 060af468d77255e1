// Any RegionReader read in place as bricks, so `clvr render` takes every
// input format directly: bricks are served from tiles of whole rows of
// bricks, each read with one large request (one pread per slice, or one for
// the tile when it spans the volume's rows), not from strided rows per brick.
#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <vector>

#include "io/region_reader.h"
#include "store/brick_source.h"

namespace clvr {

/// Read buffers of an in-place source: tiles of about this many bytes...
constexpr uint64_t kInPlaceTileBytes = 8ull << 20;
/// ...whose rows are at least this long (or the volume's width), so each
/// read is large enough to amortise its system call...
constexpr uint64_t kInPlaceMinRun = 16ull << 10;
/// ...of which it keeps the most recently used that fit this many bytes (at least 2).
constexpr uint64_t kInPlaceTileCache = 128ull << 20;

/// Virtual bricks over a RegionReader (no value ranges: has_range = false).
/// A tile is bricks of one z-row: along x, enough bricks for rows of
/// kInPlaceMinRun bytes (all of x when the volume is narrower, so a slice of
/// the tile is one contiguous read), and along y as many rows of bricks as
/// keep the tile within `tile_bytes` (at least one). A brick is copied out of
/// its tile, read on first need; the most recently used tiles are kept
/// within kInPlaceTileCache bytes (memory beyond --host-mem). tile_bytes = 0
/// reads each brick on its own (strided rows), as a baseline.
/// Thread-safe (reads are serialised).
class RegionSource : public BrickSource {
 public:
  /// Takes the reader; throws InputError on bad brick parameters.
  explicit RegionSource(std::unique_ptr<RegionReader> reader, int64_t brick_size = 32, int ghost = 2,
                        uint64_t tile_bytes = kInPlaceTileBytes);

  const VolumeInfo& info() const override { return reader_->info(); }
  int64_t brickSize() const override { return brick_size_; }
  int ghost() const override { return ghost_; }
  const BrickInfo& brick(int64_t index) const override;
  void readBrick(int64_t index, std::vector<std::byte>& out) const override;
  /// Computed from the brick the first time it is asked for, then kept.
  MacroRanges cellRanges(int64_t index) const override { return cells_.get(*this, index); }
  bool cellRangesReady(int64_t index) const override { return cells_.known(*this, index); }
  void keepCellRanges(int64_t index, const MacroRanges& r) const override { cells_.keep(*this, index, r); }
  std::string describe() const override { return reader_->describe(); }
  /// The reader underneath.
  const RegionReader& reader() const { return *reader_; }
  /// Bricks per tile along x and y (0: bricks are read one by one).
  int64_t tileColumns() const { return tile_cols_; }
  int64_t tileRows() const { return tile_rows_; }

 private:
  struct Tile {
    int64_t id = -1;  // (bz * y-groups + y-group) * x-groups + x-group
    Box3 box;         // the samples it holds
    std::vector<std::byte> data;
  };
  const Tile& tileFor(const Index3& b) const;

  std::unique_ptr<RegionReader> reader_;
  int64_t brick_size_;
  int ghost_;
  int64_t tile_cols_ = 0, tile_rows_ = 0;
  size_t max_tiles_ = 2;
  std::vector<BrickInfo> bricks_;
  ComputedCellRanges cells_;
  mutable std::mutex mu_;
  mutable std::list<Tile> tiles_;  // most recently used first
};

}  // namespace clvr
