// Tests of opening stores: every kind of damaged or foreign store is refused
// with a message naming the store and what is wrong.
#include "store/store_source.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <cstring>
#include <fstream>

#include "io/memory_region_reader.h"
#include "store/volume_divider.h"
#include "support/expect_throw.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;
using test::messageOf;
using test::TempDir;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A small store of 4x3x2 bricks in `dir`/s, and the volume it holds.
class StoreSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    data = test::randomVolume(v, 21);
    convertToStore(MemoryRegionReader(data, v), store, ConvertOptions{16, 2, 1u << 20});
  }
  // Replaces the first `from` in the manifest with `to`.
  void editManifest(const std::string& from, const std::string& to) {
    std::string text = readFile(store + "/manifest.json");
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::writeTextFile(store + "/manifest.json", text);
  }
  std::string openError() {
    return messageOf<InputError>([&] { StoreSource s(store); });
  }

  TempDir dir;
  const VolumeInfo v = test::makeInfo(50, 40, 30, DType::U16);
  std::vector<std::byte> data;
  const std::string store = dir.file("s");
};

TEST_F(StoreSourceTest, ReadsEveryBrickWithItsGhosts) {
  const StoreSource s(store);
  EXPECT_EQ(s.brickCount(), 4 * 3 * 2);
  EXPECT_EQ(s.describe(), "store '" + store + "'");
  std::vector<std::byte> got;
  for (int64_t i = 0; i < s.brickCount(); ++i) {
    s.readBrick(i, got);
    EXPECT_TRUE(got == test::extractBox(data, v, s.brick(i).data)) << i;
    EXPECT_NE(s.brick(i).hash, 0u);
  }
}

TEST_F(StoreSourceTest, RejectsACorruptedBrickNamingIt) {
  const StoreSource s(store);
  {
    std::fstream f(store + "/bricks.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(s.brick(5).offset + 77));
    f.put('\x5a');
  }
  std::vector<std::byte> got;
  EXPECT_NO_THROW(s.readBrick(4, got));
  const std::string msg = messageOf<InputError>([&] { s.readBrick(5, got); });
  EXPECT_NE(msg.find(store + "/bricks.bin: brick 5 is corrupt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("reconvert"), std::string::npos) << msg;
}

// The ranges of every brick, computed from its samples.
MacroRanges computedCells(const BrickSource& s, int64_t i) {
  std::vector<std::byte> bytes;
  s.readBrick(i, bytes);
  return macroRanges(bytes.data(), s.brick(i).data, s.brick(i).core, s.info().dtype);
}

void expectSameRanges(const MacroRanges& got, const MacroRanges& expect, int64_t brick) {
  EXPECT_EQ(got.cells, expect.cells) << brick;
  EXPECT_EQ(got.lo, expect.lo) << brick;  // bit for bit: floats compared exactly
  EXPECT_EQ(got.hi, expect.hi) << brick;
}

TEST_F(StoreSourceTest, StoresEveryBricksCellRangesAsComputedFromItsSamples) {
  const StoreSource s(store);
  EXPECT_EQ(s.manifest().version, kStoreVersion);
  EXPECT_TRUE(s.storesCellRanges());
  for (int64_t i = 0; i < s.brickCount(); ++i) expectSameRanges(s.cellRanges(i), computedCells(s, i), i);
}

TEST(StoreSourceCells, ReadsEveryRecordAlikeInAnyOrderAcrossItsChunks) {
  // 1000 bricks of 16^3: 72 KB of records, more than one chunk of
  // kCellChunkBytes, with a record across the chunk's end.
  TempDir dir;
  const VolumeInfo v = test::makeInfo(160, 160, 160, DType::U8);
  convertToStore(MemoryRegionReader(test::randomVolume(v, 9), v), dir.file("s"), ConvertOptions{16, 1, 8u << 20});
  const StoreSource in_order(dir.file("s"));
  ASSERT_EQ(in_order.brickCount(), 1000);
  ASSERT_GT(cellRecordBytes(in_order.brick(0).core) * 1000, kCellChunkBytes);
  ASSERT_NE(kCellChunkBytes % cellRecordBytes(in_order.brick(0).core), 0u);
  std::vector<MacroRanges> expect;
  for (int64_t i = 0; i < in_order.brickCount(); ++i) expect.push_back(in_order.cellRanges(i));
  for (int64_t i = 0; i < in_order.brickCount(); i += 97) expectSameRanges(expect[size_t(i)], computedCells(in_order, i), i);
  const StoreSource backwards(dir.file("s"));
  for (int64_t i = backwards.brickCount(); i-- > 0;) expectSameRanges(backwards.cellRanges(i), expect[size_t(i)], i);
  const StoreSource strided(dir.file("s"));
  for (int64_t k = 0; k < strided.brickCount(); ++k) {
    const int64_t i = (k * 379) % strided.brickCount();  // 379 is prime to 1000: every brick once
    expectSameRanges(strided.cellRanges(i), expect[size_t(i)], i);
  }
}

TEST(StoreSourceCells, FloatCellRangesSkipNaNAndKeepInfinities) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(40, 24, 20, DType::F32);
  std::vector<std::byte> data = test::randomVolume(v, 5);
  std::vector<float> f(size_t(v.dims[0] * v.dims[1] * v.dims[2]));
  std::memcpy(f.data(), data.data(), data.size());
  for (size_t i = 0; i < f.size(); i += 37) f[i] = i % 3 == 0 ? NAN : (i % 3 == 1 ? INFINITY : -INFINITY);
  // Cell 0 reads samples [0, 8] per axis: all NaN, it has no value.
  for (size_t z = 0; z <= 8; ++z)
    for (size_t y = 0; y <= 8; ++y)
      for (size_t x = 0; x <= 8; ++x) f[(z * 24 + y) * 40 + x] = NAN;
  std::memcpy(data.data(), f.data(), data.size());
  convertToStore(MemoryRegionReader(data, v), dir.file("s"), ConvertOptions{16, 2, 1u << 20});
  const StoreSource s(dir.file("s"));
  bool empty_cell = false, inf_cell = false;
  for (int64_t i = 0; i < s.brickCount(); ++i) {
    const MacroRanges r = s.cellRanges(i);
    expectSameRanges(r, computedCells(s, i), i);
    for (size_t c = 0; c < r.lo.size(); ++c) {
      empty_cell = empty_cell || r.lo[c] > r.hi[c];
      inf_cell = inf_cell || std::isinf(r.lo[c]) || std::isinf(r.hi[c]);
      EXPECT_FALSE(std::isnan(r.lo[c]) || std::isnan(r.hi[c]));
    }
  }
  EXPECT_TRUE(empty_cell);
  EXPECT_TRUE(inf_cell);
}

TEST_F(StoreSourceTest, AVersion1StoreOpensAndComputesItsCellRanges) {
  TempDir old_dir;
  ConvertOptions opt{16, 2, 1u << 20};
  opt.store_version = 1;
  convertToStore(MemoryRegionReader(data, v), old_dir.file("old"), opt);
  EXPECT_EQ(test::listDir(old_dir.file("old")), "bricks.bin manifest.json");
  EXPECT_NE(readFile(old_dir.file("old") + "/manifest.json").find("\"version\":1,"), std::string::npos);
  const StoreSource old(old_dir.file("old"));
  const StoreSource now(store);
  EXPECT_EQ(old.manifest().version, 1);
  EXPECT_FALSE(old.storesCellRanges());
  for (int64_t i = 0; i < old.brickCount(); ++i) {
    expectSameRanges(old.cellRanges(i), now.cellRanges(i), i);
    expectSameRanges(old.cellRanges(i), now.cellRanges(i), i);  // the kept copy too
  }
}

TEST_F(StoreSourceTest, RejectsACorruptedCellRecordNamingItsBrick) {
  const StoreSource s(store);
  {
    std::fstream f(store + "/macro.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(cellRecordBytes(s.brick(0).core) * 3 + 5));  // inside brick 3's record
    f.put('\x5a');
  }
  EXPECT_NO_THROW(s.cellRanges(2));
  const std::string msg = messageOf<CorruptDataError>([&] { s.cellRanges(3); });
  EXPECT_NE(msg.find(store + "/macro.bin: brick 3's cell ranges is corrupt"), std::string::npos) << msg;
}

TEST_F(StoreSourceTest, RejectsATruncatedOrMissingMacroFile) {
  fs::resize_file(store + "/macro.bin", fs::file_size(store + "/macro.bin") - 1);
  std::string msg = openError();
  EXPECT_NE(msg.find(store + "/macro.bin: file is"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  fs::remove(store + "/macro.bin");
  msg = openError();
  EXPECT_NE(msg.find("no macro.bin"), std::string::npos) << msg;
}

TEST_F(StoreSourceTest, RejectsManifestVersion3) {
  editManifest("\"version\":2", "\"version\":3");
  const std::string msg = openError();
  EXPECT_NE(msg.find("manifest.json: unsupported store version 3 (this clvr reads versions 1 to 2)"),
            std::string::npos)
      << msg;
}

TEST_F(StoreSourceTest, RejectsATruncatedBricksFile) {
  fs::resize_file(store + "/bricks.bin", fs::file_size(store + "/bricks.bin") - 1);
  const std::string msg = openError();
  EXPECT_NE(msg.find(store + "/bricks.bin: file is"), std::string::npos) << msg;
  EXPECT_NE(msg.find("brick 23 needs"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST_F(StoreSourceTest, RejectsAMissingBricksFileOrManifest) {
  fs::remove(store + "/bricks.bin");
  EXPECT_NE(openError().find("bricks.bin: cannot open"), std::string::npos);
  fs::remove(store + "/manifest.json");
  EXPECT_NE(openError().find("not a clvr store (no manifest.json"), std::string::npos);
  EXPECT_NE(messageOf<InputError>([&] { StoreSource s(dir.file("none")); }).find("not a clvr store"),
            std::string::npos);
}

TEST_F(StoreSourceTest, RejectsAnotherFormatName) {
  editManifest("\"clvr-store\"", "\"zarr\"");
  EXPECT_NE(openError().find("format is \"zarr\" (expected \"clvr-store\")"), std::string::npos);
}

TEST_F(StoreSourceTest, RejectsMalformedManifestJson) {
  const std::string manifest = readFile(store + "/manifest.json");
  editManifest("\"bricks\":[", "\"bricks\":[,");
  const std::string msg = openError();
  EXPECT_NE(msg.find("manifest.json: malformed JSON"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 1, column"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  test::writeTextFile(store + "/manifest.json", manifest);
  editManifest("{\"core\":[16,0,0", "7,{\"core\":[16,0,0");
  EXPECT_NE(openError().find("manifest.json: brick 1 is 7 (expected an object)"), std::string::npos) << openError();
}

TEST_F(StoreSourceTest, RejectsAGridThatIsNotValid) {
  editManifest("\"dims\":[50,40,30]", "\"dims\":[50,0,30]");
  EXPECT_NE(openError().find("dims.y = 0"), std::string::npos);
}

TEST_F(StoreSourceTest, RejectsBricksThatDisagreeWithTheLayout) {
  editManifest("\"brick_size\":16", "\"brick_size\":32");
  EXPECT_NE(openError().find("has 24 bricks (expected 4 for brick size 32"), std::string::npos);
}

TEST_F(StoreSourceTest, RejectsABrickCoreThatDisagreesWithTheLayout) {
  editManifest("{\"core\":[16,0,0,32,16,16]", "{\"core\":[16,0,0,33,16,16]");
  const std::string msg = openError();
  EXPECT_NE(msg.find("brick 1: core is [16,0,0,33,16,16] (expected [16,0,0,32,16,16]"), std::string::npos) << msg;
}

TEST_F(StoreSourceTest, RejectsABadSizeRangeOrHash) {
  const std::string manifest = readFile(store + "/manifest.json");
  editManifest("\"bytes\":11664", "\"bytes\":11665");
  EXPECT_NE(openError().find("brick 0: bytes is 11665 (expected 11664"), std::string::npos) << openError();
  test::writeTextFile(store + "/manifest.json", manifest);
  editManifest("\"hash\":\"", "\"hash\":\"x");
  EXPECT_NE(openError().find("brick 0: hash is"), std::string::npos);
  test::writeTextFile(store + "/manifest.json", manifest);
  editManifest("\"range\":[", "\"range\":[\"low\",");
  EXPECT_NE(openError().find("brick 0: range is"), std::string::npos);
}

TEST(IsStore, TellsStoreDirectoriesFromFiles) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(4, 4, 4, DType::U8);
  convertToStore(MemoryRegionReader(test::randomVolume(v, 1), v), dir.file("s"), ConvertOptions{});
  EXPECT_TRUE(isStore(dir.file("s")));
  EXPECT_FALSE(isStore(dir.file("s/bricks.bin")));
  EXPECT_FALSE(isStore(dir.path()));
  EXPECT_FALSE(isStore(dir.file("missing")));
}

}  // namespace
}  // namespace clvr
