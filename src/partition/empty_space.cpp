// Brick transparency from value ranges.
#include "partition/empty_space.h"

#include "store/cell_ranges.h"
#include "store/memory_source.h"

namespace clvr {

bool brickTransparent(const BrickInfo& b, const TfTable& table) {
  return b.has_range && table.transparentOver(b.vmin, b.vmax);
}

std::vector<uint8_t> transparentBricks(const BrickSource& src, const TfTable& table) {
  std::vector<uint8_t> out(size_t(src.brickCount()));
  for (int64_t i = 0; i < src.brickCount(); ++i) out[size_t(i)] = brickTransparent(src.brick(i), table);
  return out;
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
