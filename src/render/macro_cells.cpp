// Macro-cell ranges and occupancy.
#include "render/macro_cells.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace clvr {
namespace {

template <typename T>
void rangesOf(const std::byte* data, const Box3& d, const Box3& core, MacroRanges& r) {
  const int64_t nx = d.extent(0), ny = d.extent(1);
  for (int64_t cz = 0; cz < r.cells[2]; ++cz)
    for (int64_t cy = 0; cy < r.cells[1]; ++cy)
      for (int64_t cx = 0; cx < r.cells[0]; ++cx) {
        const int64_t c[3] = {cx, cy, cz};
        int64_t from[3], to[3];  // voxels [from, to] the cell's interpolation reads
        for (int a = 0; a < 3; ++a) {
          from[a] = core.lo[a] + c[a] * kMacroCell;
          to[a] = std::min(core.lo[a] + (c[a] + 1) * kMacroCell, core.hi[a]);  // last base + 1
          to[a] = std::min(to[a], d.hi[a] - 1);
        }
        float lo = INFINITY, hi = -INFINITY;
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
        const size_t i = size_t((cz * r.cells[1] + cy) * r.cells[0] + cx);
        r.lo[i] = lo;
        r.hi[i] = hi;
      }
}

}  // namespace

MacroRanges macroRanges(const std::byte* data, const Box3& data_box, const Box3& core, DType t) {
  MacroRanges r;
  for (int a = 0; a < 3; ++a) r.cells[a] = (core.extent(a) + kMacroCell - 1) / kMacroCell;
  const size_t n = size_t(r.cells[0] * r.cells[1] * r.cells[2]);
  r.lo.resize(n);
  r.hi.resize(n);
  switch (t) {
    case DType::U8: rangesOf<uint8_t>(data, data_box, core, r); break;
    case DType::U16: rangesOf<uint16_t>(data, data_box, core, r); break;
    case DType::I16: rangesOf<int16_t>(data, data_box, core, r); break;
    case DType::F32: rangesOf<float>(data, data_box, core, r); break;
  }
  return r;
}

std::vector<uint8_t> macroOccupancy(const MacroRanges& r, const TfTable& table) {
  std::vector<uint8_t> occ(r.lo.size());
  for (size_t i = 0; i < occ.size(); ++i)
    occ[i] = r.lo[i] <= r.hi[i] && !table.transparentOver(r.lo[i], r.hi[i]);
  return occ;
}

}  // namespace clvr
