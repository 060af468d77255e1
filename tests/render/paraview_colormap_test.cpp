// ParaView colour-map files: exact control points from RGBPoints and Points,
// ParaView's default opacity ramp, entry selection by --tf-name, --window
// rescaling, the Diverging space against Moreland's published map, and
// one-line errors for bad files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/scene/paraview_colormap.h"
#include "render/scene/transfer_function.h"
#include "support/expect_throw.h"
#include "support/temp_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

using P = std::array<double, 5>;

const char* kTwoMaps = R"([
  {"Name": "Ramp", "ColorSpace": "RGB", "NanColor": [1, 1, 0],
   "RGBPoints": [0, 0, 0, 0, 100, 1, 0.5, 0.25, 200, 1, 1, 1],
   "Points": [0, 0, 0.5, 0, 150, 0.5, 0.5, 0, 200, 1, 0.5, 0]},
  {"Name": "Plain", "RGBPoints": [-1, 0, 0, 1, 1, 1, 0, 0]}
])";

TEST(ParaViewColorMap, ImportsRgbAndOpacityPointsExactly) {
  const TransferFunction tf = parseParaViewColorMap(kTwoMaps, "maps.json", "Ramp");
  // Every RGB and opacity node is a control point; each takes the other's value there.
  ASSERT_EQ(tf.points.size(), 4u);
  EXPECT_EQ(tf.points[0], (P{0, 0, 0, 0, 0}));
  EXPECT_EQ(tf.points[1], (P{100, 1, 0.5, 0.25, 0.5 * 100.0 / 150.0}));
  EXPECT_EQ(tf.points[2], (P{150, 1, 0.75, 0.625, 0.5}));
  EXPECT_EQ(tf.points[3], (P{200, 1, 1, 1, 1}));
}

TEST(ParaViewColorMap, WithoutPointsTheOpacityIsParaViewsRamp) {
  const TransferFunction tf = parseParaViewColorMap(kTwoMaps, "maps.json", "Plain");
  ASSERT_EQ(tf.points.size(), 2u);
  EXPECT_EQ(tf.points[0], (P{-1, 0, 0, 1, 0}));
  EXPECT_EQ(tf.points[1], (P{1, 1, 0, 0, 1}));
  EXPECT_DOUBLE_EQ(tf.evaluate(0.0)[3], 0.5);
}

TEST(ParaViewColorMap, OneMapNeedsNoNameAndAWindowRescalesIt) {
  test::TempDir dir;
  const std::string file = dir.file("one.json");
  test::writeTextFile(file, R"([{"Name": "Plain", "RGBPoints": [-1, 0, 0, 1, 0, 1, 1, 1, 1, 1, 0, 0]}])");
  const TransferFunction as_is = loadTransferFunction(file, 0, 255);
  EXPECT_EQ(as_is.lo(), -1.0);  // data units, as ParaView stores them
  EXPECT_EQ(as_is.hi(), 1.0);
  const TransferFunction w = loadTransferFunction(file, "", std::array<double, 2>{0.0, 255.0}, 0, 255);
  ASSERT_EQ(w.points.size(), 3u);
  EXPECT_EQ(w.points[0], (P{0, 0, 0, 1, 0}));
  EXPECT_EQ(w.points[1], (P{127.5, 1, 1, 1, 0.5}));
  EXPECT_EQ(w.points[2], (P{255, 1, 0, 0, 1}));
  // One map on its own, outside an array, reads the same.
  const std::string single = dir.file("single.json");
  test::writeTextFile(single, R"({"Name": "Plain", "RGBPoints": [-1, 0, 0, 1, 0, 1, 1, 1, 1, 1, 0, 0]})");
  EXPECT_EQ(loadTransferFunction(single, 0, 255).points, as_is.points);
  // By name through the same loader, from a file of several.
  const std::string two = dir.file("two.json");
  test::writeTextFile(two, kTwoMaps);
  EXPECT_EQ(loadTransferFunction(two, "Plain", std::nullopt, 0, 255).points, parseParaViewColorMap(kTwoMaps, "x", "Plain").points);
}

TEST(ParaViewColorMap, DivergingCoolToWarmIsMorelandsMap) {
  // ParaView's "Cool to Warm" (ColorMaps.json), interpolated in Msh, against
  // matplotlib's coolwarm (Moreland's table) at entries i / 255.
  const char* cool_warm = R"([{"Name": "Cool to Warm", "ColorSpace": "Diverging", "RGBPoints": [
      0, 0.23137254902, 0.298039215686, 0.752941176471, 0.5, 0.865, 0.865, 0.865,
      1, 0.705882352941, 0.0156862745098, 0.149019607843]}])";
  const TransferFunction tf = parseParaViewColorMap(cool_warm, "cw.json", "");
  const double ref[][4] = {{37, 0.409611, 0.540759, 0.935545}, {60, 0.532568, 0.669801, 0.990393},
                           {90, 0.693321, 0.796314, 0.986308}, {173, 0.969192, 0.705836, 0.593704},
                           {230, 0.839365, 0.321856, 0.264924}};
  double worst = 0.0;
  for (const auto& e : ref) {
    const auto c = tf.evaluate(e[0] / 255.0);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(c[size_t(k)] - e[k + 1]));
  }
  std::printf("  Cool to Warm (Diverging) max |import - Moreland| = %.3f / 255\n", worst * 255.0);
  EXPECT_LE(worst, 1.0 / 255.0);
}

TEST(ParaViewColorMap, OpacitySharpnessOneIsAStep) {
  const TransferFunction tf = parseParaViewColorMap(
      R"([{"Name": "s", "RGBPoints": [0, 1, 1, 1, 100, 1, 1, 1], "Points": [0, 0, 0.5, 1, 100, 1, 0.5, 0]}])", "s.json",
      "");
  EXPECT_EQ(tf.evaluate(40.0)[3], 0.0);
  EXPECT_EQ(tf.evaluate(60.0)[3], 1.0);
}

TEST(ParaViewColorMap, BadFilesAreOneLineErrors) {
  const auto message = [](const std::string& text, const std::string& name) {
    return test::messageOf<InputError>([&] { parseParaViewColorMap(text, "cm.json", name); });
  };
  const auto one_line = [](const std::string& m) { return m.find('\n') == std::string::npos && !m.empty(); };
  std::string m = message(R"([{"Name": "Cats", "IndexedColors": [1, 0, 0]}])", "");
  EXPECT_NE(m.find("'Cats' has no RGBPoints"), std::string::npos) << m;
  EXPECT_TRUE(one_line(m)) << m;
  m = message(kTwoMaps, "Viridis");
  EXPECT_NE(m.find("--tf-name 'Viridis': no such colour map in cm.json (Ramp, Plain)"), std::string::npos) << m;
  EXPECT_TRUE(one_line(m)) << m;
  m = message(kTwoMaps, "");
  EXPECT_NE(m.find("holds 2 colour maps; pick one with --tf-name (Ramp, Plain)"), std::string::npos) << m;
  m = message(R"([{"Name": "x", "RGBPoints": [0, 0, 0]}])", "");
  EXPECT_NE(m.find("RGBPoints must be a flat list [x, r, g, b, ...]"), std::string::npos) << m;
  m = message(R"([{"Name": "x", "RGBPoints": [0, 0, 0, 2]}])", "");
  EXPECT_NE(m.find("expected a value in [0, 1]"), std::string::npos) << m;
  m = message(R"([{"Name": "x", "ColorSpace": "CMYK", "RGBPoints": [0, 0, 0, 1]}])", "");
  EXPECT_NE(m.find("ColorSpace 'CMYK'"), std::string::npos) << m;
  m = message(R"([{"Name": "x", "RGBPoints": [0, 0, 0, 1,]}])", "");
  EXPECT_NE(m.find("cm.json: not valid JSON"), std::string::npos) << m;
  EXPECT_TRUE(one_line(m)) << m;
  // --tf-name on something that is not a ParaView file.
  m = test::messageOf<InputError>([] { loadTransferFunction("grey", "Ramp", std::nullopt, 0, 255); });
  EXPECT_NE(m.find("--tf-name 'Ramp'"), std::string::npos) << m;
  m = test::messageOf<InputError>([] { loadTransferFunction("{\"points\": [[0, 0, 0, 0, 0]]}", "Ramp", std::nullopt, 0, 255); });
  EXPECT_NE(m.find("not a ParaView colour-map file"), std::string::npos) << m;
}

}  // namespace
}  // namespace clvr
