// Tests of the raw-file and in-memory brick sources.
#include <gtest/gtest.h>

#include "store/memory_source.h"
#include "io/raw_region_reader.h"
#include "store/region_source.h"
#include "support/expect_throw.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

using test::messageOf;

TEST(RegionSource, BricksOfARawFileAreItsDataBoxesWithoutRanges) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(33, 20, 17, DType::F32);
  const auto data = test::randomVolume(v, 6);
  test::writeRawFile(dir.file("v.raw"), data, v.dtype, 8, true);
  const RegionSource src(std::make_unique<RawRegionReader>(RawDesc{dir.file("v.raw"), v, 8, true}), 16, 2);
  EXPECT_EQ(src.brickGrid(), (Index3{3, 2, 2}));
  EXPECT_EQ(src.ghost(), 2);
  EXPECT_NE(src.describe().find("v.raw"), std::string::npos);
  std::vector<std::byte> got;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    EXPECT_FALSE(src.brick(i).has_range);
    src.readBrick(i, got);
    EXPECT_TRUE(got == test::extractBox(data, v, src.brick(i).data)) << i;
  }
}

TEST(RegionSource, RejectsAShortFileAndBadBrickParameters) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(10, 10, 10, DType::U8);
  test::writeRawFile(dir.file("v.raw"), std::vector<std::byte>(999), v.dtype);
  EXPECT_NE(messageOf<InputError>([&] { RegionSource(std::make_unique<RawRegionReader>(RawDesc{dir.file("v.raw"), v})); }).find("needs 1000"),
            std::string::npos);
  test::writeRawFile(dir.file("v.raw"), std::vector<std::byte>(1000), v.dtype);
  EXPECT_NE(messageOf<InputError>([&] { RegionSource(std::make_unique<RawRegionReader>(RawDesc{dir.file("v.raw"), v}), 8, 9); }).find("ghost width 9"),
            std::string::npos);
}

TEST(MemorySource, BricksCarryTheirDataBoxAndValueRange) {
  const VolumeInfo v = test::makeInfo(21, 18, 9, DType::I16);
  const auto data = test::randomVolume(v, 13);
  const MemorySource src(data, v, 8, 1);
  EXPECT_EQ(src.brickCount(), 3 * 3 * 2);
  std::vector<std::byte> got;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    const BrickInfo& b = src.brick(i);
    src.readBrick(i, got);
    EXPECT_TRUE(got == test::extractBox(data, v, b.data)) << i;
    float lo, hi;
    test::referenceRange(data, v, b.data, lo, hi);
    EXPECT_TRUE(b.has_range);
    EXPECT_EQ(b.vmin, lo);
    EXPECT_EQ(b.vmax, hi);
  }
  // The same samples serve as a RegionReader.
  std::vector<std::byte> all(v.bytes());
  src.reader().readBox(Box3{{0, 0, 0}, v.dims}, all.data());
  EXPECT_TRUE(all == data);
}

TEST(MemorySource, RejectsAWrongBufferSizeOrBrickSize) {
  const VolumeInfo v = test::makeInfo(4, 4, 4, DType::U16);
  EXPECT_NE(messageOf<InputError>([&] { MemorySource(std::vector<std::byte>(64), v); }).find("needs 128"),
            std::string::npos);
  EXPECT_NE(messageOf<InputError>([&] { MemorySource(std::vector<std::byte>(128), v, 0, 0); }).find("brick size 0"),
            std::string::npos);
}

}  // namespace
}  // namespace clvr
