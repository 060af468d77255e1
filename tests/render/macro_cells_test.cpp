// Macro-cell ranges bound every value the trilinear interpolant takes in the
// cell, so skipping a cell the table makes transparent is exact.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "io/memory_region_reader.h"
#include "render/opencl/macro_cells.h"
#include "shared/sampling.h"
#include "store/memory_source.h"
#include "store/store_source.h"
#include "store/volume_divider.h"
#include "support/forwarding_source.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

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

// A source that forwards to another and counts the cell ranges asked of it.
class CountingSource : public test::ForwardingSource {
 public:
  using ForwardingSource::ForwardingSource;
  void readBrick(int64_t i, std::vector<std::byte>& out) const override {
    ++reads;
    inner_.readBrick(i, out);
  }
  MacroRanges cellRanges(int64_t i) const override {
    ++asked;
    return inner_.cellRanges(i);
  }
  void keepCellRanges(int64_t i, const MacroRanges& r) const override {
    ++asked;
    inner_.keepCellRanges(i, r);
  }
  mutable int asked = 0;  ///< bricks whose ranges were looked up or kept
  mutable int reads = 0;
};

// blockMacroRanges against macroRanges over the block's samples, for random
// blocks of `src`: unions of bricks (level-0 blocks) and boxes at any
// offset (coarse levels' blocks). Returns the bricks whose ranges were used.
// A union of bricks holds its bricks' data boxes, so it never reads a brick
// (a source that stores no ranges keeps those the block's samples give).
int expectBlockRangesFromSamples(const BrickSource& src, const std::vector<std::byte>& volume, std::mt19937& rng) {
  const VolumeInfo& v = src.info();
  const CountingSource counting(src);
  const Index3 g = src.brickGrid();
  for (int k = 0; k < 40; ++k) {
    Box3 core;
    for (int a = 0; a < 3; ++a) {
      if (k % 2 == 0) {  // whole bricks
        const int64_t b0 = int64_t(rng() % uint64_t(g[a])), b1 = b0 + 1 + int64_t(rng() % uint64_t(g[a] - b0));
        core.lo[a] = b0 * src.brickSize();
        core.hi[a] = std::min(v.dims[a], b1 * src.brickSize());
      } else {
        core.lo[a] = int64_t(rng() % uint64_t(v.dims[a]));
        core.hi[a] = core.lo[a] + 1 + int64_t(rng() % uint64_t(v.dims[a] - core.lo[a]));
      }
    }
    const Box3 data = growClamped(core, src.ghost(), v.dims);
    const std::vector<std::byte> bytes = test::extractBox(volume, v, data);
    const MacroRanges expect = macroRanges(bytes.data(), data, core, v.dtype);
    const int reads = counting.reads;
    const MacroRanges got = blockMacroRanges(counting, bytes.data(), data, core);
    if (k % 2 == 0) {
      EXPECT_EQ(counting.reads, reads) << "block " << k << " read a brick";
    }
    EXPECT_EQ(got.cells, expect.cells);
    for (size_t c = 0; c < expect.lo.size(); ++c) {
      // Bit-exact, NaN-free: the same floats the samples give.
      EXPECT_EQ(std::memcmp(&got.lo[c], &expect.lo[c], 4), 0) << "cell " << c << " of block " << k;
      EXPECT_EQ(std::memcmp(&got.hi[c], &expect.hi[c], 4), 0) << "cell " << c << " of block " << k;
    }
  }
  return counting.asked;
}

std::vector<std::byte> volumeWithNaNs(const VolumeInfo& v, uint64_t seed) {
  std::vector<std::byte> data = test::randomVolume(v, seed);
  if (v.dtype != DType::F32) return data;
  const float specials[3] = {NAN, INFINITY, -INFINITY};
  for (size_t i = 0; i < data.size() / 4; i += 29) std::memcpy(&data[i * 4], &specials[i % 3], 4);
  return data;
}

TEST(BlockMacroRanges, EqualTheSamplesRangesForEveryBrickLayout) {
  std::mt19937 rng(9);
  for (const DType t : {DType::U16, DType::F32}) {
    const VolumeInfo v = test::makeInfo(61, 45, 37, t);
    const std::vector<std::byte> data = volumeWithNaNs(v, 4);
    // {brick, ghost}: multiples of the cell with ghosts (bricks' ranges
    // used), without ghosts and not multiples (samples used).
    for (const auto& [brick, ghost] : std::vector<std::pair<int64_t, int>>{{16, 2}, {8, 1}, {24, 2}, {16, 0}, {12, 2}}) {
      const MemorySource src(data, v, brick, ghost);
      const int asked = expectBlockRangesFromSamples(src, data, rng);
      if (brick % kMacroCell == 0 && ghost > 0) {
        EXPECT_GT(asked, 40) << brick << " " << ghost;
      }
      if (brick % kMacroCell != 0) {
        EXPECT_EQ(asked, 0) << brick;
      }
    }
  }
}

TEST(BlockMacroRanges, EqualTheSamplesRangesFromStoresOfBothVersions) {
  std::mt19937 rng(10);
  const VolumeInfo v = test::makeInfo(50, 33, 40, DType::F32);
  const std::vector<std::byte> data = volumeWithNaNs(v, 6);
  test::TempDir dir;
  for (const int version : {1, 2}) {
    ConvertOptions opt{16, 2, 1u << 20};
    opt.store_version = version;
    const std::string path = dir.file("v" + std::to_string(version));
    convertToStore(MemoryRegionReader(data, v), path, opt);
    const StoreSource s(path);
    EXPECT_EQ(s.storesCellRanges(), version == 2);
    EXPECT_GT(expectBlockRangesFromSamples(s, data, rng), 40);
  }
}

}  // namespace
}  // namespace clvr
