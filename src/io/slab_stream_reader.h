// A forward-only window over a reader that cannot seek cheaply (compressed
// data, image slices): whole z-slices are decoded once, in order, and kept
// while requests still need them, so the divider's overlapping z-slabs and
// its several tiles per slab read the input exactly once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "io/region_reader.h"

namespace clvr {

/// Serves boxes from a window of full slices [z0, z1) of `in`. A request
/// whose slices start at or after z0 drops the slices below it and decodes
/// the missing ones after z1 with one readBox of full slices; a request that
/// starts below z0 (going back) is passed to `in` unchanged. Memory: the
/// z extent of the largest request, in full slices. Thread-safe.
class SlabStreamReader : public RegionReader {
 public:
  /// Reads through `in`, which must outlive this reader.
  explicit SlabStreamReader(const RegionReader& in) : in_(in) {}

  const VolumeInfo& info() const override { return in_.info(); }
  void readBox(const Box3& box, std::byte* out) const override;
  std::string describe() const override { return in_.describe(); }
  const SampleReader* sampleReader() const override { return in_.sampleReader(); }

 private:
  void advanceTo(int64_t lo, int64_t hi) const;

  const RegionReader& in_;
  mutable std::mutex mu_;
  mutable std::vector<std::byte> window_;  // slices [z0_, z1_), x fastest
  mutable int64_t z0_ = 0, z1_ = 0;
};

}  // namespace clvr
