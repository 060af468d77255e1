// Macro-cell ranges from samples, their record in a store, and the
// compute-once cache for sources that store none.
#include "store/cell_ranges.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <xxhash.h>

#include "store/brick_source.h"
#include "store/manifest.h"
#include "util/error.h"

namespace clvr {
namespace {

template <typename T>
void rangeOfBox(const std::byte* data, const Box3& d, const int64_t from[3], const int64_t to[3], float& lo,
                float& hi) {
  const int64_t nx = d.extent(0), ny = d.extent(1);
  lo = INFINITY, hi = -INFINITY;
  for (int64_t z = from[2]; z <= to[2]; ++z)
    for (int64_t y = from[1]; y <= to[1]; ++y) {
      const std::byte* row = data + (((z - d.lo[2]) * ny + (y - d.lo[1])) * nx - d.lo[0]) * int64_t(sizeof(T));
      for (int64_t x = from[0]; x <= to[0]; ++x) {
        T v;
        std::memcpy(&v, row + x * int64_t(sizeof(T)), sizeof(T));
        const float f = float(v);
        if (f != f) continue;
        lo = std::min(lo, f);
        hi = std::max(hi, f);
      }
    }
}

}  // namespace

Index3 macroCellGrid(const Box3& core) {
  Index3 c;
  for (int a = 0; a < 3; ++a) c[a] = (core.extent(a) + kMacroCell - 1) / kMacroCell;
  return c;
}

void sampleRange(const std::byte* data, const Box3& data_box, const int64_t from[3], const int64_t to[3], DType t,
                 float& lo, float& hi) {
  switch (t) {
    case DType::U8: rangeOfBox<uint8_t>(data, data_box, from, to, lo, hi); return;
    case DType::U16: rangeOfBox<uint16_t>(data, data_box, from, to, lo, hi); return;
    case DType::I16: rangeOfBox<int16_t>(data, data_box, from, to, lo, hi); return;
    case DType::F32: rangeOfBox<float>(data, data_box, from, to, lo, hi); return;
  }
}

MacroRanges macroRanges(const std::byte* data, const Box3& d, const Box3& core, DType t) {
  return macroRanges(data, d, core, t, d);
}

MacroRanges macroRanges(const std::byte* data, const Box3& d, const Box3& core, DType t, const Box3& reach) {
  CLVR_CHECK(intersect(d, reach) == reach);
  MacroRanges r;
  r.cells = macroCellGrid(core);
  const size_t n = size_t(r.cells[0] * r.cells[1] * r.cells[2]);
  r.lo.resize(n);
  r.hi.resize(n);
  for (int64_t cz = 0; cz < r.cells[2]; ++cz)
    for (int64_t cy = 0; cy < r.cells[1]; ++cy)
      for (int64_t cx = 0; cx < r.cells[0]; ++cx) {
        const int64_t c[3] = {cx, cy, cz};
        int64_t from[3], to[3];  // voxels [from, to] the cell's interpolation reads
        for (int a = 0; a < 3; ++a) {
          from[a] = core.lo[a] + c[a] * kMacroCell;
          to[a] = std::min(core.lo[a] + (c[a] + 1) * kMacroCell, core.hi[a]);  // last base + 1
          to[a] = std::min(to[a], reach.hi[a] - 1);
        }
        const size_t i = size_t((cz * r.cells[1] + cy) * r.cells[0] + cx);
        sampleRange(data, d, from, to, t, r.lo[i], r.hi[i]);
      }
  return r;
}

uint64_t cellRecordBytes(const Box3& core) {
  const Index3 c = macroCellGrid(core);
  return uint64_t(c[0] * c[1] * c[2]) * 2 * sizeof(float) + sizeof(uint64_t);
}

std::vector<std::byte> encodeCellRecord(const MacroRanges& r) {
  const size_t n = r.lo.size() * sizeof(float);
  std::vector<std::byte> out(2 * n + sizeof(uint64_t));
  std::memcpy(out.data(), r.lo.data(), n);
  std::memcpy(out.data() + n, r.hi.data(), n);
  const uint64_t hash = XXH3_64bits(out.data(), 2 * n);
  std::memcpy(out.data() + 2 * n, &hash, sizeof hash);
  return out;
}

MacroRanges decodeCellRecord(const std::byte* bytes, const Box3& core, const std::function<std::string()>& what) {
  MacroRanges r;
  r.cells = macroCellGrid(core);
  const size_t count = size_t(r.cells[0] * r.cells[1] * r.cells[2]), n = count * sizeof(float);
  uint64_t hash;
  std::memcpy(&hash, bytes + 2 * n, sizeof hash);
  const uint64_t got = XXH3_64bits(bytes, 2 * n);
  if (got != hash)
    throw CorruptDataError(fmt(what(), " is corrupt (XXH3-64 ", hashHex(got), ", record says ", hashHex(hash),
                               "); reconvert the volume"));
  r.lo.resize(count);
  r.hi.resize(count);
  std::memcpy(r.lo.data(), bytes, n);
  std::memcpy(r.hi.data(), bytes + n, n);
  return r;
}

void ComputedCellRanges::sizeFor(const BrickSource& src) const {
  if (!done_.empty()) return;
  done_.assign(size_t(src.brickCount()), 0);
  cached_.resize(size_t(src.brickCount()));
}

bool ComputedCellRanges::known(const BrickSource& src, int64_t index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  sizeFor(src);
  CLVR_CHECK(index >= 0 && index < int64_t(done_.size()), index);
  return done_[size_t(index)] != 0;
}

void ComputedCellRanges::keep(const BrickSource& src, int64_t index, const MacroRanges& r) const {
  std::lock_guard<std::mutex> lock(mutex_);
  sizeFor(src);
  CLVR_CHECK(index >= 0 && index < int64_t(done_.size()), index);
  cached_[size_t(index)] = r;
  done_[size_t(index)] = 1;
}

MacroRanges ComputedCellRanges::get(const BrickSource& src, int64_t index) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sizeFor(src);
    CLVR_CHECK(index >= 0 && index < int64_t(done_.size()), index);
    if (done_[size_t(index)]) return cached_[size_t(index)];
  }
  // Computed outside the lock: two threads may both compute a brick, and
  // both get the same answer.
  const BrickInfo& b = src.brick(index);
  std::vector<std::byte> buf;
  src.readBrick(index, buf);
  MacroRanges r = macroRanges(buf.data(), b.data, b.core, src.info().dtype);
  keep(src, index, r);
  return r;
}

}  // namespace clvr
