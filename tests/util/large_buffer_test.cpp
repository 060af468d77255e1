#include "util/large_buffer.h"

#include <cstring>

#include <gtest/gtest.h>

namespace clvr {
namespace {

TEST(LargeBuffer, HoldsItsBytesZeroedAndHandsThemOnWhenMoved) {
  const size_t n = (size_t(5) << 20) + 123;  // not a whole number of huge pages
  LargeBuffer a(n);
  ASSERT_TRUE(a);
  EXPECT_EQ(a.size(), n);
  // Fresh pages are zero; every byte, the last included, is writable.
  EXPECT_EQ(a.data()[0], std::byte(0));
  EXPECT_EQ(a.data()[n - 1], std::byte(0));
  std::memset(a.data(), 7, n);
  std::byte* const p = a.data();
  LargeBuffer b(std::move(a));
  EXPECT_FALSE(a);
  EXPECT_EQ(b.data(), p);
  EXPECT_EQ(b.data()[n - 1], std::byte(7));
  LargeBuffer c;
  EXPECT_FALSE(c);
  c = std::move(b);
  EXPECT_EQ(c.data(), p);
  EXPECT_EQ(c.size(), n);
  EXPECT_FALSE(LargeBuffer(0));
}

TEST(SpareBuffers, HandBackABufferOfTheSameSizeWithinTheirLimit) {
  SpareBuffers spares(3 << 20);
  LargeBuffer a = spares.take(1 << 20);  // none kept yet: a new one
  ASSERT_TRUE(a);
  a.data()[5] = std::byte(42);
  const std::byte* where = a.data();
  spares.give(std::move(a));
  EXPECT_EQ(spares.bytes(), size_t(1) << 20);
  EXPECT_NE(spares.take(2 << 20).data(), where) << "only a spare of the very size is handed back";
  LargeBuffer again = spares.take(1 << 20);
  EXPECT_EQ(again.data(), where);
  EXPECT_EQ(again.data()[5], std::byte(42)) << "a spare keeps its pages (touched: no fresh faults)";
  EXPECT_EQ(spares.bytes(), 0u);
  spares.give(LargeBuffer(2 << 20));
  spares.give(LargeBuffer(2 << 20));  // past the limit: freed
  EXPECT_EQ(spares.bytes(), size_t(2) << 20);
  spares.give(LargeBuffer());  // nothing to keep
  EXPECT_EQ(spares.bytes(), size_t(2) << 20);
}

}  // namespace
}  // namespace clvr
