// The value histogram a store keeps from convert time: bin for bin what
// `clvr info --scan` counts (every dtype, bricks with ghosts), shown by info
// without a scan, optional (a store without it opens as before), and
// checked by verify.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/memory_region_reader.h"
#include "store/memory_source.h"
#include "store/store_source.h"
#include "store/store_verify.h"
#include "store/value_histogram.h"
#include "store/volume_divider.h"
#include "store/volume_summary.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class StoredHistogram : public testing::TestWithParam<DType> {};

TEST_P(StoredHistogram, EqualsAScanBinForBin) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(37, 21, 19, GetParam());
  const std::vector<std::byte> data = test::randomVolume(v, 7);
  ConvertOptions opt;
  opt.brick_size = 8;  // many bricks, whose ghosts must not be counted twice
  convertToStore(MemoryRegionReader(data, v), dir.file("s.clvr"), opt);
  const std::optional<ValueHistogram> stored = readHistogramFile(dir.file("s.clvr"));
  ASSERT_TRUE(stored);
  const VolumeSummary scan = summarizeVolume(dir.file("s.clvr"), RawFlags{}, true);
  ASSERT_TRUE(scan.histogram);
  EXPECT_FALSE(scan.histogram_stored);
  EXPECT_EQ(stored->lo, scan.histogram->lo);
  EXPECT_EQ(stored->hi, scan.histogram->hi);
  EXPECT_EQ(stored->bins, scan.histogram->bins);
  EXPECT_EQ(stored->total(), uint64_t(v.voxelCount()));
  // The same from an in-memory source's bricks (what --window auto counts
  // for an input without a stored histogram).
  const MemorySource mem(data.data(), v, 16, 2);
  const std::optional<ValueHistogram> counted = scanSourceHistogram(mem);
  ASSERT_TRUE(counted);
  EXPECT_EQ(counted->bins, stored->bins);
  // info shows the stored one without --scan.
  const VolumeSummary info = summarizeVolume(dir.file("s.clvr"), RawFlags{}, false);
  ASSERT_TRUE(info.histogram);
  EXPECT_TRUE(info.histogram_stored);
  EXPECT_EQ(info.histogram->bins, stored->bins);
  EXPECT_NE(info.toText().find("bins (stored)"), std::string::npos) << info.toText();
}

INSTANTIATE_TEST_SUITE_P(Dtypes, StoredHistogram, testing::Values(DType::U8, DType::U16, DType::I16, DType::F32),
                         [](const auto& p) { return std::string(dtypeName(p.param)); });

TEST(StoredHistogram, AStoreWithoutItOpensAndVerifies) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(20, 20, 20, DType::U8);
  convertToStore(MemoryRegionReader(test::randomVolume(v, 3), v), dir.file("s.clvr"), ConvertOptions{});
  fs::remove(dir.file("s.clvr/histogram.json"));  // as an older clvr wrote it
  const StoreSource st(dir.file("s.clvr"));
  EXPECT_EQ(st.brickCount(), 1);
  EXPECT_FALSE(readHistogramFile(dir.file("s.clvr")));
  EXPECT_FALSE(summarizeVolume(dir.file("s.clvr"), RawFlags{}, false).histogram);
  const VerifyReport r = verifyStore(dir.file("s.clvr"));
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.histogram);
}

TEST(StoredHistogram, VerifyFindsADamagedHistogram) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(20, 20, 20, DType::U8);
  convertToStore(MemoryRegionReader(test::randomVolume(v, 3), v), dir.file("s.clvr"), ConvertOptions{});
  EXPECT_TRUE(verifyStore(dir.file("s.clvr")).histogram);
  // One count moved between bins: the total still matches, the hash does not.
  const std::string path = dir.file("s.clvr/histogram.json");
  std::string text = readText(path);
  nlohmann::json j = nlohmann::json::parse(text);
  size_t a = 0;
  while (j["bins"][a] == 0) ++a;
  j["bins"][a] = j["bins"][a].get<uint64_t>() - 1;
  j["bins"][a + 1] = j["bins"][a + 1].get<uint64_t>() + 1;
  fs::remove(path);
  test::writeTextFile(path, j.dump());
  const VerifyReport r = verifyStore(dir.file("s.clvr"));
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].find("histogram.json: hash is"), std::string::npos) << r.problems[0];
  EXPECT_THROW(readHistogramFile(dir.file("s.clvr")), InputError);
}


}  // namespace
}  // namespace clvr
