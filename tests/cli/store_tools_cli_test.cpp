// `clvr info`, `clvr verify`, JPEG output and the clean-up of a killed
// conversion's debris, run as a user runs them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

#include "store/store_source.h"
#include "support/run_clvr.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

/// A 40x30x20 uint8 raw volume of random bytes, with its exact min and max.
struct RawVolume {
  std::string path;
  VolumeInfo info = test::makeInfo(40, 30, 20, DType::U8);
  std::vector<std::byte> data;
  int lo = 255, hi = 0;
};

RawVolume writeRaw(const test::TempDir& dir) {
  RawVolume r;
  r.path = dir.file("v.raw");
  r.data = test::randomVolume(r.info, 3);
  // Squeeze the values into 20..200 so the range is not the type's.
  for (auto& b : r.data) b = std::byte(20 + int(b) * 180 / 255);
  for (const auto b : r.data) r.lo = std::min(r.lo, int(b)), r.hi = std::max(r.hi, int(b));
  test::writeRawFile(r.path, r.data, DType::U8);
  return r;
}

TEST(InfoCli, ShowsAStoreGridBricksLevelsRangeAndBytesOnDisk) {
  test::TempDir dir;
  const RawVolume raw = writeRaw(dir);
  const std::string store = dir.file("v.clvr");
  ASSERT_EQ(test::runClvr({"convert", raw.path, store, "--dims", "40,30,20", "--dtype", "uint8", "--brick", "16",
                           "--spacing", "0.5,1,2"}).exit_code, 0);
  const test::CommandResult r = test::runClvr({"info", store, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dims"], nlohmann::json({40, 30, 20}));
  EXPECT_EQ(j["dtype"], "uint8");
  EXPECT_EQ(j["spacing"], nlohmann::json({0.5, 1.0, 2.0}));
  EXPECT_EQ(j["brick_size"], 16);
  EXPECT_EQ(j["ghost"], 2);
  EXPECT_EQ(j["bricks"], StoreSource(store).brickCount());
  EXPECT_GE(j["levels"].size(), 2u);
  EXPECT_EQ(j["range"], nlohmann::json({raw.lo, raw.hi}));
  uint64_t on_disk = 0;
  for (const auto& e : fs::recursive_directory_iterator(store))
    if (e.is_regular_file()) on_disk += e.file_size();
  EXPECT_EQ(j["bytes_on_disk"], on_disk);
  const test::CommandResult text = test::runClvr({"info", store});
  EXPECT_NE(text.out.find("40 x 30 x 20"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("ghost 2"), std::string::npos) << text.out;
}

TEST(InfoCli, ScansAnInputForItsExactRangeAndHistogram) {
  test::TempDir dir;
  const RawVolume raw = writeRaw(dir);
  test::CommandResult r = test::runClvr({"info", raw.path, "--dims", "40,30,20", "--dtype", "uint8", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["range"].is_null());  // not read without --scan
  r = test::runClvr({"info", raw.path, "--dims", "40,30,20", "--dtype", "uint8", "--json", "--scan"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["range"], nlohmann::json({raw.lo, raw.hi}));
  uint64_t counted = 0;
  for (const auto& b : j["histogram"]["bins"]) counted += b.get<uint64_t>();
  EXPECT_EQ(counted, raw.data.size());
  // The median against a sort of the samples, within one bin.
  std::vector<int> v;
  for (const auto b : raw.data) v.push_back(int(b));
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  const double bin = double(raw.hi - raw.lo) / 256.0;
  EXPECT_NEAR(j["percentiles"]["p50"].get<double>(), v[v.size() / 2], 1.0 + bin);
}

TEST(InfoCli, BadInputIsOneLineAndNonZero) {
  test::TempDir dir;
  const test::CommandResult r = test::runClvr({"info", dir.file("missing.nrrd")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("clvr: error: ", 0), 0u) << r.err;
}

TEST(VerifyCli, PassesACleanStoreAndNamesAFlippedBrick) {
  test::TempDir dir;
  const RawVolume raw = writeRaw(dir);
  const std::string store = dir.file("v.clvr");
  ASSERT_EQ(test::runClvr({"convert", raw.path, store, "--dims", "40,30,20", "--dtype", "uint8", "--brick", "16"})
                .exit_code, 0);
  test::CommandResult r = test::runClvr({"verify", store});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(": ok,"), std::string::npos) << r.err;
  const StoreSource s(store);
  const BrickInfo& b = s.brick(3);
  {
    std::fstream f(store + "/bricks.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(b.offset + 1));
    f.put(char(0x7f ^ int(raw.data[0])));
  }
  r = test::runClvr({"verify", store});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("brick 3 is corrupt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("clvr: error: "), std::string::npos) << r.err;
  r = test::runClvr({"verify", dir.file("nothing")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("not a clvr store"), std::string::npos) << r.err;
}

TEST(ConvertCli, RemovesTheDebrisOfAKilledConversionAndSaysSo) {
  test::TempDir dir;
  const RawVolume raw = writeRaw(dir);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string store = dir.file("v.clvr");
  const std::string debris = store + ".partial-" + std::to_string(child);
  fs::create_directories(debris + "/lod1");
  const test::CommandResult r =
      test::runClvr({"convert", raw.path, store, "--dims", "40,30,20", "--dtype", "uint8"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(debris));
  EXPECT_NE(r.err.find("removed '" + debris + "'"), std::string::npos) << r.err;
  EXPECT_EQ(test::listDir(dir.path()), "v.clvr v.raw");
}

}  // namespace
}  // namespace clvr
