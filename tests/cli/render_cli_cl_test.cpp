// `clvr render` end to end: the demo renders a non-empty image and stats with
// the documented keys; a raw file and its converted store give the same
// image; a device budget below the smallest block is a one-line error that
// leaves no file behind; --classify preintegrated renders on both paths; a
// store of the older format version renders the same image, with a note;
// the projection modes match the reference over the background, --ert aside.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>


#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/memory_region_reader.h"
#include "io/procedural.h"
#include "store/volume_divider.h"
#include "support/image_files.h"
#include "support/run_clvr.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

std::vector<uint8_t> readPng(const std::string& path, int* w, int* h) {
  ImageFileSpec spec;
  std::vector<uint8_t> px = test::readImage<uint8_t>(path, &spec);
  *w = spec.width;
  *h = spec.height;
  return px;
}

TEST(RenderCli, DemoWritesAnImageAndStats) {
  test::TempDir dir;
  const test::CommandResult r = test::runClvr(
      {"render", "--demo", "--size", "96x64", "-o", dir.file("demo.png"), "--stats", dir.file("stats.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int w = 0, h = 0;
  const auto px = readPng(dir.file("demo.png"), &w, &h);
  ASSERT_EQ(w, 96);
  ASSERT_EQ(h, 64);
  int lit = 0;
  for (uint8_t v : px) lit += v > 20;
  EXPECT_GT(lit, int(px.size() / 20)) << "the demo image is nearly black";
  std::ifstream in(dir.file("stats.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"total", "io", "upload", "kernel", "composite"}) EXPECT_TRUE(j["time_s"].contains(k)) << k;
  for (const char* k : {"bytes_read", "device_mem_peak", "host_mem_peak", "samples", "device"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["blocks"].contains("culled"));
  EXPECT_GE(j["blocks"]["rendered"].get<int>(), 1);
  EXPECT_GT(j["samples"].get<uint64_t>(), 0u);
}

TEST(RenderCli, RawFileAndItsStoreRenderTheSameImage) {
  test::TempDir dir;
  VolumeInfo v;
  v.dims = {70, 50, 40};
  v.spacing = {1.0, 1.2, 2.0};
  const auto bytes = sampleField(v, smoothField);
  {
    std::ofstream out(dir.file("vol.raw"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  const std::vector<std::string> raw_flags{"--dims", "70,50,40", "--dtype", "uint8", "--spacing", "1,1.2,2"};
  std::vector<std::string> conv{"convert", dir.file("vol.raw"), dir.file("vol.clvr"), "--brick", "16"};
  conv.insert(conv.end(), raw_flags.begin(), raw_flags.end());
  ASSERT_EQ(test::runClvr(conv).exit_code, 0);

  const std::vector<std::string> common{"--size", "48x40", "--orbit", "50,30", "--tf", "fire", "--device-mem", "200K"};
  std::vector<std::string> a{"render", dir.file("vol.raw"), "-o", dir.file("raw.png")};
  a.insert(a.end(), raw_flags.begin(), raw_flags.end());
  a.insert(a.end(), common.begin(), common.end());
  std::vector<std::string> b{"render", dir.file("vol.clvr"), "-o", dir.file("store.png"), "--stats", dir.file("s.json")};
  b.insert(b.end(), common.begin(), common.end());
  std::vector<std::string> c{"render", dir.file("vol.clvr"), "-o", dir.file("ref.png"), "--reference"};
  c.insert(c.end(), common.begin(), common.end());
  for (const auto* args : {&a, &b, &c}) {
    const auto r = test::runClvr(*args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  int w, h;
  const auto ia = readPng(dir.file("raw.png"), &w, &h), ib = readPng(dir.file("store.png"), &w, &h),
             ic = readPng(dir.file("ref.png"), &w, &h);
  ASSERT_FALSE(ia.empty());
  int worst = 0;
  for (size_t i = 0; i < ia.size(); ++i)
    worst = std::max({worst, std::abs(int(ia[i]) - int(ib[i])), std::abs(int(ib[i]) - int(ic[i]))});
  EXPECT_LE(worst, 1) << "8-bit images differ by more than one level";
  std::ifstream in(dir.file("s.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_GE(j["blocks"]["total"].get<int>(), 2) << "200K should force several blocks";
  EXPECT_LE(j["device_mem_peak"].get<uint64_t>(), 200u * 1024u);
}

TEST(RenderCli, DeviceBudgetTooSmallIsOneLineAndNoFile) {
  test::TempDir dir;
  const auto r = test::runClvr({"render", "--demo", "--size", "64x64", "--device-mem", "100K", "-o", dir.file("x.png")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("too small"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(test::listDir(dir.path()), "");
}

}  // namespace
}  // namespace clvr

namespace clvr {
namespace {

TEST(RenderCli, ClassifyPreintegratedRendersAndMatchesTheReferenceClosely) {
  test::TempDir dir;
  for (const char* mode : {"--reference", ""}) {
    std::vector<std::string> args = {"render", "--demo", "--size", "48x40", "--classify", "preintegrated",
                                     "-o", dir.file(std::string("pre") + mode + ".png")};
    if (*mode) args.push_back(mode);
    const test::CommandResult r = test::runClvr(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  int w = 0, h = 0, w2 = 0, h2 = 0;
  const auto a = readPng(dir.file("pre--reference.png"), &w, &h);
  const auto b = readPng(dir.file("pre.png"), &w2, &h2);
  ASSERT_EQ(a.size(), b.size());
  int worst = 0, lit = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
    lit += a[i] > 20;
  }
  EXPECT_LE(worst, 1) << "8-bit outputs of the OpenCL and reference paths";
  EXPECT_GT(lit, int(a.size() / 20));
}

TEST(RenderCli, ProjectionModesMatchTheReferenceOverTheBackground) {
  // The pixel is C + (1 - A) * background in every mode: a corner whose ray
  // misses the volume is the background, and --ert is ignored.
  test::TempDir dir;
  for (const char* mode : {"mip", "minip", "average"}) {
    for (const char* path : {"--reference", "--ert=0.3", ""}) {
      std::vector<std::string> args = {"render", "--demo", "--size", "48x40", "--mode", mode, "--tf",
                                       "[[0,1,0,0,1],[255,1,1,1,1]]", "--background", "0,0,1",
                                       "-o", dir.file(std::string(mode) + path + ".png")};
      if (*path) args.push_back(path);
      const test::CommandResult r = test::runClvr(args);
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    int w = 0, h = 0, w2 = 0, h2 = 0, w3 = 0, h3 = 0;
    const auto ref = readPng(dir.file(std::string(mode) + "--reference.png"), &w, &h);
    const auto cl = readPng(dir.file(std::string(mode) + ".png"), &w2, &h2);
    const auto ert = readPng(dir.file(std::string(mode) + "--ert=0.3.png"), &w3, &h3);
    ASSERT_EQ(ref.size(), cl.size());
    ASSERT_EQ(cl, ert) << mode << ": --ert changed a projection";
    int worst = 0;
    for (size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, std::abs(int(ref[i]) - int(cl[i])));
    EXPECT_LE(worst, 1) << mode << ": 8-bit outputs of the OpenCL and reference paths";
    const size_t c = ref.size() / (size_t(w) * size_t(h));  // channels
    EXPECT_EQ(cl[0], 0);
    EXPECT_EQ(cl[1], 0);
    EXPECT_EQ(cl[2], 255) << mode << ": the corner shows the background";
    const size_t mid = (size_t(h / 2) * size_t(w) + size_t(w / 2)) * c;
    EXPECT_GT(cl[mid], 200) << mode << ": the middle shows the volume (red and opaque at every value)";
  }
}

TEST(RenderCli, UnknownClassifyIsOneLineAndNoFile) {
  test::TempDir dir;
  const test::CommandResult r =
      test::runClvr({"render", "--demo", "--size", "16x16", "--classify", "cubic", "-o", dir.file("x.png")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--classify 'cubic': expected post or preintegrated"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::ifstream(dir.file("x.png")).good());
}

}  // namespace
}  // namespace clvr

namespace clvr {
namespace {

TEST(RenderCli, ACorruptBrickStopsTheRenderUnlessSkipped) {
  test::TempDir dir;
  VolumeInfo v;
  v.dims = {64, 48, 40};
  const auto bytes = sampleField(v, smoothField);
  {
    std::ofstream out(dir.file("vol.raw"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  ASSERT_EQ(test::runClvr({"convert", dir.file("vol.raw"), dir.file("vol.clvr"), "--dims", "64,48,40", "--dtype",
                           "uint8", "--brick", "16", "--levels", "0"})
                .exit_code,
            0);
  {
    // Flip one byte in the middle of bricks.bin: one brick fails its hash.
    std::fstream f(dir.file("vol.clvr") + "/bricks.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const auto size = f.tellg();
    f.seekp(size / 2);
    char c = 0;
    f.seekg(size / 2);
    f.read(&c, 1);
    c = char(c ^ 0x5a);
    f.seekp(size / 2);
    f.write(&c, 1);
  }
  const std::vector<std::string> args{"render", dir.file("vol.clvr"), "--size", "64x64", "--tf", "fire",
                                      "--device-mem", "260K"};
  std::vector<std::string> stop = args;
  stop.insert(stop.end(), {"-o", dir.file("stop.png")});
  const auto r = test::runClvr(stop);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("corrupt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bricks.bin"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("stop.png")));

  std::vector<std::string> skip = args;
  skip.insert(skip.end(), {"--skip-corrupt", "-o", dir.file("skip.png"), "--stats", dir.file("s.json")});
  const auto k = test::runClvr(skip);
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_NE(k.err.find("clvr: warning: skipped block"), std::string::npos) << k.err;
  std::ifstream in(dir.file("s.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["blocks"]["culled"]["corrupt"].get<int>(), 1);
  EXPECT_GE(j["blocks"]["rendered"].get<int>(), 1);
}

TEST(RenderCli, AVersion1StoreRendersTheSameImageWithANote) {
  test::TempDir dir;
  VolumeInfo v;
  v.dims = {64, 48, 40};
  const auto bytes = sampleField(v, smoothField);
  for (const int version : {1, 2}) {
    ConvertOptions opt{16, 2, 16u << 20};
    opt.store_version = version;
    convertToStore(MemoryRegionReader(bytes, v), dir.file("v" + std::to_string(version)), opt);
  }
  std::string err[2];
  std::vector<uint8_t> px[2];
  for (const int version : {1, 2}) {
    const std::string name = "v" + std::to_string(version);
    const auto r = test::runClvr({"render", dir.file(name), "--size", "64x64", "--tf", "fire", "--orbit", "30,20",
                                  "--device-mem", "260K", "-o", dir.file(name + ".png")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    err[version - 1] = r.err;
    int w = 0, h = 0;
    px[version - 1] = readPng(dir.file(name + ".png"), &w, &h);
    ASSERT_EQ(w, 64);
  }
  EXPECT_NE(err[0].find("clvr: note: store '" + dir.file("v1") + "' is an older format (version 1"), std::string::npos)
      << err[0];
  EXPECT_EQ(err[0].find("clvr: note:"), err[0].rfind("clvr: note:")) << "one note: " << err[0];
  EXPECT_EQ(err[1].find("clvr: note:"), std::string::npos) << err[1];
  // The same samples either way; the partitions may differ (the cost model
  // sees stored cell ranges only in version 2), so pixels agree within the
  // 8-bit rounding of float noise.
  ASSERT_EQ(px[0].size(), px[1].size());
  int worst = 0;
  for (size_t i = 0; i < px[0].size(); ++i) worst = std::max(worst, std::abs(int(px[0][i]) - int(px[1][i])));
  std::cout << "version 1 against version 2 store: max |diff| " << worst << " of 255\n";
  EXPECT_LE(worst, 1) << "the version 1 and version 2 stores render different images";
  int lit = 0;
  for (uint8_t c : px[1]) lit += c > 20;
  EXPECT_GT(lit, int(px[1].size() / 20)) << "nearly black";
}

}  // namespace
}  // namespace clvr
