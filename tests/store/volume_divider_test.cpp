// Tests of the volume divider: stores equal their input brick by brick, for
// every dtype and tiling, within the memory budget, created atomically.
#include "store/volume_divider.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/memory_region_reader.h"
#include "io/raw_region_reader.h"
#include "store/manifest.h"
#include "store/store_source.h"
#include "support/expect_throw.h"
#include "support/sanitizers.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {

// Names the dtype in test output instead of "1-byte object <01>" (found by ADL).
static void PrintTo(DType t, std::ostream* os) { *os << dtypeName(t); }

namespace {

namespace fs = std::filesystem;
using test::messageOf;
using test::TempDir;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Checks every brick of the store at `dir` against `data` over `v`.
void expectStoreEqualsVolume(const std::string& dir, const std::vector<std::byte>& data, const VolumeInfo& v,
                             int64_t brick_size, int ghost) {
  const StoreSource store(dir);
  EXPECT_EQ(store.info().dims, v.dims);
  EXPECT_EQ(store.info().dtype, v.dtype);
  EXPECT_EQ(store.info().spacing, v.spacing);
  EXPECT_EQ(store.info().origin, v.origin);
  EXPECT_EQ(store.brickSize(), brick_size);
  EXPECT_EQ(store.ghost(), ghost);
  const auto layout = layoutBricks(v, brick_size, ghost);
  ASSERT_EQ(store.brickCount(), int64_t(layout.size()));
  std::vector<std::byte> got;
  for (int64_t i = 0; i < store.brickCount(); ++i) {
    const BrickInfo& b = store.brick(i);
    ASSERT_EQ(b.core, layout[size_t(i)].core) << i;
    ASSERT_EQ(b.data, layout[size_t(i)].data) << i;
    store.readBrick(i, got);
    ASSERT_TRUE(got == test::extractBox(data, v, b.data)) << "brick " << i;
    float lo, hi;
    test::referenceRange(data, v, b.data, lo, hi);
    ASSERT_TRUE(b.has_range) << i;
    EXPECT_EQ(b.vmin, lo) << i;
    EXPECT_EQ(b.vmax, hi) << i;
  }
}

class VolumeDividerByType : public ::testing::TestWithParam<std::tuple<DType, int64_t>> {};

TEST_P(VolumeDividerByType, StoreBricksEqualTheInputWithGhosts) {
  const auto [t, brick] = GetParam();
  TempDir dir;
  VolumeInfo v = test::makeInfo(97, 61, 43, t);  // no axis a multiple of the brick size
  v.spacing = {0.5, 0.75, 1.25};
  v.origin = {-3, 0.1, 7};
  const auto data = test::randomVolume(v, uint64_t(brick) * 10 + uint64_t(t));
  const MemoryRegionReader in(data, v);
  const ConvertOptions opt{brick, 2, 256ull << 20};
  const ConvertReport r = convertToStore(in, dir.file("out"), opt);
  const int64_t expected_bricks = ((97 + brick - 1) / brick) * ((61 + brick - 1) / brick) * ((43 + brick - 1) / brick);
  EXPECT_EQ(r.bricks, expected_bricks);
  EXPECT_EQ(r.bytes_written, fs::file_size(dir.file("out/bricks.bin")) + fs::file_size(dir.file("out/macro.bin")) +
                                 fs::file_size(dir.file("out/manifest.json")) +
                                 fs::file_size(dir.file("out/histogram.json")));
  EXPECT_GE(r.bytes_read, v.bytes());
  EXPECT_EQ(test::listDir(dir.path()), "out");  // no temporary left
  EXPECT_EQ(test::listDir(dir.file("out")), "bricks.bin histogram.json macro.bin manifest.json");
  expectStoreEqualsVolume(dir.file("out"), data, v, brick, 2);
}

INSTANTIATE_TEST_SUITE_P(VolumeDivider, VolumeDividerByType,
                         ::testing::Combine(::testing::Values(DType::U8, DType::U16, DType::I16, DType::F32),
                                            ::testing::Values(int64_t(16), int64_t(32))),
                         [](const auto& p) {
                           return std::string(dtypeName(std::get<0>(p.param))) + "_brick" +
                                  std::to_string(std::get<1>(p.param));
                         });

TEST(VolumeDivider, PlansWholeRowsWhenTheyFitElsePartRows) {
  const VolumeInfo v = test::makeInfo(97, 61, 43, DType::U16);
  ConvertOptions opt{16, 2, 0};
  const uint64_t brick = 20 * 20 * 20 * 2;
  EXPECT_EQ(minConvertMemory(v, opt), 2 * brick);
  opt.mem_bytes = 2 * brick;
  TilePlan p = planTiles(v, opt);
  EXPECT_EQ(p.tile_x, 1);
  EXPECT_EQ(p.tile_y, 1);
  EXPECT_EQ(p.brick_bytes, brick);
  opt.mem_bytes = brick + 52 * 20 * 20 * 2;  // tiles of 3 bricks: 3*16 + 4 samples wide
  p = planTiles(v, opt);
  EXPECT_EQ(p.tile_x, 3);
  EXPECT_EQ(p.tile_y, 1);
  opt.mem_bytes = brick + 97 * 52 * 20 * 2;  // whole rows, three at a time
  p = planTiles(v, opt);
  EXPECT_EQ(p.tile_x, 7);
  EXPECT_EQ(p.tile_y, 3);
  EXPECT_LE(p.read_bytes + p.brick_bytes, opt.mem_bytes);
  opt.mem_bytes = 1ull << 30;
  p = planTiles(v, opt);
  EXPECT_EQ(p.tile_y, 4);  // a whole slab
}

TEST(VolumeDivider, TilingDoesNotChangeTheStore) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(97, 61, 43, DType::U16);
  const auto data = test::randomVolume(v, 5);
  const MemoryRegionReader in(data, v);
  ConvertOptions opt{16, 2, 0};
  const uint64_t budgets[] = {minConvertMemory(v, opt), 20 * 20 * 20 * 2 + 52 * 20 * 20 * 2, 1ull << 30};
  std::string bricks0, manifest0;
  for (size_t i = 0; i < 3; ++i) {
    opt.mem_bytes = budgets[i];
    const std::string out = dir.file("s" + std::to_string(i));
    const ConvertReport r = convertToStore(in, out, opt);
    if (i == 0) {
      EXPECT_EQ(r.plan.tile_x * r.plan.tile_y, 1);
      bricks0 = readFile(out + "/bricks.bin");
      manifest0 = readFile(out + "/manifest.json");
      expectStoreEqualsVolume(out, data, v, 16, 2);
    } else {
      EXPECT_EQ(readFile(out + "/bricks.bin"), bricks0) << budgets[i];
      EXPECT_EQ(readFile(out + "/manifest.json"), manifest0) << budgets[i];
    }
  }
}

TEST(VolumeDivider, ConvertsABigEndianRawFileLikeItsMemoryCopyAndLeavesTheInputAlone) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(45, 38, 21, DType::I16);
  const auto data = test::randomVolume(v, 8);
  test::writeRawFile(dir.file("in.raw"), data, v.dtype, 64, /*big_endian=*/true);
  const std::string before = readFile(dir.file("in.raw"));
  const auto mtime = fs::last_write_time(dir.file("in.raw"));
  const ConvertOptions opt{16, 1, 1ull << 20};
  convertToStore(RawRegionReader(RawDesc{dir.file("in.raw"), v, 64, true}), dir.file("raw.store"), opt);
  convertToStore(MemoryRegionReader(data, v), dir.file("mem.store"), opt);
  EXPECT_EQ(readFile(dir.file("raw.store/bricks.bin")), readFile(dir.file("mem.store/bricks.bin")));
  EXPECT_EQ(readFile(dir.file("in.raw")), before);
  EXPECT_EQ(fs::last_write_time(dir.file("in.raw")), mtime);
  expectStoreEqualsVolume(dir.file("raw.store"), data, v, 16, 1);
}

TEST(VolumeDivider, RangesIgnoreNaNAndKeepInfinities) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(20, 20, 20, DType::F32);
  auto data = test::randomVolume(v, 4);
  const auto set = [&](int64_t x, int64_t y, int64_t z, float f) {
    std::memcpy(&data[size_t(((z * 20 + y) * 20 + x) * 4)], &f, 4);
  };
  // Brick 0's whole data box [0, 11)^3 is NaN; its neighbours see NaN ghosts.
  for (int64_t z = 0; z < 11; ++z)
    for (int64_t y = 0; y < 11; ++y)
      for (int64_t x = 0; x < 11; ++x) set(x, y, z, std::numeric_limits<float>::quiet_NaN());
  set(15, 15, 15, std::numeric_limits<float>::infinity());
  set(16, 15, 15, -std::numeric_limits<float>::infinity());
  convertToStore(MemoryRegionReader(data, v), dir.file("out"), ConvertOptions{10, 1, 1ull << 20});
  const StoreSource store(dir.file("out"));
  EXPECT_FALSE(store.brick(0).has_range);
  EXPECT_NE(readFile(dir.file("out/manifest.json")).find("\"range\":null"), std::string::npos);
  for (int64_t i = 1; i < 7; ++i) {
    float lo, hi;
    test::referenceRange(data, v, store.brick(i).data, lo, hi);
    ASSERT_TRUE(store.brick(i).has_range) << i;
    EXPECT_EQ(store.brick(i).vmin, lo) << i;
    EXPECT_EQ(store.brick(i).vmax, hi) << i;
  }
  EXPECT_EQ(store.brick(7).vmin, -std::numeric_limits<float>::infinity());
  EXPECT_EQ(store.brick(7).vmax, std::numeric_limits<float>::infinity());
  std::vector<std::byte> got;
  store.readBrick(0, got);  // NaN bytes survive bit for bit (the hash checks them)
  EXPECT_TRUE(got == test::extractBox(data, v, store.brick(0).data));
}

TEST(VolumeDivider, RefusesAnOutputThatExists) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(8, 8, 8, DType::U8);
  fs::create_directory(dir.file("out"));
  const std::string msg = messageOf<InputError>(
      [&] { convertToStore(MemoryRegionReader(test::randomVolume(v, 1), v), dir.file("out/"), ConvertOptions{}); });
  EXPECT_NE(msg.find(dir.file("out") + ": exists; remove it or choose another name"), std::string::npos) << msg;
  EXPECT_EQ(test::listDir(dir.path()), "out");
  EXPECT_EQ(test::listDir(dir.file("out")), "");
}

TEST(VolumeDivider, RejectsABudgetBelowTwoBricksNamingTheMinimum) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(100, 100, 100, DType::U16);
  const ConvertOptions opt{64, 2, 1u << 20};
  const std::string msg = messageOf<BudgetError>(
      [&] { convertToStore(MemoryRegionReader(std::vector<std::byte>(v.bytes()), v), dir.file("out"), opt); });
  EXPECT_NE(msg.find("below the minimum of " + std::to_string(2 * 68 * 68 * 68 * 2) + " bytes"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("68x68x68 uint16"), std::string::npos) << msg;
  EXPECT_EQ(test::listDir(dir.path()), "");
}

TEST(VolumeDivider, RejectsBadBrickParameters) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(8, 8, 8, DType::U8);
  const MemoryRegionReader in(std::vector<std::byte>(v.bytes()), v);
  EXPECT_NE(messageOf<InputError>([&] { convertToStore(in, dir.file("a"), ConvertOptions{0, 2}); })
                .find("brick size 0"),
            std::string::npos);
  EXPECT_NE(messageOf<InputError>([&] { convertToStore(in, dir.file("a"), ConvertOptions{8, -1}); })
                .find("ghost width -1"),
            std::string::npos);
  EXPECT_EQ(test::listDir(dir.path()), "");
}

// A reader that fails part-way through, like a disk error or a truncated file.
class FailingReader : public RegionReader {
 public:
  FailingReader(const RegionReader& in, int fail_at) : in_(in), fail_at_(fail_at) {}
  const VolumeInfo& info() const override { return in_.info(); }
  void readBox(const Box3& box, std::byte* out) const override {
    if (++calls_ == fail_at_) throw InputError("in.raw: read failed");
    in_.readBox(box, out);
  }
  std::string describe() const override { return "failing reader"; }

 private:
  const RegionReader& in_;
  int fail_at_;
  mutable int calls_ = 0;
};

TEST(VolumeDivider, LeavesNothingBehindWhenTheInputFails) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(40, 40, 40, DType::U8);
  const MemoryRegionReader in(test::randomVolume(v, 3), v);
  const ConvertOptions opt{8, 2, 2 * 12 * 12 * 12};  // one brick per tile: 125 reads
  EXPECT_NE(messageOf<InputError>([&] { convertToStore(FailingReader(in, 60), dir.file("out"), opt); })
                .find("read failed"),
            std::string::npos);
  EXPECT_EQ(test::listDir(dir.path()), "");
  // A missing parent folder is reported too, with nothing created.
  EXPECT_NE(messageOf<InputError>([&] { convertToStore(in, dir.file("no/such/out"), opt); })
                .find("cannot create the output directory"),
            std::string::npos);
  EXPECT_EQ(test::listDir(dir.path()), "");
}

uint64_t maxRssOfChildBytes(const rusage& ru) { return uint64_t(ru.ru_maxrss) * 1024; }  // Linux: KiB

TEST(VolumeDivider, PeakMemoryStaysWithinTheBudgetPlusASmallConstant) {
  if (test::underAddressSanitizer()) GTEST_SKIP() << "ASan's shadow memory makes peak RSS meaningless";
  TempDir dir;
  const VolumeInfo v = test::makeInfo(512, 512, 384, DType::U16);  // 192 MiB
  const uint64_t mem = 16ull << 20;
  const uint64_t bound = mem + (48ull << 20);
  ASSERT_GT(v.bytes(), bound) << "the input must not fit in the bound, or the test proves nothing";
  const auto pattern = [](int64_t x, int64_t y, int64_t z) { return uint16_t(x * 3 + y * 5 + z * 7); };
  {
    // Written one slice at a time so the parent (whose pages the child shares) stays small.
    std::ofstream out(dir.file("big.raw"), std::ios::binary);
    std::vector<uint16_t> slice(512 * 512);
    for (int64_t z = 0; z < 384; ++z) {
      for (int64_t y = 0; y < 512; ++y)
        for (int64_t x = 0; x < 512; ++x) slice[size_t(y * 512 + x)] = pattern(x, y, z);
      out.write(reinterpret_cast<const char*>(slice.data()), std::streamsize(slice.size() * 2));
    }
    ASSERT_TRUE(out.good());
  }
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int rc = 1;
    try {
      convertToStore(RawRegionReader(RawDesc{dir.file("big.raw"), v}), dir.file("big.store"),
                     ConvertOptions{64, 2, mem});
      rc = 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
    }
    ::_exit(rc);  // skip the parent's atexit handlers and gtest's teardown
  }
  int status = 0;
  rusage ru{};
  ASSERT_EQ(::wait4(pid, &status, 0, &ru), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const uint64_t rss = maxRssOfChildBytes(ru);
  std::printf("convert of %.0f MiB with a %.0f MiB budget: peak RSS %.1f MiB (bound %.0f MiB)\n",
              double(v.bytes()) / (1 << 20), double(mem) / (1 << 20), double(rss) / (1 << 20),
              double(bound) / (1 << 20));
  RecordProperty("peak_rss_bytes", std::to_string(rss));
  EXPECT_LT(rss, bound);
  fs::remove(dir.file("big.raw"));
  // Spot-check the store: a corner, an inner and the last brick.
  const StoreSource store(dir.file("big.store"));
  std::vector<std::byte> got;
  for (int64_t i : {int64_t(0), int64_t(100), store.brickCount() - 1}) {
    const BrickInfo& b = store.brick(i);
    store.readBrick(i, got);
    const auto* s = reinterpret_cast<const uint16_t*>(got.data());
    size_t k = 0;
    bool same = true;
    for (int64_t z = b.data.lo[2]; z < b.data.hi[2]; ++z)
      for (int64_t y = b.data.lo[1]; y < b.data.hi[1]; ++y)
        for (int64_t x = b.data.lo[0]; x < b.data.hi[0]; ++x) same = same && s[k++] == pattern(x, y, z);
    EXPECT_TRUE(same) << "brick " << i;
  }
}

}  // namespace
}  // namespace clvr
