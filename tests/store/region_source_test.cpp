// RegionSource's tiles: bricks cut from tiles of brick rows equal the file's
// data boxes in any order and for any tile budget, and a pass in brick order
// reads each slice of a tile once instead of strided rows per brick; wide
// volumes are tiled along x too.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "io/open_volume.h"
#include "io/sample_reader.h"
#include "store/region_source.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

namespace clvr {
namespace {

struct Case {
  uint64_t tile_bytes;
  int64_t rows;  // expected brick rows per tile
};

TEST(RegionSourceTiles, BricksEqualTheDataBoxesForEveryTileBudgetAndOrder) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(97, 61, 45, DType::U16);
  const auto data = test::randomVolume(v, 11);
  test::writeRawFile(dir.file("v.raw"), data, v.dtype);
  RawFlags f;
  f.dims = "97,61,45";
  f.dtype = "uint16";
  // 16^3 bricks, ghost 2: a tile of r rows is (16r + 4) rows x 20 slices x 194 bytes.
  const uint64_t row_slab = 97 * 2 * 20;
  for (const Case c : {Case{0, 0}, Case{row_slab * 20, 1}, Case{row_slab * 36, 2}, Case{64ull << 20, 4}}) {
    const RegionSource src(openVolume(dir.file("v.raw"), f), 16, 2, c.tile_bytes);
    EXPECT_EQ(src.tileRows(), c.rows) << c.tile_bytes;
    std::vector<int64_t> order(size_t(src.brickCount()));
    for (size_t i = 0; i < order.size(); ++i) order[i] = int64_t(i);
    std::shuffle(order.begin(), order.end(), std::mt19937(3));
    std::vector<std::byte> got;
    for (const int64_t i : order) {
      src.readBrick(i, got);
      ASSERT_TRUE(got == test::extractBox(data, v, src.brick(i).data)) << "brick " << i << ", tile " << c.tile_bytes;
    }
  }
}

TEST(RegionSourceTiles, AWideVolumeIsTiledAlongXToo) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(20000, 20, 20, DType::U8);
  const auto data = test::randomVolume(v, 12);
  test::writeRawFile(dir.file("v.raw"), data, v.dtype);
  RawFlags f;
  f.dims = "20000,20,20";
  f.dtype = "uint8";
  const RegionSource src(openVolume(dir.file("v.raw"), f), 16, 2);
  EXPECT_EQ(src.tileColumns(), int64_t(kInPlaceMinRun / 16)) << "rows of 16 KiB, not the volume's 20000 bytes";
  std::vector<int64_t> order(size_t(src.brickCount()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = int64_t(i);
  std::shuffle(order.begin(), order.end(), std::mt19937(8));
  std::vector<std::byte> got;
  for (const int64_t i : order) {
    src.readBrick(i, got);
    ASSERT_TRUE(got == test::extractBox(data, v, src.brick(i).data)) << "brick " << i;
  }
}

TEST(RegionSourceTiles, ABrickOrderPassReadsEachTileOnce) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(96, 80, 72, DType::U8);
  test::writeRawFile(dir.file("v.raw"), test::randomVolume(v, 4), v.dtype);
  RawFlags f;
  f.dims = "96,80,72";
  f.dtype = "uint8";
  uint64_t read[2] = {0, 0};
  for (int tiles = 0; tiles < 2; ++tiles) {
    const RegionSource src(openVolume(dir.file("v.raw"), f), 32, 2, tiles ? kInPlaceTileBytes : 0);
    std::vector<std::byte> b;
    for (int64_t i = 0; i < src.brickCount(); ++i) src.readBrick(i, b);
    read[tiles] = src.reader().sampleReader()->bytesDecoded();
  }
  // Tiles: every slice of each z-row of bricks once, 2 ghost slices either side.
  EXPECT_EQ(read[1], uint64_t(96 * 80) * (34 + 36 + 10));
  EXPECT_GT(read[0], read[1]) << "brick by brick re-reads the ghosts between bricks in x and y";
}

}  // namespace
}  // namespace clvr
