// An in-memory volume as bricks with value ranges, for tests, tools and
// volumes generated on the fly.
#pragma once

#include <vector>

#include "io/memory_region_reader.h"
#include "store/brick_source.h"

namespace clvr {

/// Bricks over native-endian samples held in memory. Each brick's value range
/// over its data box is computed at construction (has_range = true, except
/// for an all-NaN float32 brick, which has no range).
class MemorySource : public BrickSource {
 public:
  /// Takes `data` (info.bytes() bytes, x fastest); throws InputError if the
  /// grid, the buffer size or the brick parameters are invalid.
  MemorySource(std::vector<std::byte> data, const VolumeInfo& info, int64_t brick_size = 64, int ghost = 2);
  /// Bricks over `samples` without a copy; the caller keeps them alive and
  /// unchanged while the source exists (MemoryRegionReader's view).
  MemorySource(const std::byte* samples, const VolumeInfo& info, int64_t brick_size = 64, int ghost = 2,
               std::string name = "memory volume");

  const VolumeInfo& info() const override { return reader_.info(); }
  int64_t brickSize() const override { return brick_size_; }
  int ghost() const override { return ghost_; }
  const BrickInfo& brick(int64_t index) const override;
  void readBrick(int64_t index, std::vector<std::byte>& out) const override;
  /// Computed from the brick the first time it is asked for, then kept.
  MacroRanges cellRanges(int64_t index) const override { return cells_.get(*this, index); }
  bool cellRangesReady(int64_t index) const override { return cells_.known(*this, index); }
  void keepCellRanges(int64_t index, const MacroRanges& r) const override { cells_.keep(*this, index, r); }
  std::string describe() const override { return reader_.describe(); }
  bool rangesRecorded() const override { return true; }  ///< computed at construction
  /// The same samples as a RegionReader, e.g. to convert them to a store.
  const RegionReader& reader() const { return reader_; }
  /// All samples of the volume.
  const std::vector<std::byte>& data() const { return reader_.data(); }
  /// Where the samples are (the viewed memory for a view).
  const std::byte* samples() const { return reader_.samples(); }
  const std::byte* residentSamples() const override { return samples(); }

 private:
  void computeRanges();

  MemoryRegionReader reader_;
  int64_t brick_size_;
  int ghost_;
  std::vector<BrickInfo> bricks_;
  ComputedCellRanges cells_;
};

}  // namespace clvr
