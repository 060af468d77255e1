// The named presets: viridis, inferno and cool-warm within 1/255 of
// matplotlib's maps at entries between their knots, the older presets
// unchanged, CT presets in Hounsfield units, and --window laying a preset
// over a value range exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "render/scene/tf_presets.h"
#include "render/scene/transfer_function.h"

namespace clvr {
namespace {

struct Reference {
  int entry;  ///< of matplotlib's 256 (none of them a knot of the preset)
  double r, g, b;
};

// matplotlib 3.x's _viridis_data, _inferno_data and coolwarm (its
// LinearSegmentedColormap sampled at 256 entries).
const Reference kViridis[] = {{20, 0.283197, 0.115680, 0.436115}, {37, 0.274128, 0.199721, 0.498911},
                              {60, 0.237441, 0.305202, 0.541921}, {90, 0.182256, 0.426184, 0.557120},
                              {120, 0.137770, 0.537492, 0.554906}, {173, 0.226397, 0.728888, 0.462789},
                              {230, 0.741388, 0.873449, 0.149561}};
const Reference kInferno[] = {{20, 0.061340, 0.036590, 0.177642}, {60, 0.316282, 0.053490, 0.425116},
                              {90, 0.503493, 0.121575, 0.423356}, {120, 0.688653, 0.192239, 0.357603},
                              {173, 0.938675, 0.430091, 0.130438}, {230, 0.964394, 0.843848, 0.273391}};
const Reference kCoolWarm[] = {{20, 0.323718, 0.433158, 0.864722}, {37, 0.409611, 0.540759, 0.935545},
                               {60, 0.532568, 0.669801, 0.990393}, {90, 0.693321, 0.796314, 0.986308},
                               {120, 0.835345, 0.860514, 0.898970}, {173, 0.969192, 0.705836, 0.593704},
                               {230, 0.839365, 0.321856, 0.264924}};

template <size_t N>
double maxError(const char* name, const Reference (&ref)[N]) {
  // Over [0, 255] entry i is at value i.
  const TransferFunction tf = *presetTransferFunction(name, 0.0, 255.0, std::nullopt);
  double worst = 0.0;
  for (const Reference& e : ref) {
    const auto c = tf.evaluate(double(e.entry));
    worst = std::max({worst, std::fabs(c[0] - e.r), std::fabs(c[1] - e.g), std::fabs(c[2] - e.b)});
    EXPECT_DOUBLE_EQ(c[3], e.entry / 255.0) << name << " entry " << e.entry << ": opacity is ParaView's ramp";
  }
  std::printf("  %-9s max |preset - matplotlib| = %.3f / 255\n", name, worst * 255.0);
  return worst;
}

TEST(TfPresets, ColourMapsAreWithinOneStepOfMatplotlib) {
  EXPECT_LE(maxError("viridis", kViridis), 1.0 / 255.0);
  EXPECT_LE(maxError("inferno", kInferno), 1.0 / 255.0);
  EXPECT_LE(maxError("cool-warm", kCoolWarm), 1.0 / 255.0);
}

TEST(TfPresets, NamesAreDistinctAndTheOlderPresetsAreUnchanged) {
  const std::vector<std::string>& names = presetNames();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const char* n : {"grey", "fire", "bone", "demo", "grayscale", "viridis", "inferno", "cool-warm", "ct-bone",
                        "ct-soft-tissue"})
    EXPECT_TRUE(presetTransferFunction(n, 0, 1, std::nullopt)) << n;
  EXPECT_FALSE(presetTransferFunction("Viridis", 0, 1, std::nullopt));
  // grey over uint8 as before: black and transparent to white at half opacity.
  const TransferFunction grey = loadTransferFunction("grey", 0.0, 255.0);
  ASSERT_EQ(grey.points.size(), 2u);
  EXPECT_EQ(grey.points[0], (std::array<double, 5>{0, 0, 0, 0, 0}));
  EXPECT_EQ(grey.points[1], (std::array<double, 5>{255, 1, 1, 1, 0.5}));
  const TransferFunction bone = loadTransferFunction("bone", -32768.0, 32767.0);
  EXPECT_DOUBLE_EQ(bone.points[1][0], -32768.0 + 0.3 * 65535.0);
}

TEST(TfPresets, CtPresetsKeepHounsfieldUnitsUnlessWindowed) {
  // The data's range does not move them...
  const TransferFunction bone = *presetTransferFunction("ct-bone", -32768, 32767, std::nullopt);
  EXPECT_EQ(bone.lo(), -500.0);
  EXPECT_EQ(bone.hi(), 1300.0);
  const TransferFunction soft = *presetTransferFunction("ct-soft-tissue", 0, 255, std::nullopt);
  EXPECT_EQ(soft.lo(), -160.0);
  EXPECT_EQ(soft.hi(), 240.0);
  EXPECT_EQ(soft.evaluate(-1000.0)[3], 0.0);  // air is transparent
  // ...a window does: -500..1300 onto 0..900 halves every distance.
  const TransferFunction w = *presetTransferFunction("ct-bone", 0, 1, std::array<double, 2>{0.0, 900.0});
  const double want[] = {0.0, 325.0, 400.0, 600.0, 900.0};
  ASSERT_EQ(w.points.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(w.points[i][0], want[i]) << i;
}

TEST(TfPresets, WindowLaysAColourMapOverItsRange) {
  const TransferFunction g = loadTransferFunction("grayscale", "", std::array<double, 2>{100.0, 200.0}, 0.0, 255.0);
  EXPECT_EQ(g.points.front(), (std::array<double, 5>{100, 0, 0, 0, 0}));
  EXPECT_EQ(g.points.back(), (std::array<double, 5>{200, 1, 1, 1, 1}));
  const TransferFunction v = loadTransferFunction("viridis", "", std::array<double, 2>{-1.0, 1.0}, 0.0, 255.0);
  EXPECT_EQ(v.lo(), -1.0);
  EXPECT_EQ(v.hi(), 1.0);
}

TEST(TransferFunctionWindow, RescalesControlPointsExactly) {
  TransferFunction tf;
  tf.points = {{0, 0, 0, 0, 0}, {25, 0.2, 0.4, 0.6, 0.1}, {100, 1, 1, 1, 0.8}};
  tf.unit_distance = 2.5;
  const TransferFunction w = rescaleTransferFunction(tf, 1000.0, 1400.0);
  ASSERT_EQ(w.points.size(), 3u);
  EXPECT_EQ(w.points[0], (std::array<double, 5>{1000, 0, 0, 0, 0}));
  EXPECT_EQ(w.points[1], (std::array<double, 5>{1100, 0.2, 0.4, 0.6, 0.1}));
  EXPECT_EQ(w.points[2], (std::array<double, 5>{1400, 1, 1, 1, 0.8}));
  EXPECT_EQ(w.unit_distance, 2.5);
  // Inline and file functions go through the same rescaling.
  const TransferFunction inl =
      loadTransferFunction("[[10, 0, 0, 0, 0], [20, 1, 1, 1, 1]]", "", std::array<double, 2>{-3.0, 5.0}, 0, 255);
  EXPECT_EQ(inl.lo(), -3.0);
  EXPECT_EQ(inl.hi(), 5.0);
}

}  // namespace
}  // namespace clvr
