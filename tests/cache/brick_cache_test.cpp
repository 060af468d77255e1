// Tests of the LRU brick cache, its accounting, and block assembly from bricks.
#include "cache/brick_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <random>
#include <thread>

#include "cache/block_assembly.h"
#include "io/memory_region_reader.h"
#include "store/memory_source.h"
#include "store/store_source.h"
#include "store/volume_divider.h"
#include "support/expect_throw.h"
#include "support/forwarding_source.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

using test::messageOf;

// 4 x 1 x 1 bricks of 16^3 uint8 without ghosts: 4096 bytes each.
MemorySource fourBricks() {
  const VolumeInfo v = test::makeInfo(64, 16, 16, DType::U8);
  return MemorySource(test::randomVolume(v, 1), v, 16, 0);
}

TEST(BrickCache, EvictsTheLeastRecentlyUsedBrick) {
  const MemorySource src = fourBricks();
  BrickCache cache(src, 3 * 4096);
  cache.get(0);
  cache.get(1);
  cache.get(2);
  cache.get(0);  // 1 is now the least recently used
  cache.get(3);
  EXPECT_TRUE(cache.contains(0));
  EXPECT_FALSE(cache.contains(1));
  EXPECT_TRUE(cache.contains(2));
  EXPECT_TRUE(cache.contains(3));
  cache.get(1);  // evicts 2
  EXPECT_FALSE(cache.contains(2));
  EXPECT_TRUE(cache.contains(0));
  EXPECT_EQ(cache.hits(), 1);
  EXPECT_EQ(cache.misses(), 5);
  EXPECT_EQ(cache.bytesRead(), 5u * 4096);
  EXPECT_GE(cache.ioSeconds(), 0.0);
}

TEST(BrickCache, KeepsCachedBytesWithinTheBudget) {
  const VolumeInfo v = test::makeInfo(50, 37, 29, DType::U16);
  const MemorySource src(test::randomVolume(v, 2), v, 8, 2);
  const uint64_t budget = 9 * src.brick(src.brickIndex({1, 1, 1})).bytes;
  BrickCache cache(src, budget);
  std::mt19937_64 rng(3);
  std::vector<std::byte> expect;
  for (int i = 0; i < 2000; ++i) {
    const int64_t b = int64_t(rng() % uint64_t(src.brickCount()));
    const BrickCache::Brick got = cache.get(b);
    src.readBrick(b, expect);
    ASSERT_TRUE(*got == expect) << b;
    ASSERT_LE(cache.cachedBytes(), budget);
  }
  // Nothing held outside the cache, so live memory never exceeded the budget.
  EXPECT_LE(cache.peakBytes(), budget);
  EXPECT_EQ(cache.liveBytes(), cache.cachedBytes());
  EXPECT_EQ(cache.hits() + cache.misses(), 2000);
}

TEST(BrickCache, CountsAnEvictedBrickUntilItIsReleased) {
  const MemorySource src = fourBricks();
  BrickCache cache(src, 2 * 4096);
  BrickCache::Brick held = cache.get(0);
  const std::vector<std::byte> copy = *held;
  cache.get(1);
  cache.get(2);  // evicts 0, which `held` keeps alive
  EXPECT_FALSE(cache.contains(0));
  EXPECT_EQ(cache.cachedBytes(), 2u * 4096);
  EXPECT_EQ(cache.liveBytes(), 3u * 4096);
  EXPECT_EQ(cache.peakBytes(), 3u * 4096);
  EXPECT_TRUE(*held == copy);  // still valid after eviction
  held.reset();
  EXPECT_EQ(cache.liveBytes(), 2u * 4096);
  EXPECT_EQ(cache.peakBytes(), 3u * 4096);
}

TEST(BrickCache, HandedOutBricksOutliveTheCache) {
  const MemorySource src = fourBricks();
  BrickCache::Brick held;
  {
    BrickCache cache(src, 4096);
    held = cache.get(3);
  }
  std::vector<std::byte> expect;
  src.readBrick(3, expect);
  EXPECT_TRUE(*held == expect);
}

TEST(BrickCache, RejectsABudgetBelowTheLargestBrick) {
  const MemorySource src = fourBricks();
  const std::string msg = messageOf<BudgetError>([&] { BrickCache(src, 4095); });
  EXPECT_NE(msg.find("budget of 4095 bytes is below the largest brick"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4096 bytes"), std::string::npos) << msg;
  EXPECT_NO_THROW(BrickCache(src, 4096));
}

// Boxes of every shape: whole volume, one sample, brick-aligned, random.
std::vector<Box3> blockBoxes(const Index3& n) {
  std::vector<Box3> boxes = {Box3{{0, 0, 0}, n}, Box3{{5, 6, 7}, {6, 7, 8}}, Box3{{16, 16, 0}, {32, 32, 16}},
                             Box3{{15, 15, 15}, {17, 17, 17}}, Box3{{n[0] - 3, 0, 1}, {n[0], n[1], n[2] - 1}}};
  for (const Box3& b : test::randomBoxes(n, 17, 30)) boxes.push_back(b);
  return boxes;
}

TEST(BlockAssembly, AnyBoxEqualsDirectExtractionFromAStore) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(97, 61, 43, DType::U16);
  const auto data = test::randomVolume(v, 23);
  convertToStore(MemoryRegionReader(data, v), dir.file("s"), ConvertOptions{16, 2, 1u << 20});
  const StoreSource store(dir.file("s"));
  BrickCache cache(store, 6 * 20 * 20 * 20 * 2);  // small: assembly evicts as it goes
  for (const Box3& b : blockBoxes(v.dims)) {
    std::vector<std::byte> got(size_t(b.count()) * 2, std::byte(0xEE));
    assembleBlock(cache, store, b, got.data());
    ASSERT_TRUE(got == test::extractBox(data, v, b))
        << "[" << b.lo[0] << "," << b.lo[1] << "," << b.lo[2] << ")-(" << b.hi[0] << "," << b.hi[1] << "," << b.hi[2];
  }
  EXPECT_GT(cache.hits(), 0);
}

TEST(BlockAssembly, WorksOnBricksWithoutGhosts) {
  const VolumeInfo v = test::makeInfo(40, 33, 20, DType::F32);
  const auto data = test::randomVolume(v, 29);
  const MemorySource src(data, v, 8, 0);
  BrickCache cache(src, 1u << 20);
  for (const Box3& b : blockBoxes(v.dims)) {
    std::vector<std::byte> got(size_t(b.count()) * 4);
    assembleBlock(cache, src, b, got.data());
    ASSERT_TRUE(got == test::extractBox(data, v, b));
  }
}

}  // namespace
}  // namespace clvr

namespace clvr {
namespace {

TEST(BlockAssembly, BlocksReadOnlyTheirOwnBricksGhostsIncluded) {
  const VolumeInfo v = test::makeInfo(70, 45, 33, DType::U16);
  const auto data = test::randomVolume(v, 31);
  // In memory, a block is one copy of its data box (residentSamples); from
  // a store, brick by brick through the cache. Both count its own bricks.
  const MemorySource memory(data, v, 16, 2);
  ASSERT_NE(memory.residentSamples(), nullptr);
  test::TempDir dir;
  convertToStore(MemoryRegionReader(data, v), dir.file("s"), ConvertOptions{16, 2, 1u << 20});
  const StoreSource store(dir.file("s"));
  ASSERT_EQ(store.residentSamples(), nullptr);
  for (const BrickSource* source : {static_cast<const BrickSource*>(&memory), static_cast<const BrickSource*>(&store)}) {
    const BrickSource& src = *source;
    const Index3 g = src.brickGrid();
    // Every box of bricks up to 2 per axis, each with its data box.
    for (int64_t z0 = 0; z0 < g[2]; ++z0)
      for (int64_t y0 = 0; y0 < g[1]; ++y0)
        for (int64_t x0 = 0; x0 < g[0]; ++x0) {
          const Box3 bricks{{x0, y0, z0}, {std::min(x0 + 2, g[0]), std::min(y0 + 2, g[1]), std::min(z0 + 1, g[2])}};
          Box3 core;
          for (int a = 0; a < 3; ++a) {
            core.lo[a] = bricks.lo[a] * 16;
            core.hi[a] = std::min(v.dims[a], bricks.hi[a] * 16);
          }
          const Box3 box = growClamped(core, 2, v.dims);
          BrickCache cache(src, 1u << 24);
          std::vector<std::byte> got(size_t(box.count()) * 2);
          assembleBlockFromBricks(cache, src, bricks, box, got.data());
          ASSERT_TRUE(got == test::extractBox(data, v, box));
          EXPECT_EQ(cache.misses(), bricks.count()) << "read exactly the block's own bricks";
          uint64_t own = 0;
          for (int64_t z = bricks.lo[2]; z < bricks.hi[2]; ++z)
            for (int64_t y = bricks.lo[1]; y < bricks.hi[1]; ++y)
              for (int64_t x = bricks.lo[0]; x < bricks.hi[0]; ++x) own += src.brick(src.brickIndex({x, y, z})).bytes;
          EXPECT_EQ(cache.bytesRead(), own);
        }
  }
}

// A volume of random samples with one value (a 16-bit sample `fill`)
// wherever x < 20: with bricks of 16 and ghosts of 2, the x-bricks 0 hold
// it alone (data boxes x 0..18), and the rest do not.
std::vector<std::byte> halfConstant(const VolumeInfo& v, const std::byte* fill) {
  std::vector<std::byte> data = test::randomVolume(v, 37);
  const int s = dtypeBytes(v.dtype);
  for (int64_t i = 0; i < v.voxelCount(); ++i)
    if (i % v.dims[0] < 20) std::memcpy(data.data() + i * s, fill, size_t(s));
  return data;
}

TEST(BlockAssembly, ConstantBricksAreFilledFromTheirRangeAndNeverRead) {
  const int16_t fill = -300;
  const VolumeInfo v = test::makeInfo(70, 45, 33, DType::I16);
  const auto data = halfConstant(v, reinterpret_cast<const std::byte*>(&fill));
  test::TempDir dir;
  convertToStore(MemoryRegionReader(data, v), dir.file("s"), ConvertOptions{16, 2, 1u << 20});
  const StoreSource store(dir.file("s"));
  const Index3 g = store.brickGrid();
  for (int64_t i = 0; i < store.brickCount(); ++i)
    EXPECT_EQ(isConstantBrick(store.brick(i), v.dtype), i % g[0] == 0) << "brick " << i;
  // The whole volume from its bricks: one brick in five filled, none of them read.
  BrickCache cache(store, 1u << 24);
  const Box3 all{{0, 0, 0}, v.dims};
  std::vector<std::byte> got(size_t(all.count()) * 2);
  EXPECT_EQ(assembleBlockFromBricks(cache, store, Box3{{0, 0, 0}, g}, all, got.data()), g[1] * g[2]);
  EXPECT_TRUE(got == data);
  EXPECT_EQ(cache.misses(), store.brickCount() - g[1] * g[2]);
  // Any box by cores: equal to the data, and no constant brick is ever read.
  for (const Box3& b : blockBoxes(v.dims)) {
    std::vector<std::byte> box(size_t(b.count()) * 2);
    assembleBlock(cache, store, b, box.data());
    ASSERT_TRUE(box == test::extractBox(data, v, b));
  }
  for (int64_t i = 0; i < store.brickCount(); i += g[0]) EXPECT_FALSE(cache.contains(i)) << "brick " << i;
}

TEST(BlockAssembly, FloatBricksAreAlwaysReadSinceTheirRangesLeaveOutNaN) {
  const float fill = 0.5f;
  const VolumeInfo v = test::makeInfo(70, 45, 33, DType::F32);
  const MemorySource src(halfConstant(v, reinterpret_cast<const std::byte*>(&fill)), v, 16, 2);
  ASSERT_EQ(src.brick(0).vmin, src.brick(0).vmax);
  EXPECT_FALSE(isConstantBrick(src.brick(0), v.dtype));
  BrickCache cache(src, 1u << 24);
  std::vector<std::byte> got(size_t(v.voxelCount()) * 4);
  EXPECT_EQ(assembleBlock(cache, src, Box3{{0, 0, 0}, v.dims}, got.data()), 0);
  EXPECT_EQ(cache.misses(), src.brickCount());
}

// A source that delegates to another, timing how many reads run at once
// (each read holds for 50 ms).
class SlowSource : public test::ForwardingSource {
 public:
  using ForwardingSource::ForwardingSource;
  void readBrick(int64_t i, std::vector<std::byte>& out) const override {
    const int now = ++in_flight_;
    int m = most_.load();
    while (now > m && !most_.compare_exchange_weak(m, now)) {
    }
    ++reads_;
    entered_ = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    inner_.readBrick(i, out);
    --in_flight_;
  }
  mutable std::atomic<int> in_flight_{0}, most_{0}, reads_{0};
  mutable std::atomic<bool> entered_{false};
};

TEST(BrickCache, ReadsOfDifferentBricksRunAtOnceAndOneBrickIsReadOnce) {
  const MemorySource src = fourBricks();
  {
    const SlowSource slow(src);
    BrickCache cache(slow, 1u << 20);
    std::thread a([&] { cache.get(0); });
    while (!slow.entered_) std::this_thread::yield();
    std::thread b([&] { cache.get(1); });  // starts while brick 0's read holds
    a.join();
    b.join();
    EXPECT_EQ(slow.most_.load(), 2) << "the second read waited for the first";
    EXPECT_EQ(cache.misses(), 2);
    EXPECT_EQ(cache.bytesRead(), 2u * 4096u);
  }
  {
    const SlowSource slow(src);
    BrickCache cache(slow, 1u << 20);
    BrickCache::Brick x, y;
    std::thread a([&] { x = cache.get(2); });
    while (!slow.entered_) std::this_thread::yield();
    std::thread b([&] { y = cache.get(2); });  // the same brick: waits for that read
    a.join();
    b.join();
    EXPECT_EQ(slow.reads_.load(), 1);
    EXPECT_EQ(x, y);
    std::vector<std::byte> direct;
    src.readBrick(2, direct);
    EXPECT_TRUE(*y == direct);
  }
}

}  // namespace
}  // namespace clvr
