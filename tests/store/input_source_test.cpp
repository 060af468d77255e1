// The render-time input policy: a compressed input is decompressed once
// (into memory when it fits, else into the store cache), the cached store is
// reused until the file changes, the cache evicts the least recently used
// store, and bad input leaves no cache entry.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "io/open_volume.h"
#include "io/slab_stream_reader.h"
#include "store/input_source.h"
#include "store/memory_source.h"
#include "store/store_cache.h"
#include "support/format_files.h"
#include "support/scoped_env.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

enum class Kind { GzipNrrd, NiftiGz, ZlibMha, RawNrrd };

// Writes `v` in `kind` and returns the path.
std::string writeInput(const test::TempDir& dir, const std::string& name, Kind kind, const test::FileVolume& v) {
  switch (kind) {
    case Kind::GzipNrrd: test::writeNrrd(dir.file(name + ".nrrd"), v, true, false); return dir.file(name + ".nrrd");
    case Kind::RawNrrd: test::writeNrrd(dir.file(name + ".nrrd"), v, false, false); return dir.file(name + ".nrrd");
    case Kind::NiftiGz: test::writeNifti(dir.file(name + ".nii.gz"), v, true, false); return dir.file(name + ".nii.gz");
    case Kind::ZlibMha:
      test::writeBinaryFile(dir.file(name + ".mha"), test::metaImageHeader(v, true, false, "LOCAL") +
                                                         test::gzipString(test::encodeSamples(v, false), true));
      return dir.file(name + ".mha");
  }
  return {};
}

// Every brick of `src` holds the samples of `v` (uint16: stored unchanged).
void expectHolds(const BrickSource& src, const test::FileVolume& v) {
  ASSERT_EQ(src.info().dims, v.dims);
  std::vector<std::byte> b;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    src.readBrick(i, b);
    const Box3& d = src.brick(i).data;
    size_t k = 0;
    for (int64_t z = d.lo[2]; z < d.hi[2]; ++z)
      for (int64_t y = d.lo[1]; y < d.hi[1]; ++y)
        for (int64_t x = d.lo[0]; x < d.hi[0]; ++x, ++k) {
          uint16_t got;
          std::memcpy(&got, b.data() + 2 * k, 2);
          ASSERT_EQ(double(got), test::sampleAt(v, (z * v.dims[1] + y) * v.dims[0] + x)) << "brick " << i;
        }
  }
}

// A temp dir holding the inputs and, in cache/, the store cache.
struct CacheDir {
  test::TempDir dir;
  test::ScopedEnv cache{"CLVR_CACHE_DIR", dir.file("cache").c_str()};
  test::ScopedEnv budget{"CLVR_STORE_CACHE", nullptr};
  std::string stores() const { return dir.file("cache/stores"); }
  /// The names in the store cache ("" when it is empty or absent).
  std::string held() const { return fs::exists(stores()) ? test::listDir(stores()) : ""; }
};

const test::FileVolume& volume() {
  static const test::FileVolume v = test::randomFileVolume({96, 80, 72}, FileType::U16, 7);
  return v;
}
const uint64_t kDecoded = 96 * 80 * 72 * 2;

class CompressedInput : public testing::TestWithParam<Kind> {};

TEST_P(CompressedInput, ThatFitsIsDecompressedOnceIntoMemory) {
  CacheDir c;
  const std::string in = writeInput(c.dir, "v", GetParam(), volume());
  const InputSource s = openInput(in, {}, 4 * kDecoded);
  EXPECT_EQ(s.mode, InputMode::Memory);
  EXPECT_EQ(s.memory_bytes, kDecoded);
  std::cout << "decompressed " << s.bytesDecoded() << " bytes for " << kDecoded << " decoded\n";
  EXPECT_GE(s.bytesDecoded(), kDecoded);
  EXPECT_LE(double(s.bytesDecoded()), 1.05 * double(kDecoded));
  ASSERT_EQ(s.levels.size(), 1u);
  expectHolds(*s.levels[0], volume());
  EXPECT_FALSE(fs::exists(c.stores())) << "nothing is cached for an input in memory";
}

TEST_P(CompressedInput, TooLargeForMemoryIsConvertedOnceIntoTheCacheAndReused) {
  CacheDir c;
  const std::string in = writeInput(c.dir, "v", GetParam(), volume());
  std::string store;
  {
    const InputSource s = openInput(in, {}, kDecoded);  // half of it is less than the volume
    EXPECT_EQ(s.mode, InputMode::CachedStore);
    EXPECT_FALSE(s.cache_hit);
    std::cout << "decompressed " << s.bytesDecoded() << " bytes for " << kDecoded << " decoded\n";
    EXPECT_GE(s.bytesDecoded(), kDecoded);
    EXPECT_LE(double(s.bytesDecoded()), 1.05 * double(kDecoded));
    ASSERT_GE(s.levels.size(), 2u) << "the cached store has its pyramid";
    expectHolds(*s.levels[0], volume());
    ASSERT_EQ(s.notes.size(), 1u);
    EXPECT_NE(s.notes[0].find("delete " + c.stores()), std::string::npos) << s.notes[0];
    store = s.cached_store;
  }
  const InputSource again = openInput(in, {}, kDecoded);
  EXPECT_EQ(again.mode, InputMode::CachedStore);
  EXPECT_TRUE(again.cache_hit);
  EXPECT_EQ(again.cached_store, store);
  EXPECT_EQ(again.bytesDecoded(), 0u) << "a reused store decompresses nothing";
  ASSERT_EQ(again.notes.size(), 1u);
  EXPECT_NE(again.notes[0].find("cached store " + store), std::string::npos) << again.notes[0];
  EXPECT_NE(again.notes[0].find("to clear the cache"), std::string::npos) << again.notes[0];
  EXPECT_EQ(StoreCache(storeCacheConfigFromEnv()).stores().size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(InputSource, CompressedInput, testing::Values(Kind::GzipNrrd, Kind::NiftiGz, Kind::ZlibMha),
                         [](const testing::TestParamInfo<Kind>& i) {
                           return std::string(i.param == Kind::GzipNrrd  ? "GzipNrrd"
                                              : i.param == Kind::NiftiGz ? "NiftiGz"
                                                                          : "ZlibMha");
                         });

TEST(InputSource, TouchingTheFileInvalidatesItsCachedStore) {
  CacheDir c;
  const std::string in = writeInput(c.dir, "v", Kind::GzipNrrd, volume());
  const std::string first = openInput(in, {}, kDecoded).cached_store;
  fs::last_write_time(in, fs::last_write_time(in) + std::chrono::seconds(1));
  const InputSource s = openInput(in, {}, kDecoded);
  EXPECT_EQ(s.mode, InputMode::CachedStore);
  EXPECT_FALSE(s.cache_hit) << "a changed modification time must not reuse the old store";
  EXPECT_NE(s.cached_store, first);
  EXPECT_GE(s.bytesDecoded(), kDecoded);
}

TEST(InputSource, AFullCacheEvictsTheLeastRecentlyUsedStore) {
  CacheDir c;
  const uint64_t one = expectedStoreBytes(openVolume(writeInput(c.dir, "a", Kind::GzipNrrd, volume()), {})->info(),
                                          ConvertOptions{});
  const std::string budget = std::to_string(one * 5 / 2);  // room for two stores, not three
  test::ScopedEnv limit("CLVR_STORE_CACHE", budget.c_str());
  const std::string a = c.dir.file("a.nrrd");
  const std::string b = writeInput(c.dir, "b", Kind::NiftiGz, volume());
  const std::string d = writeInput(c.dir, "d", Kind::ZlibMha, volume());
  const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(20)); };
  const std::string sa = openInput(a, {}, kDecoded).cached_store;
  pause();
  const std::string sb = openInput(b, {}, kDecoded).cached_store;
  pause();
  EXPECT_TRUE(openInput(a, {}, kDecoded).cache_hit);  // a is now more recent than b
  pause();
  const std::string sd = openInput(d, {}, kDecoded).cached_store;
  const auto left = StoreCache(storeCacheConfigFromEnv()).stores();
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0].path, sa);
  EXPECT_EQ(left[1].path, sd);
  EXPECT_FALSE(fs::exists(sb)) << "b was used least recently";
  uint64_t held = 0;
  for (const auto& s : left) held += s.bytes;
  EXPECT_LE(held, one * 5 / 2);
  EXPECT_LE(left[0].bytes, one) << "expectedStoreBytes bounds a store's real size";
  EXPECT_GE(double(left[0].bytes), 0.9 * double(one)) << "and is close to it";
}

TEST(InputSource, AStoreLargerThanTheWholeCacheIsReadInPlaceWithANote) {
  CacheDir c;
  test::ScopedEnv limit("CLVR_STORE_CACHE", "100K");
  const std::string in = writeInput(c.dir, "v", Kind::GzipNrrd, volume());
  const InputSource s = openInput(in, {}, kDecoded);
  EXPECT_EQ(s.mode, InputMode::InPlace);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_NE(s.notes[0].find("exceeds the store cache budget"), std::string::npos) << s.notes[0];
  EXPECT_EQ(c.held(), "");
  expectHolds(*s.levels[0], volume());
}

TEST(InputSource, ALargeUncompressedInputIsReadInPlaceAndNotCopied) {
  CacheDir c;
  const std::string in = writeInput(c.dir, "v", Kind::RawNrrd, volume());
  const InputSource s = openInput(in, {}, kDecoded);
  EXPECT_EQ(s.mode, InputMode::InPlace);
  EXPECT_TRUE(s.notes.empty());
  EXPECT_FALSE(fs::exists(c.stores()));
  expectHolds(*s.levels[0], volume());
  EXPECT_GE(s.bytesDecoded(), kDecoded) << "in place, the count grows as bricks are read";
}

TEST(InputSource, ATruncatedGzipInputIsAnErrorAndLeavesNoCacheEntry) {
  CacheDir c;
  const std::string in = writeInput(c.dir, "v", Kind::NiftiGz, volume());
  const std::string bytes = test::readBinaryFile(in);
  test::writeBinaryFile(in, bytes.substr(0, bytes.size() * 2 / 3));
  for (const uint64_t host_mem : {4 * kDecoded, kDecoded}) {  // memory, then the cache
    try {
      openInput(in, {}, host_mem);
      ADD_FAILURE() << "a truncated input opened";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("compressed data ends"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(c.held(), "") << "no store, no partial store";
}

TEST(InputSource, TheCacheKeyFollowsEveryFileAndTheFlags) {
  test::TempDir dir;
  test::writeTextFile(dir.file("a"), "12345");
  test::writeTextFile(dir.file("b"), "x");
  const std::string k = storeCacheKey({dir.file("a")}, "");
  EXPECT_EQ(storeCacheKey({dir.file("a")}, ""), k);
  EXPECT_EQ(storeCacheKey({dir.path() + "/./a"}, ""), k) << "the canonical path";
  EXPECT_NE(storeCacheKey({dir.file("a")}, "--dims 1,2,3"), k);
  EXPECT_NE(storeCacheKey({dir.file("a"), dir.file("b")}, ""), k);
  test::writeTextFile(dir.file("a"), "123456");
  EXPECT_NE(storeCacheKey({dir.file("a")}, ""), k) << "the size";
}

TEST(SlabStreamReader, ServesOverlappingSlabsFromOneForwardPass) {
  test::TempDir dir;
  const std::string in = writeInput(dir, "v", Kind::GzipNrrd, volume());
  const auto direct = openVolume(in, {});
  const auto streamed_src = openVolume(in, {});
  const SlabStreamReader stream(*streamed_src);
  // The divider's order: z-slabs of 16 with 2 ghosts, two tiles each, then one step back.
  std::vector<Box3> boxes;
  for (int64_t z = 0; z < 72; z += 16)
    for (int64_t y : {0, 40})
      boxes.push_back(Box3{{0, std::max<int64_t>(0, y - 2), std::max<int64_t>(0, z - 2)},
                           {96, std::min<int64_t>(80, y + 42), std::min<int64_t>(72, z + 18)}});
  boxes.push_back(Box3{{5, 6, 3}, {50, 60, 30}});
  for (const Box3& b : boxes) {
    std::vector<std::byte> want(uint64_t(b.count()) * 2), got(want.size());
    direct->readBox(b, want.data());
    stream.readBox(b, got.data());
    ASSERT_EQ(got, want);
  }
  const uint64_t decoded = stream.sampleReader()->bytesDecoded();
  EXPECT_LT(decoded, kDecoded + kDecoded / 2) << "the forward boxes decode once (the step back costs one restart)";
}

TEST(InputSource, DecodeVolumeReadsTheWholeVolumeInOrder) {
  test::TempDir dir;
  const std::string in = writeInput(dir, "v", Kind::ZlibMha, volume());
  const auto r = openVolume(in, {});
  const std::vector<std::byte> all = decodeVolume(*r, 96 * 80 * 2 * 5);  // slabs of 5 slices
  ASSERT_EQ(all.size(), kDecoded);
  EXPECT_EQ(std::memcmp(all.data(), volume().bytes.data(), all.size()), 0);
  EXPECT_EQ(r->sampleReader()->bytesDecoded(), kDecoded);
}

}  // namespace
}  // namespace clvr
