// verifyStore passes a clean store and finds a flipped byte in any brick of
// any level, naming the brick, and reports a damaged manifest or a short
// bricks.bin as store problems instead of throwing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/memory_region_reader.h"
#include "store/pyramid.h"
#include "store/store_source.h"
#include "store/store_verify.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

/// A 70x50x40 uint16 store in 16^3 bricks with its pyramid.
std::string makeStore(const test::TempDir& dir) {
  const VolumeInfo v = test::makeInfo(70, 50, 40, DType::U16);
  const std::vector<std::byte> data = test::randomVolume(v, 7);
  const MemoryRegionReader reader(data, v);
  ConvertOptions opt;
  opt.brick_size = 16;
  const std::string out = dir.file("v.clvr");
  convertToStore(reader, out, opt);
  buildPyramid(out, 0, opt);
  return out;
}

void flipByte(const std::string& path, uint64_t at) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(std::streamoff(at));
  char c = 0;
  f.read(&c, 1);
  c = char(c ^ 0x5a);
  f.seekp(std::streamoff(at));
  f.write(&c, 1);
}

TEST(StoreVerify, PassesACleanStoreAndCountsEveryBrickOfEveryLevel) {
  test::TempDir dir;
  const std::string store = makeStore(dir);
  const VerifyReport r = verifyStore(store);
  EXPECT_TRUE(r.ok());
  int64_t bricks = 0;
  uint64_t bytes = 0;
  for (const auto& l : openPyramid(store)) {
    bricks += l->brickCount();
    for (int64_t i = 0; i < l->brickCount(); ++i) bytes += l->brick(i).bytes;
  }
  EXPECT_GT(r.levels, 1);
  EXPECT_EQ(r.bricks, bricks);
  EXPECT_EQ(r.bytes, bytes);
}

TEST(StoreVerify, FindsAFlippedByteInAnyBrickAndNamesIt) {
  test::TempDir dir;
  const std::string store = makeStore(dir);
  const StoreSource s(store);
  // The first, a middle and the last brick, at a byte inside each.
  for (const int64_t index : {int64_t(0), s.brickCount() / 2, s.brickCount() - 1}) {
    const BrickInfo& b = s.brick(index);
    const uint64_t at = b.offset + b.bytes / 3;
    flipByte(store + "/bricks.bin", at);
    const VerifyReport r = verifyStore(store);
    ASSERT_EQ(r.bad.size(), 1u) << "brick " << index;
    EXPECT_EQ(r.bad[0].level, 0);
    EXPECT_EQ(r.bad[0].index, index);
    flipByte(store + "/bricks.bin", at);  // restore
    EXPECT_TRUE(verifyStore(store).ok());
  }
  // A brick of a pyramid level.
  flipByte(store + "/lod1/bricks.bin", 5);
  const VerifyReport r = verifyStore(store);
  ASSERT_EQ(r.bad.size(), 1u);
  EXPECT_EQ(r.bad[0].level, 1);
  EXPECT_EQ(r.bad[0].index, 0);
}

TEST(StoreVerify, ReportsATruncatedBricksFileAndABadManifestAsProblems) {
  test::TempDir dir;
  const std::string store = makeStore(dir);
  fs::resize_file(store + "/bricks.bin", fs::file_size(store + "/bricks.bin") - 10);
  VerifyReport r = verifyStore(store);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].find("level 0"), std::string::npos) << r.problems[0];
  test::writeTextFile(store + "/lod1/manifest.json", "{\"format\":\"clvr-store\"");
  r = verifyStore(store);
  EXPECT_EQ(r.problems.size(), 2u);
  EXPECT_THROW(verifyStore(dir.file("missing")), InputError);
}

}  // namespace
}  // namespace clvr
