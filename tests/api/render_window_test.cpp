// --window and --tf-name through the one render-flag parser: LO,HI and auto
// parse (bad text is one line naming the flag), auto takes the 1st and 99th
// percentiles of a constructed volume exactly -- from the store's stored
// histogram when it has one, else counted from the bricks.
#include <gtest/gtest.h>

#include <filesystem>

#include "api/render_flags.h"
#include "io/memory_region_reader.h"
#include "store/store_source.h"
#include "store/value_histogram.h"
#include "store/volume_divider.h"
#include "support/expect_throw.h"
#include "support/scenes.h"
#include "support/temp_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

std::string messageOf(const FlagList& flags) {
  return test::messageOf<InputError>([&] { parseRenderFlags(flags); });
}

TEST(RenderWindow, ParsesLoHiAndAutoAndRejectsBadText) {
  RenderRequest r = parseRenderFlags({{"window", "-1000,2000.5"}, {"tf_name", "Cool to Warm"}});
  ASSERT_TRUE(r.window_range);
  EXPECT_EQ((*r.window_range)[0], -1000.0);
  EXPECT_EQ((*r.window_range)[1], 2000.5);
  EXPECT_FALSE(r.window_auto);
  EXPECT_EQ(r.tf_name, "Cool to Warm");
  r = parseRenderFlags({{"window", "auto"}});
  EXPECT_TRUE(r.window_auto);
  EXPECT_FALSE(r.window_range);
  EXPECT_EQ(messageOf({{"window", "5,5"}}), "--window '5,5': LO must be below HI");
  EXPECT_EQ(messageOf({{"window", "7,-2"}}), "--window '7,-2': LO must be below HI");
  EXPECT_EQ(messageOf({{"window", "1,2,3"}}), "--window '1,2,3': expected LO,HI (two numbers) or auto");
  EXPECT_EQ(messageOf({{"window", "low,high"}}), "--window 'low,high': expected LO,HI (two numbers) or auto");
}

// 100 uint8 samples: one 0, 98 of 100, one 255. Over [0, 255] in 256 bins
// value v falls in bin v, so the 1st percentile is all of bin 0
// (255 * 1 / 256) and the 99th all of bin 100 (255 * 101 / 256).
std::unique_ptr<MemorySource> constructedVolume() {
  return test::indexVolume({10, 10, 1}, DType::U8, 4, [](int64_t i, int64_t j, int64_t) {
    const int64_t n = i + 10 * j;
    return n == 0 ? 0.0 : n == 99 ? 255.0 : 100.0;
  });
}
constexpr double kP1 = 255.0 / 256.0, kP99 = 255.0 * 101.0 / 256.0;

TEST(RenderWindow, AutoTakesTheExactPercentiles) {
  const auto mem = constructedVolume();
  RenderRequest r = parseRenderFlags({{"window", "auto"}, {"tf", "grayscale"}});
  resolveForVolume(r, *mem, false);
  ASSERT_TRUE(r.window_range);
  EXPECT_EQ((*r.window_range)[0], kP1);
  EXPECT_EQ((*r.window_range)[1], kP99);
  EXPECT_EQ(r.settings.tf.lo(), kP1);
  EXPECT_EQ(r.settings.tf.hi(), kP99);
}

TEST(RenderWindow, AutoReadsAStoresHistogramElseCountsIt) {
  test::TempDir dir;
  const auto mem = constructedVolume();
  const std::string store = dir.file("s.clvr");
  // The same samples as a store.
  std::vector<std::byte> samples(100);
  for (int64_t n = 0; n < 100; ++n) samples[size_t(n)] = std::byte(n == 0 ? 0 : n == 99 ? 255 : 100);
  convertToStore(MemoryRegionReader(samples, mem->info()), store, ConvertOptions{});
  RenderRequest a = parseRenderFlags({{"window", "auto"}});
  resolveForVolume(a, StoreSource(store), false);
  EXPECT_EQ((*a.window_range)[0], kP1);
  EXPECT_EQ((*a.window_range)[1], kP99);
  // The stored histogram is what is read: replace it by one of 0..1000 in two bins of 50.
  std::filesystem::remove(store + "/histogram.json");
  ValueHistogram fake;
  fake.lo = 0, fake.hi = 1000, fake.bins = {50, 50};
  writeHistogramFile(fake, store);
  RenderRequest b = parseRenderFlags({{"window", "auto"}});
  resolveForVolume(b, StoreSource(store), false);
  EXPECT_EQ((*b.window_range)[0], 10.0);   // 1 of bin 0's 50 counts: 1/50 of its width 500
  EXPECT_EQ((*b.window_range)[1], 990.0);  // 49 of bin 1's 50: 500 + 0.98 * 500
  // Without one (an older store) it is counted from the bricks: the exact percentiles again.
  std::filesystem::remove(store + "/histogram.json");
  RenderRequest c = parseRenderFlags({{"window", "auto"}});
  resolveForVolume(c, StoreSource(store), false);
  EXPECT_EQ((*c.window_range)[0], kP1);
  EXPECT_EQ((*c.window_range)[1], kP99);
}

TEST(RenderWindow, AutoOnAConstantVolumeIsAClearError) {
  const auto flat = test::indexVolume({8, 8, 8}, DType::U8, 8, [](int64_t, int64_t, int64_t) { return 42.0; });
  RenderRequest r = parseRenderFlags({{"window", "auto"}});
  const std::string m = test::messageOf<InputError>([&] { resolveForVolume(r, *flat, false); });
  EXPECT_NE(m.find("--window auto: the 1st and 99th percentiles of"), std::string::npos) << m;
  EXPECT_NE(m.find("give --window LO,HI"), std::string::npos) << m;
}

}  // namespace
}  // namespace clvr
