// Analytic checks of the renderers' integration: a constant-density box
// against Beer-Lambert in closed form and a linear ramp against its exact
// integral, the measured error against step with its fitted order, and the
// converged reference's step-halving loop.
#include <gtest/gtest.h>

#include <cmath>

#include "render/check/converged_reference.h"
#include "render/check/image_metrics.h"
#include "render/check/reference_renderer.h"
#include "support/scenes.h"

namespace clvr {
namespace {

// A 9x17x17 box (extents 8, 16, 16: its bounding sphere has radius exactly
// 12) seen along +x by an orthographic camera whose 16x16 rays all cross the
// full length L = 8. The ray plane lies 8 before the box, so for every step
// 2^-k the first and last samples fall exactly on the faces.
constexpr double kL = 8.0;
const Index3 kDims{9, 17, 17};

RenderSettings boxView() {
  RenderSettings s;
  s.width = s.height = 16;
  s.camera.eye = glm::dvec3(-100, 8, 8);
  s.camera.center = glm::dvec3(4, 8, 8);
  s.camera.up = glm::dvec3(0, 0, 1);
  s.camera.ortho_half_height = 8.0;
  return s;
}

/// Largest |alpha - expected| and |rgb - expected| over the image.
double maxError(const ImageRGBA& img, const std::array<double, 4>& expected) {
  double e = 0.0;
  for (size_t i = 0; i < img.rgba.size(); ++i) e = std::max(e, std::fabs(img.rgba[i] - expected[i % 4]));
  return e;
}

const std::vector<double> kSteps = {1.0, 0.5, 0.25, 0.125, 0.0625};

TEST(Analytic, ConstantBoxMatchesBeerLambertAtFirstOrder) {
  const double a = 0.3;
  auto src = test::indexVolume(kDims, DType::U8, 64, [](int64_t, int64_t, int64_t) { return 100.0; });
  const std::vector<float> vol = readWholeVolume(*src, 1 << 30);
  RenderSettings s = boxView();
  s.tf.points = {{0, 1, 1, 1, a}, {255, 1, 1, 1, a}};
  // a is the opacity of one unit: sigma = -ln(1 - a) / unit_distance.
  const double sigma = -std::log(1.0 - a) / s.tf.unit_distance;
  const double exact = 1.0 - std::exp(-sigma * kL);
  const std::array<double, 4> expected{exact, exact, exact, exact};

  std::vector<double> errors;
  for (const double step : kSteps) {
    s.step = step;
    const double err = maxError(renderReference(vol, src->info(), s), expected);
    // The discrete sum takes L/step + 1 samples: the optical depth of one
    // extra step, exactly.
    const double predicted = std::exp(-sigma * kL) * (1.0 - std::exp(-sigma * step));
    std::printf("  post step %-7g max error %.4g (predicted %.4g)\n", step, err, predicted);
    EXPECT_NEAR(err, predicted, 1e-5) << step;
    errors.push_back(err);
  }
  const double order = test::fittedOrder(kSteps, errors);
  std::printf("  constant box, post-classified reference: fitted order %.3f (predicted 1)\n", order);
  EXPECT_NEAR(order, 1.0, 0.1);

  const ImageRGBA conv = renderConvergedAt(vol, src->info(), s, 0.5);
  std::printf("  converged reference at step 0.5: max error %.3g\n", maxError(conv, expected));
  EXPECT_LE(maxError(conv, expected), 1e-6);
}

struct Ramp {
  // value(x) = 30 x along the ray; a linear transfer function over [0, 240].
  double a0 = 0.05, a1 = 0.5;
  std::array<double, 3> c0{1.0, 0.2, 0.0}, c1{0.0, 0.4, 1.0};

  double alphaAt(double x) const { return a0 + (a1 - a0) * x / kL; }
  /// Optical depth from 0 to x: the integral of -ln(1 - a(s)) in closed form.
  double depth(double x) const {
    const double k = (a1 - a0) / kL;
    const auto g = [](double u) { return u * std::log(u) - u; };
    return (g(1.0 - alphaAt(x)) - g(1.0 - a0)) / k;
  }
  /// The exact RGBA: alpha in closed form, colour = integral of
  /// c(s) sigma(s) exp(-depth(s)) by Simpson's rule with 20000 intervals.
  std::array<double, 4> exact() const {
    std::array<double, 4> r{0, 0, 0, 1.0 - std::exp(-depth(kL))};
    const int n = 20000;
    for (int i = 0; i <= n; ++i) {
      const double x = kL * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      const double f = -std::log(1.0 - alphaAt(x)) * std::exp(-depth(x)) * w * kL / n / 3.0;
      for (int c = 0; c < 3; ++c) r[size_t(c)] += f * (c0[size_t(c)] + (c1[size_t(c)] - c0[size_t(c)]) * x / kL);
    }
    return r;
  }
};

TEST(Analytic, LinearRampMatchesItsExactIntegral) {
  const Ramp ramp;
  auto src = test::indexVolume(kDims, DType::U8, 64, [](int64_t i, int64_t, int64_t) { return 30.0 * double(i); });
  const std::vector<float> vol = readWholeVolume(*src, 1 << 30);
  RenderSettings s = boxView();
  s.tf.points = {{0, ramp.c0[0], ramp.c0[1], ramp.c0[2], ramp.a0}, {240, ramp.c1[0], ramp.c1[1], ramp.c1[2], ramp.a1}};
  const std::array<double, 4> exact = ramp.exact();

  // Post and pre-integrated classification: each sample stands for one step
  // from the box entry to (and past) the exit, so both are first order.
  for (const Classify method : {Classify::Post, Classify::Preintegrated}) {
    s.classify = method;
    std::vector<double> errors;
    for (const double step : kSteps) {
      s.step = step;
      errors.push_back(maxError(renderReference(vol, src->info(), s), exact));
    }
    const double order = test::fittedOrder(kSteps, errors);
    std::printf("  ramp, %-14s errors", method == Classify::Post ? "post" : "preintegrated");
    for (const double e : errors) std::printf(" %.3g", e);
    std::printf("  fitted order %.3f (predicted 1)\n", order);
    EXPECT_NEAR(order, 1.0, 0.15);
    EXPECT_LE(errors.back(), 0.01);
  }

  // The converged reference's midpoint rule over the clipped ray: second order.
  std::vector<double> errors;
  const std::vector<double> steps = {1.0, 0.5, 0.25, 0.125};
  for (const double step : steps) errors.push_back(maxError(renderConvergedAt(vol, src->info(), s, step), exact));
  const double order = test::fittedOrder(steps, errors);
  std::printf("  ramp, converged reference errors %.3g %.3g %.3g %.3g  fitted order %.3f (predicted 2)\n", errors[0],
              errors[1], errors[2], errors[3], order);
  EXPECT_NEAR(order, 2.0, 0.2);
}

TEST(Analytic, PreintegrationResolvesAHighFrequencyTransferFunction) {
  // The ramp climbs 30 values per voxel; the transfer function has a narrow
  // spike every 16 values, which samples one voxel apart step over.
  auto src = test::indexVolume(kDims, DType::U8, 64, [](int64_t i, int64_t, int64_t) { return 30.0 * double(i); });
  const std::vector<float> vol = readWholeVolume(*src, 1 << 30);
  RenderSettings s = boxView();
  s.tf.points.push_back({0, 0, 0, 0, 0});
  for (double v = 8; v < 240; v += 16) {
    s.tf.points.push_back({v - 1.5, 0, 0, 0, 0});
    s.tf.points.push_back({v, 1.0, 0.8, 0.3, 0.6});
    s.tf.points.push_back({v + 1.5, 0, 0, 0, 0});
  }
  s.tf.points.push_back({240, 0, 0, 0, 0});
  const ConvergedReference conv = convergedReference(vol, src->info(), s, 1e-4, 10, 0.25);
  ASSERT_TRUE(conv.converged) << conv.last_change;
  double err[2];
  for (const double step : {1.0, 0.5}) {
    for (const Classify method : {Classify::Post, Classify::Preintegrated}) {
      s.step = step;
      s.classify = method;
      err[method == Classify::Post ? 0 : 1] = computeErrorMetrics(renderReference(vol, src->info(), s), conv.image).maxAbs();
    }
    std::printf("  spikes, step %.2g: post max error %.4f, preintegrated %.4f (converged step %.3g)\n", step, err[0],
                err[1], conv.step);
    EXPECT_LT(err[1], err[0] / 4.0) << step;
  }
}

TEST(ConvergedReference, HalvesTheStepUntilNoPixelMovesMoreThanTheTolerance) {
  auto src = test::fieldVolume("marschner-lobb", 32, DType::U8, 32);
  const std::vector<float> vol = readWholeVolume(*src, 1 << 30);
  RenderSettings s = test::baseSettings(32, 32);
  const ConvergedReference conv = convergedReference(vol, src->info(), s, 1e-4, 8);
  std::printf("  marschner-lobb 32^3: converged at step %.4g after %d halvings (last change %.3g)\n", conv.step,
              conv.halvings, conv.last_change);
  ASSERT_TRUE(conv.converged);
  EXPECT_LE(conv.last_change, 1e-4);
  EXPECT_GT(test::meanAlpha(conv.image), 0.05);
  // The float reference at the default step is close to it, but not equal.
  const ErrorMetrics m = computeErrorMetrics(renderReference(vol, src->info(), s), conv.image);
  std::printf("  default-step reference against it: %s\n", m.summary().c_str());
  EXPECT_GT(m.psnr_db, 30.0);
  EXPECT_GT(m.maxAbs(), 1e-4);
}

TEST(ImageMetrics, MeasuresKnownDifferences) {
  ImageRGBA a(2, 2), b(2, 2);
  b.at(1, 0)[2] = 0.1f;       // one channel of one pixel off by 0.1
  b.at(0, 1)[3] = 0.5f / 255;  // under the 1/255 bound
  const ErrorMetrics m = computeErrorMetrics(b, a);
  EXPECT_NEAR(m.max_abs[2], 0.1, 1e-7);
  EXPECT_NEAR(m.max_abs[3], 0.5 / 255, 1e-7);
  EXPECT_EQ(m.max_abs[0], 0.0);
  EXPECT_NEAR(m.rmse, std::sqrt((0.01 + std::pow(0.5 / 255, 2)) / 16), 1e-7);
  EXPECT_NEAR(m.psnr_db, -20 * std::log10(m.rmse), 1e-9);
  EXPECT_DOUBLE_EQ(m.frac_over_1_255, 0.25);
  EXPECT_TRUE(std::isinf(computeErrorMetrics(a, a).psnr_db));
}

}  // namespace
}  // namespace clvr
