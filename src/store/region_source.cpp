// Bricks read on demand through a RegionReader, a tile of brick rows at a time.
#include "store/region_source.h"

#include <algorithm>

#include "io/box_copy.h"
#include "store/brick_params.h"
#include "util/error.h"

namespace clvr {

RegionSource::RegionSource(std::unique_ptr<RegionReader> reader, int64_t brick_size, int ghost, uint64_t tile_bytes)
    : reader_(std::move(reader)), brick_size_(brick_size), ghost_(ghost) {
  CLVR_CHECK(reader_);
  validateBrickParams(brick_size, ghost, reader_->describe());
  const VolumeInfo& v = reader_->info();
  validateVolumeInfo(v, reader_->describe());
  bricks_ = layoutBricks(v, brick_size_, ghost_);
  if (tile_bytes == 0) return;
  const Index3 grid = brickGrid();
  const uint64_t s = uint64_t(dtypeBytes(v.dtype));
  const int64_t g2 = 2 * ghost_;
  tile_cols_ = std::min<int64_t>(grid[0], int64_t((kInPlaceMinRun / s + uint64_t(brick_size_) - 1) / uint64_t(brick_size_)));
  const auto extent = [&](int64_t n, int a) { return uint64_t(std::min<int64_t>(v.dims[a], n * brick_size_ + g2)); };
  const uint64_t slab = extent(tile_cols_, 0) * extent(1, 2) * s;  // one row of bricks of the tile
  tile_rows_ = 1;
  while (tile_rows_ < grid[1] && extent(tile_rows_ + 1, 1) * slab <= tile_bytes) ++tile_rows_;
  max_tiles_ = std::max<size_t>(2, size_t(kInPlaceTileCache / (extent(tile_rows_, 1) * slab)));
}

const BrickInfo& RegionSource::brick(int64_t index) const {
  CLVR_CHECK(index >= 0 && index < int64_t(bricks_.size()), index);
  return bricks_[size_t(index)];
}

const RegionSource::Tile& RegionSource::tileFor(const Index3& b) const {
  const Index3 grid = brickGrid();
  const int64_t gx = (grid[0] + tile_cols_ - 1) / tile_cols_, gy = (grid[1] + tile_rows_ - 1) / tile_rows_;
  const int64_t id = (b[2] * gy + b[1] / tile_rows_) * gx + b[0] / tile_cols_;
  for (auto it = tiles_.begin(); it != tiles_.end(); ++it)
    if (it->id == id) {
      tiles_.splice(tiles_.begin(), tiles_, it);
      return tiles_.front();
    }
  // The union of the data boxes of the tile's bricks.
  const int64_t bx0 = (b[0] / tile_cols_) * tile_cols_, bx1 = std::min(grid[0], bx0 + tile_cols_);
  const int64_t by0 = (b[1] / tile_rows_) * tile_rows_, by1 = std::min(grid[1], by0 + tile_rows_);
  Tile t;
  t.id = id;
  t.box = Box3{brick(brickIndex({bx0, by0, b[2]})).data.lo, brick(brickIndex({bx1 - 1, by1 - 1, b[2]})).data.hi};
  if (tiles_.size() >= max_tiles_) {
    t.data = std::move(tiles_.back().data);  // reuse the oldest tile's buffer
    tiles_.pop_back();
  }
  t.data.resize(uint64_t(t.box.count()) * uint64_t(dtypeBytes(info().dtype)));
  reader_->readBox(t.box, t.data.data());
  tiles_.push_front(std::move(t));
  return tiles_.front();
}

void RegionSource::readBrick(int64_t index, std::vector<std::byte>& out) const {
  const BrickInfo& b = brick(index);
  out.resize(b.bytes);
  if (tile_cols_ == 0) {
    reader_->readBox(b.data, out.data());
    return;
  }
  const Index3 grid = brickGrid();
  const Index3 at{index % grid[0], (index / grid[0]) % grid[1], index / (grid[0] * grid[1])};
  std::lock_guard<std::mutex> lock(mu_);
  const Tile& t = tileFor(at);
  copyBox(t.data.data(), t.box, out.data(), b.data, b.data, dtypeBytes(info().dtype));
}

}  // namespace clvr
