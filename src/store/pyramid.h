// The multi-resolution pyramid of a store: level l holds the volume at half
// the resolution of level l-1 (sample i of level l sits where sample i*2^l of
// level 0 does), each level a complete store of its own in the subdirectory
// `lod<l>` with its bricks' value ranges. Levels are built after level 0, one
// streaming pass each over the level below, within the same memory budget,
// and opened by discovery: a store's levels are lod1, lod2, ... up to the
// first one missing, so a pyramid interrupted midway is still a valid store.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/region_reader.h"
#include "store/store_source.h"
#include "store/volume_divider.h"

namespace clvr {

/// The grid of level `l` of a volume: dims (d-1)/2^l + 1, spacing * 2^l.
VolumeInfo levelInfo(const VolumeInfo& base, int l);
/// Levels worth building: halve until every axis fits in one brick.
int autoLevels(const VolumeInfo& base, int64_t brick_size);

/// Level l+1 of a volume read through `finer` (level l): each sample is the
/// [1/4, 1/2, 1/4] tent filter over its 3^3 neighbours at level l (edges
/// replicated), rounded to the type. Reads level l one output slice at a
/// time, so its own buffer is ~12 output slices of the box asked for.
class DownsampleReader : public RegionReader {
 public:
  explicit DownsampleReader(const RegionReader& finer);
  const VolumeInfo& info() const override { return info_; }
  void readBox(const Box3& box, std::byte* out) const override;
  std::string describe() const override { return "half of " + finer_.describe(); }

 private:
  const RegionReader& finer_;
  VolumeInfo info_;
};

/// Builds levels 1..levels of the store at `dir` (levels <= 0: autoLevels),
/// each into `dir/lod<l>` atomically. Returns the levels built.
int buildPyramid(const std::string& dir, int levels, const ConvertOptions& opt);

/// Level 0 and every complete level of the store at `dir`.
std::vector<std::unique_ptr<StoreSource>> openPyramid(const std::string& dir);

}  // namespace clvr
