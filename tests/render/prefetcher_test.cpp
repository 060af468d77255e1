// The read-ahead's arena: blocks of different sizes staged one after another
// in cast order never overlap a block still held, stay inside the arena
// (wrapping at its end) and never hold more than it.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <vector>

#include "render/opencl/prefetcher.h"

namespace clvr {
namespace {

TEST(Prefetcher, BlocksShareTheArenaByTheirBytesWithoutOverlapping) {
  // 40 blocks of 1 to 9 KiB in an arena of 16 KiB: each block's bytes are
  // written with its number by the read-ahead threads and checked when the
  // cast loop takes it, after later blocks were written; blocks 10 and 11
  // are resident (not read).
  constexpr size_t kCapacity = 16 << 10;
  std::vector<uint64_t> bytes;
  for (size_t i = 0; i < 40; ++i) bytes.push_back(((i * 7) % 9 + 1) << 10);
  StagingPool pool(kCapacity);
  std::atomic<uint64_t> in_flight{0}, most{0};
  Prefetcher::Plan plan;
  plan.count = bytes.size();
  plan.fetch = [](size_t i) { return i != 10 && i != 11; };
  plan.gated = [](size_t) { return false; };
  plan.bytes = [&](size_t i) { return bytes[i]; };
  plan.work = [&](size_t i, std::byte* out, Staged&) {
    const uint64_t now = in_flight += bytes[i];
    uint64_t seen = most;
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    std::memset(out, int(i), size_t(bytes[i]));
  };
  {
    Prefetcher pf(std::move(plan), pool, 2);
    for (size_t i = 0; i < bytes.size(); ++i) {
      Staged& s = pf.take(i);
      ASSERT_FALSE(s.error);
      if (i == 10 || i == 11) {
        EXPECT_EQ(s.data, nullptr);
      } else {
        ASSERT_NE(s.data, nullptr);
        ASSERT_GE(s.data, pool.data());
        ASSERT_LE(s.data + bytes[i], pool.data() + kCapacity) << "block " << i << " inside the arena";
        EXPECT_TRUE(std::all_of(s.data, s.data + bytes[i], [&](std::byte b) { return b == std::byte(i); }))
            << "block " << i << " was overwritten while held";
        in_flight -= bytes[i];
      }
      pf.release(i, cl::Event());  // nothing on a device reads it
    }
  }
  EXPECT_LE(most.load(), kCapacity);
  EXPECT_EQ(pool.allocatedBytes(), kCapacity);
}

}  // namespace
}  // namespace clvr
