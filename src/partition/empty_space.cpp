// Brick transparency from value ranges.
#include "partition/empty_space.h"

namespace clvr {

bool brickTransparent(const BrickInfo& b, const TfTable& table) {
  return b.has_range && table.transparentOver(b.vmin, b.vmax);
}

std::vector<uint8_t> transparentBricks(const BrickSource& src, const TfTable& table) {
  std::vector<uint8_t> out(size_t(src.brickCount()));
  for (int64_t i = 0; i < src.brickCount(); ++i) out[size_t(i)] = brickTransparent(src.brick(i), table);
  return out;
}

}  // namespace clvr
