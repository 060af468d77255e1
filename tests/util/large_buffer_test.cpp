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

}  // namespace
}  // namespace clvr
