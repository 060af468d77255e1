// ValueHistogram::percentile reads percentiles from bins linearly within a
// bin; summarizeVolume of a store takes its range from the bricks' ranges.
#include <gtest/gtest.h>

#include "io/memory_region_reader.h"
#include "store/volume_divider.h"
#include "store/volume_summary.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

namespace clvr {
namespace {

TEST(ValueHistogram, PercentilesInterpolateWithinBins) {
  ValueHistogram h;
  h.lo = 0.0, h.hi = 100.0;
  h.bins = {10, 0, 0, 30, 60, 0, 0, 0, 0, 0};  // bins of width 10
  EXPECT_DOUBLE_EQ(h.percentile(0.05), 5.0);   // half of bin 0
  EXPECT_DOUBLE_EQ(h.percentile(0.10), 10.0);  // all of bin 0
  EXPECT_DOUBLE_EQ(h.percentile(0.25), 35.0);  // half of bin 3
  EXPECT_DOUBLE_EQ(h.percentile(1.0), 50.0);
  ValueHistogram empty;
  empty.lo = 3.0;
  empty.bins = {0, 0};
  EXPECT_DOUBLE_EQ(empty.percentile(0.5), 3.0);
}

TEST(VolumeSummary, StoreRangeAndScanAgreeWithTheData) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(33, 20, 17, DType::I16);
  const std::vector<std::byte> data = test::randomVolume(v, 11);
  float lo = 0, hi = 0;
  test::referenceRange(data, v, Box3{{0, 0, 0}, v.dims}, lo, hi);
  ConvertOptions opt;
  opt.brick_size = 16;
  convertToStore(MemoryRegionReader(data, v), dir.file("s.clvr"), opt);
  const VolumeSummary s = summarizeVolume(dir.file("s.clvr"), RawFlags{}, true);
  ASSERT_TRUE(s.range);
  EXPECT_EQ((*s.range)[0], lo);
  EXPECT_EQ((*s.range)[1], hi);
  ASSERT_TRUE(s.histogram);
  uint64_t n = 0;
  for (const uint64_t b : s.histogram->bins) n += b;
  EXPECT_EQ(n, uint64_t(v.voxelCount()));
  EXPECT_EQ(s.bricks, 3 * 2 * 2);  // 33 = 16 + 16 + 1 on x
  EXPECT_EQ(s.level_dims.size(), 1u);
}

}  // namespace
}  // namespace clvr
