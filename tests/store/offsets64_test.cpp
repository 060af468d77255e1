// 64-bit index arithmetic: a volume of more than 2^32 voxels with axes longer
// than 65536 samples (70000 x 70000 x 1000 uint16, 9.8 TB) is laid out,
// tiled, addressed and described by a manifest with exact 64-bit values,
// computed here from independent integer formulas, without allocating it; and
// a real conversion of a 70000-sample axis through a stub reader.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/sample_reader.h"
#include "store/manifest.h"
#include "store/store_source.h"
#include "store/volume_divider.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

// Exact products that cannot overflow, to check the 64-bit arithmetic against.
__extension__ typedef unsigned __int128 u128;

TEST(Offsets64, BrickLayoutOfAVolumeBeyond2To32VoxelsIsExact) {
  const VolumeInfo v = test::makeInfo(70000, 70000, 1000, DType::U16);
  ASSERT_GT(u128(v.voxelCount()), u128(1) << 32);
  EXPECT_EQ(v.bytes(), uint64_t(70000) * 70000 * 1000 * 2);
  const int64_t B = 1024;
  const auto bricks = layoutBricks(v, B, 2);
  const int64_t g = (70000 + B - 1) / B;  // 69
  ASSERT_EQ(int64_t(bricks.size()), g * g * 1);
  u128 total = 0;
  for (int64_t by = 0; by < g; ++by)
    for (int64_t bx = 0; bx < g; ++bx) {
      const BrickInfo& b = bricks[size_t(by * g + bx)];
      const int64_t x0 = bx * B, x1 = std::min<int64_t>(70000, x0 + B);
      const int64_t y0 = by * B, y1 = std::min<int64_t>(70000, y0 + B);
      ASSERT_EQ(b.core.lo[0], x0);
      ASSERT_EQ(b.core.hi[1], y1);
      const u128 ex = u128(std::min<int64_t>(70000, x1 + 2) - std::max<int64_t>(0, x0 - 2));
      const u128 ey = u128(std::min<int64_t>(70000, y1 + 2) - std::max<int64_t>(0, y0 - 2));
      ASSERT_EQ(u128(b.bytes), ex * ey * 1000 * 2);
      total += u128(b.bytes);
    }
  // The bricks.bin of this store would be ~9.8 TB: offsets need all 64 bits' worth of care.
  EXPECT_GT(total, u128(1) << 42);
  EXPECT_LT(total, u128(1) << 63);
}

TEST(Offsets64, TilePlansForLongAxesFitTheBudgetExactly) {
  const VolumeInfo v = test::makeInfo(70000, 70000, 1000, DType::U16);
  const ConvertOptions opt{64, 2, 1ull << 30};
  const TilePlan p = planTiles(v, opt);
  const uint64_t brick = 68ull * 68 * 68 * 2;
  EXPECT_EQ(p.brick_bytes, brick);
  // A whole row of bricks is 70000 x 68 x 68 x 2 bytes (647 MB): one fits, two don't.
  EXPECT_EQ(p.tile_x, (70000 + 63) / 64);
  EXPECT_EQ(p.tile_y, 1);
  EXPECT_EQ(p.read_bytes, 70000ull * 68 * 68 * 2);
  EXPECT_LE(p.read_bytes + p.brick_bytes, opt.mem_bytes);
  EXPECT_GT(70000ull * (2 * 64 + 4) * 68 * 2 + brick, opt.mem_bytes);
  // With a tight budget the row is split: as many bricks as fit, exactly.
  const ConvertOptions tight{64, 2, 64ull << 20};
  const TilePlan q = planTiles(v, tight);
  EXPECT_EQ(q.tile_y, 1);
  EXPECT_LE(q.read_bytes + q.brick_bytes, tight.mem_bytes);
  EXPECT_GT((uint64_t(q.tile_x + 1) * 64 + 4) * 68 * 68 * 2 + brick, tight.mem_bytes);
}

TEST(Offsets64, FileRunsOfABoxAtTheFarCornerHaveExactOffsets) {
  const Index3 dims{70000, 70000, 1000};
  const Box3 box{{69990, 69997, 998}, {70000, 70000, 1000}};
  std::vector<std::array<uint64_t, 3>> runs;
  forEachRun(dims, box, [&](uint64_t index, uint64_t at, uint64_t n) { runs.push_back({index, at, n}); });
  ASSERT_EQ(runs.size(), 6u);  // 3 rows x 2 slices
  size_t k = 0;
  for (uint64_t z = 998; z < 1000; ++z)
    for (uint64_t y = 69997; y < 70000; ++y, ++k) {
      const u128 index = (u128(z) * 70000 + y) * 70000 + 69990;
      EXPECT_EQ(u128(runs[k][0]), index);
      EXPECT_EQ(runs[k][1], k * 10);
      EXPECT_EQ(runs[k][2], 10u);
      // As a byte offset of float64 samples after a 352-byte header: > 2^42.
      EXPECT_EQ(u128(352 + runs[k][0] * 8), u128(352) + index * 8);
    }
  EXPECT_EQ(runs.back()[0], 70000ull * 70000 * 1000 - 10);
  // A box spanning whole rows of a slab is one run of > 2^32 samples.
  runs.clear();
  forEachRun(dims, Box3{{0, 0, 500}, {70000, 70000, 502}},
             [&](uint64_t index, uint64_t at, uint64_t n) { runs.push_back({index, at, n}); });
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0][0], 500ull * 70000 * 70000);
  EXPECT_EQ(runs[0][2], 2ull * 70000 * 70000);
}

TEST(Offsets64, ManifestKeepsOffsetsBeyond2To32) {
  test::TempDir dir;
  Manifest m;
  m.info = test::makeInfo(70000, 70000, 1000, DType::U16);
  m.brick_size = 1024;
  m.ghost = 2;
  m.bricks = layoutBricks(m.info, m.brick_size, m.ghost);
  uint64_t offset = 0;
  for (auto& b : m.bricks) {
    b.offset = offset;
    b.hash = offset * 0x9E3779B97F4A7C15ull;
    b.has_range = true;
    b.vmin = 0, b.vmax = 1;
    offset += b.bytes;
  }
  {
    File f = File::createNew(dir.file("manifest.json"));
    writeManifest(m, f);
    f.close();
  }
  const Manifest r = readManifest(dir.file("manifest.json"), "bricks.bin", offset);
  ASSERT_EQ(r.bricks.size(), m.bricks.size());
  for (size_t i = 0; i < r.bricks.size(); ++i) {
    ASSERT_EQ(r.bricks[i].offset, m.bricks[i].offset) << i;
    ASSERT_EQ(r.bricks[i].hash, m.bricks[i].hash) << i;
  }
  EXPECT_GT(r.bricks.back().offset, uint64_t(1) << 42);
  // One byte short, and the last brick is named as past the end.
  EXPECT_THROW(readManifest(dir.file("manifest.json"), "bricks.bin", offset - 1), InputError);
}

// A stub volume: sample (x, y, z) = (x * 7 + y * 3 + z) mod 65536, recording every box asked for.
class PatternReader : public RegionReader {
 public:
  explicit PatternReader(const VolumeInfo& v) : v_(v) {}
  const VolumeInfo& info() const override { return v_; }
  void readBox(const Box3& box, std::byte* out) const override {
    boxes.push_back(box);
    auto* p = reinterpret_cast<uint16_t*>(out);
    for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
      for (int64_t y = box.lo[1]; y < box.hi[1]; ++y)
        for (int64_t x = box.lo[0]; x < box.hi[0]; ++x) *p++ = uint16_t(x * 7 + y * 3 + z);
  }
  std::string describe() const override { return "pattern"; }
  mutable std::vector<Box3> boxes;

 private:
  VolumeInfo v_;
};

TEST(Offsets64, ConvertsAnAxisLongerThan65536) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(70001, 3, 2, DType::U16);
  const PatternReader in(v);
  // A budget below one row of bricks: the x axis is cut into tiles.
  const ConvertOptions opt{4096, 2, 4 * 4100 * 3 * 2 * 2};
  const ConvertReport rep = convertToStore(in, dir.file("s"), opt);
  // The tiles cover [0, 70001) along x with ghosts between them and nothing else.
  int64_t covered_to = 0;
  for (const Box3& b : in.boxes) {
    EXPECT_LE(b.lo[0], covered_to);
    covered_to = std::max(covered_to, b.hi[0]);
    EXPECT_EQ(b.lo[1], 0);
    EXPECT_EQ(b.hi[2], 2);
  }
  EXPECT_EQ(covered_to, 70001);
  EXPECT_GT(in.boxes.size(), 1u);
  EXPECT_EQ(rep.bricks, (70001 + 4095) / 4096);
  const StoreSource s(dir.file("s"));
  std::vector<std::byte> got;
  const BrickInfo& last = s.brick(s.brickCount() - 1);
  EXPECT_EQ(last.core.lo[0], 17 * 4096);
  EXPECT_EQ(last.core.hi[0], 70001);
  s.readBrick(s.brickCount() - 1, got);
  const auto* p = reinterpret_cast<const uint16_t*>(got.data());
  size_t k = 0;
  for (int64_t z = last.data.lo[2]; z < last.data.hi[2]; ++z)
    for (int64_t y = last.data.lo[1]; y < last.data.hi[1]; ++y)
      for (int64_t x = last.data.lo[0]; x < last.data.hi[0]; ++x, ++k)
        ASSERT_EQ(p[k], uint16_t(x * 7 + y * 3 + z)) << x;
}

}  // namespace
}  // namespace clvr
