// Macro-cell ranges bound every value the trilinear interpolant takes in the
// cell, so skipping a cell the table makes transparent is exact.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "render/macro_cells.h"
#include "shared/sampling.h"

namespace clvr {
namespace {

TEST(MacroCells, RangesBoundTheInterpolantInEveryCell) {
  // A block of 29x21x17 core samples (cells cut at the core's edge) inside a
  // data box with ghosts, random uint16 data.
  const Box3 data{{3, 5, 7}, {36, 28, 26}};
  const Box3 core{{5, 7, 9}, {34, 28, 26}};  // touches the data's upper y/z faces
  std::mt19937 rng(3);
  std::vector<uint16_t> vals(size_t(data.count()));
  for (auto& x : vals) x = uint16_t(rng() % 60000);
  std::vector<std::byte> bytes(vals.size() * 2);
  std::memcpy(bytes.data(), vals.data(), bytes.size());
  const MacroRanges r = macroRanges(bytes.data(), data, core, DType::U16);
  EXPECT_EQ(r.cells, (Index3{4, 3, 3}));
  const auto voxel = [&](int64_t x, int64_t y, int64_t z) {
    x = std::min(x, data.hi[0] - 1) - data.lo[0];
    y = std::min(y, data.hi[1] - 1) - data.lo[1];
    z = std::min(z, data.hi[2] - 1) - data.lo[2];
    return float(vals[size_t((z * data.extent(1) + y) * data.extent(0) + x)]);
  };
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    float x[3];
    for (int a = 0; a < 3; ++a) x[a] = float(core.lo[a]) + u(rng) * float(core.extent(a) - 1);
    int i0[3];
    float f[3], c[8];
    clvr_trilinear_base(x, i0, f);
    for (int k = 0; k < 8; ++k) c[k] = voxel(i0[0] + (k & 1), i0[1] + ((k >> 1) & 1), i0[2] + (k >> 2));
    const float value = clvr_trilinear(c, f);
    const int64_t cx = (i0[0] - core.lo[0]) / kMacroCell, cy = (i0[1] - core.lo[1]) / kMacroCell,
                  cz = (i0[2] - core.lo[2]) / kMacroCell;
    const size_t cell = size_t((cz * r.cells[1] + cy) * r.cells[0] + cx);
    ASSERT_GE(value, r.lo[cell]);
    ASSERT_LE(value, r.hi[cell]);
  }
}

TEST(MacroCells, OccupancyMarksOnlyCellsTheTableShows) {
  MacroRanges r;
  r.cells = {3, 1, 1};
  r.lo = {0, 10, 200};
  r.hi = {5, 150, 255};
  TransferFunction tf;
  tf.points = {{0, 0, 0, 0, 0}, {100, 0, 0, 0, 0}, {110, 1, 1, 1, 0.5}, {180, 1, 1, 1, 0.5}, {190, 0, 0, 0, 0}};
  const std::vector<uint8_t> occ = macroOccupancy(r, buildTfTable(tf, 0.5));
  EXPECT_EQ(occ, (std::vector<uint8_t>{0, 1, 0}));
}

}  // namespace
}  // namespace clvr
