// Bricks cut from an in-memory volume, with per-brick value ranges.
#include "store/memory_source.h"

#include <utility>

#include "store/brick_params.h"
#include "store/value_range.h"
#include "util/error.h"

namespace clvr {

MemorySource::MemorySource(std::vector<std::byte> data, const VolumeInfo& info, int64_t brick_size, int ghost)
    : reader_(std::move(data), info), brick_size_(brick_size), ghost_(ghost) {
  computeRanges();
}

MemorySource::MemorySource(const std::byte* samples, const VolumeInfo& info, int64_t brick_size, int ghost,
                           std::string name)
    : reader_(samples, info, std::move(name)), brick_size_(brick_size), ghost_(ghost) {
  computeRanges();
}

void MemorySource::computeRanges() {
  const VolumeInfo& info = reader_.info();
  validateBrickParams(brick_size_, ghost_, reader_.describe());
  bricks_ = layoutBricks(info, brick_size_, ghost_);
  std::vector<std::byte> buf;
  for (int64_t i = 0; i < int64_t(bricks_.size()); ++i) {
    BrickInfo& b = bricks_[size_t(i)];
    readBrick(i, buf);
    const ValueRange r = computeRange(buf.data(), uint64_t(b.data.count()), info.dtype);
    b.has_range = r.valid;
    b.vmin = r.min;
    b.vmax = r.max;
  }
}

const BrickInfo& MemorySource::brick(int64_t index) const {
  CLVR_CHECK(index >= 0 && index < int64_t(bricks_.size()), index);
  return bricks_[size_t(index)];
}

void MemorySource::readBrick(int64_t index, std::vector<std::byte>& out) const {
  const BrickInfo& b = brick(index);
  out.resize(b.bytes);
  reader_.readBox(b.data, out.data());
}

}  // namespace clvr
