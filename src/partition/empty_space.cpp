// Brick transparency from value ranges.
#include "partition/empty_space.h"

#include "store/cell_ranges.h"
#include "store/memory_source.h"
#include "util/error.h"

namespace clvr {

bool brickTransparent(const BrickInfo& b, const TfTable& table) {
  return b.has_range && table.transparentOver(b.vmin, b.vmax);
}

std::vector<uint8_t> transparentBricks(const BrickSource& src, const TfTable& table) {
  std::vector<uint8_t> out(size_t(src.brickCount()));
  for (int64_t i = 0; i < src.brickCount(); ++i) out[size_t(i)] = brickTransparent(src.brick(i), table);
  return out;
}

void markOutsideEmpty(const Index3& grid, const Box3& region, std::vector<uint8_t>& empty) {
  CLVR_CHECK(int64_t(empty.size()) == grid[0] * grid[1] * grid[2]);
  for (int64_t z = 0; z < grid[2]; ++z)
    for (int64_t y = 0; y < grid[1]; ++y)
      for (int64_t x = 0; x < grid[0]; ++x) {
        const bool inside = x >= region.lo[0] && x < region.hi[0] && y >= region.lo[1] && y < region.hi[1] &&
                            z >= region.lo[2] && z < region.hi[2];
        if (!inside) empty[size_t((z * grid[1] + y) * grid[0] + x)] = 1;
      }
}

std::vector<float> brickOccupancy(const BrickSource& src, const std::vector<uint8_t>& empty, const TfTable& table) {
  std::vector<float> f(size_t(src.brickCount()), 1.0f);
  const bool in_memory = dynamic_cast<const MemorySource*>(&src) != nullptr;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    if (size_t(i) < empty.size() && empty[size_t(i)]) {
      f[size_t(i)] = 0.0f;
      continue;
    }
    // In memory the ranges cost one pass the renderer would make anyway (it
    // keeps them); elsewhere they would cost a read of the brick.
    if (!src.cellRangesReady(i) && !in_memory) continue;
    const MacroRanges r = src.cellRanges(i);
    size_t kept = 0;
    for (size_t c = 0; c < r.lo.size(); ++c) kept += r.lo[c] <= r.hi[c] && !table.transparentOver(r.lo[c], r.hi[c]);
    if (!r.lo.empty()) f[size_t(i)] = float(double(kept) / double(r.lo.size()));
  }
  return f;
}

}  // namespace clvr
