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

std::vector<float> brickOccupancy(const BrickSource& src, const std::vector<uint8_t>& empty) {
  std::vector<float> f(size_t(src.brickCount()), 1.0f);
  for (size_t i = 0; i < empty.size() && i < f.size(); ++i) f[i] = empty[i] ? 0.0f : 1.0f;
  return f;
}

}  // namespace clvr
