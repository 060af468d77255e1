// Boxes of a brick source, assembled through a cache.
#include "store/source_region_reader.h"

#include <algorithm>

#include "cache/block_assembly.h"

namespace clvr {

SourceRegionReader::SourceRegionReader(const BrickSource& src, uint64_t cache_bytes) : src_(src) {
  uint64_t largest = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) largest = std::max(largest, src.brick(i).bytes);
  cache_ = std::make_unique<BrickCache>(src, std::max(cache_bytes, largest));
}

void SourceRegionReader::readBox(const Box3& box, std::byte* out) const { assembleBlock(*cache_, src_, box, out); }

}  // namespace clvr
