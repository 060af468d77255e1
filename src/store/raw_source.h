// A raw volume read in place as bricks: each brick's data box is read from
// the raw file when asked for, with no conversion step and no value ranges.
#pragma once

#include <vector>

#include "io/raw_region_reader.h"
#include "store/brick_source.h"

namespace clvr {

/// Virtual bricks over a raw file. readBrick reads the brick's data box by
/// strided reads, so it suits small volumes and first looks; convert to a
/// store for out-of-core rendering. Bricks have no range (has_range = false).
class RawSource : public BrickSource {
 public:
  /// Validates and opens the raw file (validateRawFile) and the brick
  /// parameters (validateBrickParams); throws InputError otherwise.
  explicit RawSource(const RawDesc& desc, int64_t brick_size = 64, int ghost = 2);

  const VolumeInfo& info() const override { return reader_.info(); }
  int64_t brickSize() const override { return brick_size_; }
  int ghost() const override { return ghost_; }
  const BrickInfo& brick(int64_t index) const override;
  void readBrick(int64_t index, std::vector<std::byte>& out) const override;
  std::string describe() const override { return reader_.describe(); }
  /// The reader underneath, e.g. to convert this volume to a store.
  const RegionReader& reader() const { return reader_; }

 private:
  RawRegionReader reader_;
  int64_t brick_size_;
  int ghost_;
  std::vector<BrickInfo> bricks_;
};

}  // namespace clvr
