// A block's macro-cell ranges from its bricks' ranges, and occupancy.
#include "render/opencl/macro_cells.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>

#include "render/scene/shading.h"

namespace clvr {
namespace {

// Where the block's cells lie along one axis: for cell c, the brick (along
// the axis) and brick cell holding it, or brick -1 when the brick's cell
// spans other samples than the block's (misaligned, or cut by a core or
// data edge at a different place).
struct AxisCells {
  std::vector<int64_t> brick, cell;
  std::vector<int64_t> from, to;  // the block cell's sample span [from, to]
};

AxisCells axisCells(const BrickSource& src, const Box3& data_box, const Box3& core, int a, int64_t n) {
  const int64_t B = src.brickSize(), dims = src.info().dims[a];
  AxisCells ax;
  for (int64_t c = 0; c < n; ++c) {
    const int64_t from = core.lo[a] + c * kMacroCell;
    const int64_t to = std::min({from + kMacroCell, core.hi[a], data_box.hi[a] - 1});
    const int64_t b = from / B, blo = b * B, bhi = std::min(dims, blo + B);
    const int64_t bdata_hi = std::min(dims, bhi + src.ghost());
    const int64_t bto = std::min({from + kMacroCell, bhi, bdata_hi - 1});
    const bool same = (from - blo) % kMacroCell == 0 && to == bto;
    ax.brick.push_back(same ? b : -1);
    ax.cell.push_back((from - blo) / kMacroCell);
    ax.from.push_back(from);
    ax.to.push_back(to);
  }
  return ax;
}

// Brick `index`'s ranges: from the source when it has them, else from the
// block's samples when they hold the brick's data box (kept by the source
// for the next block), else read by the source.
MacroRanges brickRanges(const BrickSource& src, int64_t index, const std::byte* data, const Box3& data_box) {
  if (src.cellRangesReady(index)) return src.cellRanges(index);
  const BrickInfo& b = src.brick(index);
  if (!(intersect(data_box, b.data) == b.data)) return src.cellRanges(index);
  MacroRanges r = macroRanges(data, data_box, b.core, src.info().dtype, b.data);
  src.keepCellRanges(index, r);
  return r;
}

}  // namespace

MacroRanges blockMacroRanges(const BrickSource& src, const std::byte* data, const Box3& data_box, const Box3& core) {
  const DType t = src.info().dtype;
  if (src.brickSize() % kMacroCell != 0) return macroRanges(data, data_box, core, t);
  MacroRanges r;
  r.cells = macroCellGrid(core);
  r.lo.resize(size_t(r.cells[0] * r.cells[1] * r.cells[2]));
  r.hi.resize(r.lo.size());
  AxisCells ax[3];
  for (int a = 0; a < 3; ++a) ax[a] = axisCells(src, data_box, core, a, r.cells[a]);
  std::map<int64_t, MacroRanges> bricks;  // the bricks' ranges, fetched once each
  for (int64_t cz = 0; cz < r.cells[2]; ++cz)
    for (int64_t cy = 0; cy < r.cells[1]; ++cy)
      for (int64_t cx = 0; cx < r.cells[0]; ++cx) {
        const size_t i = size_t((cz * r.cells[1] + cy) * r.cells[0] + cx);
        const int64_t bx = ax[0].brick[size_t(cx)], by = ax[1].brick[size_t(cy)], bz = ax[2].brick[size_t(cz)];
        if (bx < 0 || by < 0 || bz < 0) {
          const int64_t from[3] = {ax[0].from[size_t(cx)], ax[1].from[size_t(cy)], ax[2].from[size_t(cz)]};
          const int64_t to[3] = {ax[0].to[size_t(cx)], ax[1].to[size_t(cy)], ax[2].to[size_t(cz)]};
          sampleRange(data, data_box, from, to, t, r.lo[i], r.hi[i]);
          continue;
        }
        const int64_t index = src.brickIndex({bx, by, bz});
        auto it = bricks.find(index);
        if (it == bricks.end()) it = bricks.emplace(index, brickRanges(src, index, data, data_box)).first;
        const MacroRanges& br = it->second;
        const size_t j = size_t((ax[2].cell[size_t(cz)] * br.cells[1] + ax[1].cell[size_t(cy)]) * br.cells[0] +
                                ax[0].cell[size_t(cx)]);
        r.lo[i] = br.lo[j];
        r.hi[i] = br.hi[j];
      }
  return r;
}

std::vector<uint8_t> macroOccupancy(const MacroRanges& r, const TfTable& table) {
  std::vector<uint8_t> occ(r.lo.size());
  for (size_t i = 0; i < occ.size(); ++i)
    occ[i] = r.lo[i] <= r.hi[i] && !table.transparentOver(r.lo[i], r.hi[i]);
  return occ;
}

std::vector<uint8_t> isoOccupancy(const MacroRanges& r, double iso) {
  std::vector<uint8_t> occ(r.lo.size());
  for (size_t i = 0; i < occ.size(); ++i) occ[i] = !rangeExcludesIso(r.lo[i], r.hi[i], iso);
  return occ;
}

std::vector<uint8_t> projectionCellBounds(const MacroRanges& r, RenderMode mode, DType t) {
  if (mode != RenderMode::Mip && mode != RenderMode::Minip) return {};
  const size_t cells = r.lo.size(), size = size_t(dtypeBytes(t));
  std::vector<uint8_t> out(cells * size);
  for (size_t i = 0; i < cells; ++i) {
    const float v = r.lo[i] > r.hi[i] ? std::numeric_limits<float>::quiet_NaN()
                                      : mode == RenderMode::Mip ? r.hi[i] : r.lo[i];
    uint8_t* at = out.data() + i * size;
    const auto put = [at](auto sample) { std::memcpy(at, &sample, sizeof sample); };
    switch (t) {
      case DType::U8: put(uint8_t(v)); break;
      case DType::U16: put(uint16_t(v)); break;
      case DType::I16: put(int16_t(v)); break;
      case DType::F32: put(v); break;
    }
  }
  return out;
}

int macroCellBytes(RenderMode mode, DType t) {
  return mode == RenderMode::Mip || mode == RenderMode::Minip ? dtypeBytes(t) : 1;
}

}  // namespace clvr
