// Bricks read on demand from a raw file.
#include "store/raw_source.h"

#include "store/brick_params.h"
#include "util/error.h"

namespace clvr {

RawSource::RawSource(const RawDesc& desc, int64_t brick_size, int ghost)
    : reader_(desc), brick_size_(brick_size), ghost_(ghost) {
  validateBrickParams(brick_size, ghost, desc.path);
  bricks_ = layoutBricks(reader_.info(), brick_size_, ghost_);
}

const BrickInfo& RawSource::brick(int64_t index) const {
  CLVR_CHECK(index >= 0 && index < int64_t(bricks_.size()), index);
  return bricks_[size_t(index)];
}

void RawSource::readBrick(int64_t index, std::vector<std::byte>& out) const {
  const BrickInfo& b = brick(index);
  out.resize(b.bytes);
  reader_.readBox(b.data, out.data());
}

}  // namespace clvr
