// Bricks read on demand through a RegionReader.
#include "store/region_source.h"

#include "store/brick_params.h"
#include "util/error.h"

namespace clvr {

RegionSource::RegionSource(std::unique_ptr<RegionReader> reader, int64_t brick_size, int ghost)
    : reader_(std::move(reader)), brick_size_(brick_size), ghost_(ghost) {
  CLVR_CHECK(reader_);
  validateBrickParams(brick_size, ghost, reader_->describe());
  validateVolumeInfo(reader_->info(), reader_->describe());
  bricks_ = layoutBricks(reader_->info(), brick_size_, ghost_);
}

const BrickInfo& RegionSource::brick(int64_t index) const {
  CLVR_CHECK(index >= 0 && index < int64_t(bricks_.size()), index);
  return bricks_[size_t(index)];
}

void RegionSource::readBrick(int64_t index, std::vector<std::byte>& out) const {
  const BrickInfo& b = brick(index);
  out.resize(b.bytes);
  reader_->readBox(b.data, out.data());
}

}  // namespace clvr
