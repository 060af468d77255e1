// `clvr render FILE` of a compressed input equals the render of its
// converted store, decompresses the file once (into memory, or once into the
// store cache, then not at all), says when it reuses the cache, and a
// truncated input stays a one-line error that leaves no cache entry.
#include <gtest/gtest.h>


#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/procedural.h"
#include "support/format_files.h"
#include "support/image_files.h"
#include "support/run_clvr.h"
#include "support/scoped_env.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

std::vector<float> readExr(const std::string& path) { return test::readImage<float>(path); }

float maxDifference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size() || a.empty()) return INFINITY;
  float worst = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// A smooth uint8 volume (an image worth looking at) of 80x72x64.
const test::FileVolume& volume() {
  static const test::FileVolume v = [] {
    test::FileVolume f;
    f.dims = {80, 72, 64};
    f.spacing = {1.0, 1.0, 1.25};
    VolumeInfo info;
    info.dims = f.dims;
    f.bytes = sampleField(info, smoothField);
    return f;
  }();
  return v;
}
constexpr uint64_t kDecoded = 80 * 72 * 64;

std::string writeCompressed(const test::TempDir& dir, const std::string& ext) {
  const std::string path = dir.file("v" + ext);
  if (ext == ".nrrd") test::writeNrrd(path, volume(), true, false);
  if (ext == ".nii.gz") test::writeNifti(path, volume(), true, false);
  if (ext == ".mha")
    test::writeBinaryFile(path, test::metaImageHeader(volume(), true, false, "LOCAL") +
                                    test::gzipString(test::encodeSamples(volume(), false), true));
  return path;
}

const std::vector<std::string> kView = {"--reference", "--size", "64x56", "--tf", "bone", "--orbit", "35,25"};

test::CommandResult render(const std::string& in, const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"render", in, "-o", out, "--stats", out + ".json"};
  a.insert(a.end(), kView.begin(), kView.end());
  a.insert(a.end(), extra.begin(), extra.end());
  return test::runClvr(a);
}

class DirectRender : public testing::TestWithParam<const char*> {};

TEST_P(DirectRender, EqualsTheStoreRenderAndDecompressesOnce) {
  test::TempDir dir;
  test::ScopedEnv cache("CLVR_CACHE_DIR", dir.file("cache").c_str());
  test::ScopedEnv budget("CLVR_STORE_CACHE", nullptr);
  const std::string in = writeCompressed(dir, GetParam());
  ASSERT_EQ(test::runClvr({"convert", in, dir.file("v.clvr")}).exit_code, 0);
  const auto rs = render(dir.file("v.clvr"), dir.file("store.exr"));
  ASSERT_EQ(rs.exit_code, 0) << rs.err;
  EXPECT_EQ(readJson(dir.file("store.exr.json"))["input"]["mode"], "store");
  const std::vector<float> want = readExr(dir.file("store.exr"));
  float lit = 0.0f;
  for (size_t i = 3; i < want.size(); i += 4) lit = std::max(lit, want[i]);
  ASSERT_GT(lit, 0.5f) << "the store's render is nearly empty";

  // In memory (the default --host-mem), then through the store cache (a
  // budget below twice the volume), then from the cached store.
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {"memory", {}}, {"cached-store", {"--host-mem", "400K"}}, {"cached-store", {"--host-mem", "400K"}}};
  for (size_t r = 0; r < runs.size(); ++r) {
    const std::string out = dir.file("direct" + std::to_string(r) + ".exr");
    const auto res = render(in, out, runs[r].second);
    ASSERT_EQ(res.exit_code, 0) << res.err;
    const nlohmann::json j = readJson(out + ".json");
    const float diff = maxDifference(readExr(out), want);
    const uint64_t decoded = j["input"]["bytes_decoded"].get<uint64_t>();
    std::cout << GetParam() << " " << runs[r].first << ": max difference from the store's render " << diff
              << ", decompressed " << decoded << " bytes for " << kDecoded << "\n";
    EXPECT_EQ(j["input"]["mode"], runs[r].first);
    EXPECT_LE(diff, 1.0f / 255.0f);
    if (r < 2) {
      EXPECT_GE(decoded, kDecoded);
      EXPECT_LE(double(decoded), 1.05 * double(kDecoded));
    } else {
      EXPECT_EQ(decoded, 0u) << "the second render reuses the cached store";
      EXPECT_NE(res.err.find("clvr: note: rendering the cached store"), std::string::npos) << res.err;
      EXPECT_NE(res.err.find("to clear the cache"), std::string::npos) << res.err;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, DirectRender, testing::Values(".nrrd", ".nii.gz", ".mha"),
                         [](const testing::TestParamInfo<const char*>& i) {
                           const std::string e = i.param;
                           return e == ".nrrd" ? std::string("GzipNrrd") : e == ".mha" ? "ZlibMha" : "NiftiGz";
                         });

TEST(DirectRenderCli, ATruncatedGzInputIsOneLineAndLeavesNoCacheEntry) {
  test::TempDir dir;
  test::ScopedEnv cache("CLVR_CACHE_DIR", dir.file("cache").c_str());
  const std::string in = writeCompressed(dir, ".nii.gz");
  const std::string bytes = test::readBinaryFile(in);
  test::writeBinaryFile(in, bytes.substr(0, bytes.size() / 2));
  for (const std::string host_mem : {"1G", "400K"}) {
    const auto r = test::runClvr({"render", in, "-o", dir.file("x.png"), "--reference", "--host-mem", host_mem});
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err.rfind("clvr: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("compressed data ends"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir.file("x.png")));
  const std::string stores = dir.file("cache/stores");
  EXPECT_TRUE(!fs::exists(stores) || fs::is_empty(stores)) << test::listDir(stores);
}

}  // namespace
}  // namespace clvr
