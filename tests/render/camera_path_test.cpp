// Sequences: turntable azimuths, keyframe paths interpolated linearly, their
// bad inputs (one message naming the file and the problem), frame names, and
// the stats of a sequence.
#include <gtest/gtest.h>

#include <fstream>

#include "render/scene/camera_path.h"
#include "render/render_stats.h"
#include "support/temp_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

using nlohmann::json;

std::string messageOf(const json& path) {
  try {
    parseCameraPath(path, "--camera-path p.json", CameraSpec{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraPath, TurntableStepsTheAzimuth) {
  CameraSpec base;
  base.azimuth = 10, base.elevation = 25, base.distance = 2.5;
  const auto cams = turntable(base, 8);
  ASSERT_EQ(cams.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    EXPECT_DOUBLE_EQ(cams[size_t(k)].azimuth, 10.0 + k * 45.0);
    EXPECT_EQ(cams[size_t(k)].elevation, 25.0);
    EXPECT_EQ(cams[size_t(k)].distance, 2.5);
  }
  EXPECT_THROW(turntable(base, 0), InputError);
  base.eye = glm::dvec3(1, 2, 3);
  EXPECT_THROW(turntable(base, 4), InputError);
}

TEST(CameraPath, OrbitKeyframesInterpolateLinearly) {
  const json p = json::parse(R"({"keyframes": [{"orbit": [0, 10, 3]}, {"orbit": [90, 30, 2]}], "frames": 5})");
  CameraSpec base;
  base.fov = 40;
  const auto cams = parseCameraPath(p, "p", base);
  ASSERT_EQ(cams.size(), 5u);
  const double az[] = {0, 22.5, 45, 67.5, 90}, el[] = {10, 15, 20, 25, 30}, dist[] = {3, 2.75, 2.5, 2.25, 2};
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(cams[k].azimuth, az[k]);
    EXPECT_DOUBLE_EQ(cams[k].elevation, el[k]);
    EXPECT_DOUBLE_EQ(cams[k].distance, dist[k]);
    EXPECT_FALSE(cams[k].eye.has_value());
    EXPECT_EQ(cams[k].fov, 40.0);
  }
}

TEST(CameraPath, LookAtKeyframesDefaultToOneFrameEach) {
  const json p = json::parse(R"({"keyframes": [
      {"eye": [0, 0, 10], "center": [0, 0, 0], "up": [0, 1, 0]},
      {"eye": [10, 0, 0], "center": [1, 1, 1], "up": [0, 0, 1]},
      {"eye": [0, 10, 0], "center": [2, 2, 2], "up": [0, 0, 1]}]})");
  const auto cams = parseCameraPath(p, "p", CameraSpec{});
  ASSERT_EQ(cams.size(), 3u);
  EXPECT_EQ(*cams[1].eye, glm::dvec3(10, 0, 0));
  EXPECT_EQ(*cams[2].center, glm::dvec3(2, 2, 2));
  const auto mid = parseCameraPath(json::parse(R"({"keyframes": [
      {"eye": [0, 0, 10], "center": [0, 0, 0], "up": [0, 1, 0]},
      {"eye": [10, 0, 0], "center": [2, 4, 6], "up": [0, 1, 0]}], "frames": 3})"), "p", CameraSpec{});
  EXPECT_EQ(*mid[1].eye, glm::dvec3(5, 0, 5));
  EXPECT_EQ(*mid[1].center, glm::dvec3(1, 2, 3));
}

TEST(CameraPath, BadPathsAreOneClearMessage) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({})", "keyframes"},
      {R"({"keyframes": []})", "keyframes"},
      {R"({"keyframes": [{"orbit": [0, 10]}]})", "orbit"},
      {R"({"keyframes": [{"orbit": [0, 10, "x"]}]})", "finite numbers"},
      {R"({"keyframes": [{"orbit": [0, 10, 0]}]})", "positive"},
      {R"({"keyframes": [{"orbit": [0, 10, 3]}, {"eye": [1, 1, 1], "center": [0, 0, 0], "up": [0, 0, 1]}]})", "mixes"},
      {R"({"keyframes": [{"eye": [1, 1, 1], "center": [0, 0, 0]}]})", "'up'"},
      {R"({"keyframes": [{"orbit": [0, 10, 3]}], "frames": 0})", "frames"},
      {R"({"keyframes": [{"orbit": [0, 10, 3]}], "frame": 3})", "unknown field 'frame'"},
      {R"({"keyframes": [3]})", "expected an object"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string msg = messageOf(json::parse(text));
    EXPECT_NE(msg.find("--camera-path p.json"), std::string::npos) << text << ": " << msg;
    EXPECT_NE(msg.find(expected), std::string::npos) << text << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  test::TempDir dir;
  std::ofstream(dir.file("bad.json")) << "{\"keyframes\": [";
  EXPECT_THROW(loadCameraPath(dir.file("bad.json"), CameraSpec{}), InputError);
  EXPECT_THROW(loadCameraPath(dir.file("missing.json"), CameraSpec{}), InputError);
}

TEST(CameraPath, FrameNamesFollowTheConvention) {
  EXPECT_EQ(sequenceFrameName("out.png", 0), "out_0000.png");
  EXPECT_EQ(sequenceFrameName("dir/a.b.exr", 12), "dir/a.b_0012.exr");
  EXPECT_EQ(sequenceFrameName("x.tif", 12345), "x_12345.tif");
}

TEST(SequenceStats, TopLevelSumsTheFramesAndKeepsEach) {
  RenderStats a, b;
  a.total_s = 1.5, b.total_s = 0.5;
  a.bytes_read = 100, b.bytes_read = 0;
  a.bytes_uploaded = 80;
  a.blocks_rendered = 3, b.blocks_rendered = 2;
  a.blocks_culled["occluded"] = 1, b.blocks_culled["occluded"] = 2;
  a.host_mem_peak = 10, b.host_mem_peak = 12;
  a.read_threads = 2, b.read_threads = 1;
  const json j = sequenceJson({a, b});
  EXPECT_DOUBLE_EQ(j["time_s"]["total"].get<double>(), 2.0);
  EXPECT_EQ(j["bytes_read"].get<uint64_t>(), 100u);
  EXPECT_EQ(j["bytes_uploaded"].get<uint64_t>(), 80u);
  EXPECT_EQ(j["blocks"]["rendered"].get<int>(), 5);
  EXPECT_EQ(j["blocks"]["culled"]["occluded"].get<int>(), 3);
  EXPECT_EQ(j["host_mem_peak"].get<uint64_t>(), 12u);
  EXPECT_EQ(j["cost"]["read_ahead_threads"].get<int>(), 2) << "the most any frame read with";
  ASSERT_EQ(j["frames"].size(), 2u);
  EXPECT_EQ(j["frames"][1]["bytes_read"].get<uint64_t>(), 0u);
  EXPECT_DOUBLE_EQ(j["frames"][0]["time_s"]["total"].get<double>(), 1.5);
}

}  // namespace
}  // namespace clvr
