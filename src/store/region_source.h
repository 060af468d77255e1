// Any RegionReader read in place as bricks, so `clvr render` takes every
// input format directly: each brick's data box is read when asked for.
#pragma once

#include <memory>
#include <vector>

#include "io/region_reader.h"
#include "store/brick_source.h"

namespace clvr {

/// Virtual bricks over a RegionReader (no value ranges: has_range = false).
/// Suits small volumes and first looks; convert to a store for out-of-core
/// rendering (compressed inputs decompress sequentially, see gzip_reader.h).
class RegionSource : public BrickSource {
 public:
  /// Takes the reader; throws InputError on bad brick parameters.
  explicit RegionSource(std::unique_ptr<RegionReader> reader, int64_t brick_size = 32, int ghost = 2);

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

 private:
  std::unique_ptr<RegionReader> reader_;
  int64_t brick_size_;
  int ghost_;
  std::vector<BrickInfo> bricks_;
  ComputedCellRanges cells_;
};

}  // namespace clvr
