// Any BrickSource read as a RegionReader (boxes assembled from its bricks
// through a brick cache), so a store can feed the volume divider: the
// pyramid builds each level from the level below this way.
#pragma once

#include <memory>

#include "cache/brick_cache.h"
#include "io/region_reader.h"

namespace clvr {

class SourceRegionReader : public RegionReader {
 public:
  /// Reads `src` through a cache of `cache_bytes` (at least its largest brick).
  SourceRegionReader(const BrickSource& src, uint64_t cache_bytes);
  const VolumeInfo& info() const override { return src_.info(); }
  void readBox(const Box3& box, std::byte* out) const override;
  std::string describe() const override { return src_.describe(); }

 private:
  const BrickSource& src_;
  std::unique_ptr<BrickCache> cache_;
};

}  // namespace clvr
