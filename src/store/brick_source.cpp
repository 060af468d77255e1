// Brick grid arithmetic shared by every BrickSource.
#include "store/brick_source.h"

#include <cstring>

#include "util/error.h"

namespace clvr {

bool isConstantBrick(const BrickInfo& b, DType t) { return t != DType::F32 && b.has_range && b.vmin == b.vmax; }

void constantBrickSample(const BrickInfo& b, DType t, std::byte* out) {
  CLVR_CHECK(isConstantBrick(b, t), "brick range [", b.vmin, ", ", b.vmax, "] holds more than one value");
  // Integer samples' ranges are exact in float (at most 16 bits).
  const auto put = [&](auto v) { std::memcpy(out, &v, sizeof v); };
  switch (t) {
    case DType::U8: put(uint8_t(b.vmin)); break;
    case DType::U16: put(uint16_t(b.vmin)); break;
    case DType::I16: put(int16_t(b.vmin)); break;
    case DType::F32: break;
  }
}

static int64_t ceilDiv(int64_t a, int64_t b) { return (a + b - 1) / b; }

Index3 BrickSource::brickGrid() const {
  const Index3& d = info().dims;
  const int64_t b = brickSize();
  return {ceilDiv(d[0], b), ceilDiv(d[1], b), ceilDiv(d[2], b)};
}

int64_t BrickSource::brickCount() const {
  const Index3 g = brickGrid();
  return g[0] * g[1] * g[2];
}

int64_t BrickSource::brickIndex(const Index3& b) const {
  const Index3 g = brickGrid();
  CLVR_CHECK(b[0] >= 0 && b[0] < g[0] && b[1] >= 0 && b[1] < g[1] && b[2] >= 0 && b[2] < g[2]);
  return (b[2] * g[1] + b[1]) * g[0] + b[0];
}

std::vector<BrickInfo> layoutBricks(const VolumeInfo& v, int64_t brick_size, int ghost) {
  CLVR_CHECK(brick_size > 0 && ghost >= 0);
  const Index3 g{ceilDiv(v.dims[0], brick_size), ceilDiv(v.dims[1], brick_size), ceilDiv(v.dims[2], brick_size)};
  std::vector<BrickInfo> bricks;
  bricks.reserve(size_t(g[0] * g[1] * g[2]));
  for (int64_t bz = 0; bz < g[2]; ++bz)
    for (int64_t by = 0; by < g[1]; ++by)
      for (int64_t bx = 0; bx < g[0]; ++bx) {
        BrickInfo b;
        const Index3 idx{bx, by, bz};
        for (int a = 0; a < 3; ++a) {
          b.core.lo[a] = idx[a] * brick_size;
          b.core.hi[a] = std::min(v.dims[a], b.core.lo[a] + brick_size);
        }
        b.data = growClamped(b.core, ghost, v.dims);
        b.bytes = uint64_t(b.data.count()) * uint64_t(dtypeBytes(v.dtype));
        bricks.push_back(b);
      }
  return bricks;
}

}  // namespace clvr
