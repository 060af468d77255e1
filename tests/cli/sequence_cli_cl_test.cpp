// `clvr render --frames N` and `--camera-path FILE`: frames named
// NAME_0000.EXT..., one stats object with a `frames` array, later frames of a
// turntable that fits the budgets read and upload nothing, and a bad path is
// one error line that leaves no file behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/run_clvr.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

TEST(SequenceCli, TurntableWritesNumberedFramesAndPerFrameStats) {
  test::TempDir dir;
  const test::CommandResult r = test::runClvr({"render", "--demo", "--size", "48x48", "--frames", "3", "-o",
                                               dir.file("turn.png"), "--stats", dir.file("stats.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"turn_0000.png", "turn_0001.png", "turn_0002.png"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(f))) << f;
  EXPECT_FALSE(std::filesystem::exists(dir.file("turn.png")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("turn_0003.png")));
  std::ifstream in(dir.file("stats.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["frames"].size(), 3u);
  uint64_t read = 0;
  for (const auto& f : j["frames"]) read += f["bytes_read"].get<uint64_t>();
  EXPECT_EQ(j["bytes_read"].get<uint64_t>(), read);
  EXPECT_GT(j["frames"][0]["bytes_read"].get<uint64_t>(), 0u);
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(j["frames"][k]["bytes_read"].get<uint64_t>(), 0u) << k;
    EXPECT_EQ(j["frames"][k]["bytes_uploaded"].get<uint64_t>(), 0u) << k;
    EXPECT_GT(j["frames"][k]["samples"].get<uint64_t>(), 0u) << k;
  }
}

TEST(SequenceCli, CameraPathRendersItsFrames) {
  test::TempDir dir;
  std::ofstream(dir.file("path.json")) << R"({"keyframes": [{"orbit": [0, 20, 3]}, {"orbit": [60, 40, 2.5]}], "frames": 2})";
  const test::CommandResult r = test::runClvr(
      {"render", "--demo", "--size", "32x32", "--camera-path", dir.file("path.json"), "-o", dir.file("p.exr")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("p_0000.exr")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("p_0001.exr")));
}

TEST(SequenceCli, BadCameraPathsAreOneLineAndLeaveNothing) {
  test::TempDir dir;
  std::ofstream(dir.file("mixed.json")) << R"({"keyframes": [{"orbit": [0, 20, 3]}, {"eye": [1,1,1], "center": [0,0,0], "up": [0,0,1]}]})";
  std::ofstream(dir.file("trunc.json")) << R"({"keyframes": [{"orbit": [0, 20)";
  const std::vector<std::vector<std::string>> cases = {
      {"--camera-path", dir.file("mixed.json")},
      {"--camera-path", dir.file("trunc.json")},
      {"--camera-path", dir.file("missing.json")},
      {"--frames", "0"},
      {"--frames", "3", "--eye", "300,0,0"},
      {"--frames", "3", "--camera-path", dir.file("mixed.json")},
  };
  for (const auto& extra : cases) {
    std::vector<std::string> args = {"render", "--demo", "--size", "16x16", "-o", dir.file("bad.png")};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CommandResult r = test::runClvr(args);
    EXPECT_NE(r.exit_code, 0) << extra[0];
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("clvr: error: ", 0), 0u) << r.err;
    size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
      files += e.path().extension() == ".png" ? 1 : 0;
    EXPECT_EQ(files, 0u) << r.err;
  }
}

}  // namespace
}  // namespace clvr
