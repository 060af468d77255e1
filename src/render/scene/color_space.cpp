// The colour-space conversions VTK's colour transfer function uses (sRGB
// with its gamma, D65 white), so an imported ParaView map looks as it does
// in ParaView.
#include "render/scene/color_space.h"

#include <algorithm>
#include <cmath>

namespace clvr {
namespace {

constexpr double kPi = 3.14159265358979323846;

double toLinear(double c) { return c > 0.04045 ? std::pow((c + 0.055) / 1.055, 2.4) : c / 12.92; }
double toGamma(double c) { return c > 0.0031308 ? 1.055 * std::pow(c, 1.0 / 2.4) - 0.055 : 12.92 * c; }

// D65 reference white, as vtkMath.
constexpr double kWhite[3] = {0.9505, 1.0, 1.089};

std::array<double, 3> rgbToLab(const Rgb& c) {
  const double r = toLinear(c[0]), g = toLinear(c[1]), b = toLinear(c[2]);
  const double xyz[3] = {0.4124 * r + 0.3576 * g + 0.1805 * b, 0.2126 * r + 0.7152 * g + 0.0722 * b,
                         0.0193 * r + 0.1192 * g + 0.9505 * b};
  double f[3];
  for (int i = 0; i < 3; ++i) {
    const double t = xyz[i] / kWhite[i];
    f[i] = t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0;
  }
  return {116.0 * f[1] - 16.0, 500.0 * (f[0] - f[1]), 200.0 * (f[1] - f[2])};
}

Rgb labToRgb(const std::array<double, 3>& lab) {
  const double fy = (lab[0] + 16.0) / 116.0, fx = fy + lab[1] / 500.0, fz = fy - lab[2] / 200.0;
  const auto inv = [](double f) { return f * f * f > 0.008856 ? f * f * f : (f - 16.0 / 116.0) / 7.787; };
  const double x = inv(fx) * kWhite[0], y = inv(fy) * kWhite[1], z = inv(fz) * kWhite[2];
  const double lin[3] = {3.2406 * x - 1.5372 * y - 0.4986 * z, -0.9689 * x + 1.8758 * y + 0.0415 * z,
                         0.0557 * x - 0.2040 * y + 1.0570 * z};
  Rgb out;
  for (int i = 0; i < 3; ++i) out[size_t(i)] = toGamma(lin[i]);
  return out;
}

// Msh: magnitude, saturation (angle from the L axis), hue (angle in a-b).
std::array<double, 3> labToMsh(const std::array<double, 3>& lab) {
  const double m = std::sqrt(lab[0] * lab[0] + lab[1] * lab[1] + lab[2] * lab[2]);
  const double s = m > 0.001 ? std::acos(lab[0] / m) : 0.0;
  const double h = s > 0.001 ? std::atan2(lab[2], lab[1]) : 0.0;
  return {m, s, h};
}

std::array<double, 3> mshToLab(const std::array<double, 3>& msh) {
  return {msh[0] * std::cos(msh[1]), msh[0] * std::sin(msh[1]) * std::cos(msh[2]),
          msh[0] * std::sin(msh[1]) * std::sin(msh[2])};
}

double angleDiff(double a, double b) {
  double d = std::fabs(a - b);
  while (d >= 2.0 * kPi) d -= 2.0 * kPi;
  return d > kPi ? 2.0 * kPi - d : d;
}

// An unsaturated end has no hue of its own: give it the hue that makes the
// path from the saturated end look straight (Moreland 2009, section 5).
double adjustHue(const std::array<double, 3>& msh, double unsat_m) {
  if (msh[0] >= unsat_m - 0.1) return msh[2];
  const double spin = msh[1] * std::sqrt(unsat_m * unsat_m - msh[0] * msh[0]) / (msh[0] * std::sin(msh[1]));
  return msh[2] > -0.3 * kPi ? msh[2] + spin : msh[2] - spin;
}

Rgb diverging(const Rgb& a, const Rgb& b, double t) {
  std::array<double, 3> m1 = labToMsh(rgbToLab(a)), m2 = labToMsh(rgbToLab(b));
  // Two distinct saturated ends: white in between.
  if (m1[1] > 0.05 && m2[1] > 0.05 && angleDiff(m1[2], m2[2]) > 0.33 * kPi) {
    const double mid = std::max({m1[0], m2[0], 88.0});
    if (t < 0.5) {
      m2 = {mid, 0.0, 0.0};
      t = 2.0 * t;
    } else {
      m1 = {mid, 0.0, 0.0};
      t = 2.0 * t - 1.0;
    }
  }
  if (m1[1] < 0.05 && m2[1] > 0.05) m1[2] = adjustHue(m2, m1[0]);
  else if (m2[1] < 0.05 && m1[1] > 0.05) m2[2] = adjustHue(m1, m2[0]);
  std::array<double, 3> m;
  for (size_t i = 0; i < 3; ++i) m[i] = (1.0 - t) * m1[i] + t * m2[i];
  return labToRgb(mshToLab(m));
}

std::array<double, 3> rgbToHsv(const Rgb& c) {
  const double mx = std::max({c[0], c[1], c[2]}), mn = std::min({c[0], c[1], c[2]}), d = mx - mn;
  double h = 0.0;
  if (d > 0.0) {
    if (mx == c[0]) h = (c[1] - c[2]) / d / 6.0;
    else if (mx == c[1]) h = (2.0 + (c[2] - c[0]) / d) / 6.0;
    else h = (4.0 + (c[0] - c[1]) / d) / 6.0;
    if (h < 0.0) h += 1.0;
  }
  return {h, mx > 0.0 ? d / mx : 0.0, mx};
}

Rgb hsvToRgb(const std::array<double, 3>& hsv) {
  const double h = (hsv[0] - std::floor(hsv[0])) * 6.0, s = hsv[1], v = hsv[2];
  const int i = std::min(5, int(h));
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), u = v * (1 - s * (1 - f));
  switch (i) {
    case 0: return {v, u, p};
    case 1: return {q, v, p};
    case 2: return {p, v, u};
    case 3: return {p, q, v};
    case 4: return {u, p, v};
    default: return {v, p, q};
  }
}

Rgb hsv(const Rgb& a, const Rgb& b, double t) {
  std::array<double, 3> h1 = rgbToHsv(a), h2 = rgbToHsv(b);
  // The shorter way round (VTK's HSVWrap, on by default).
  if (h2[0] - h1[0] > 0.5) h1[0] += 1.0;
  else if (h1[0] - h2[0] > 0.5) h2[0] += 1.0;
  std::array<double, 3> m;
  for (size_t i = 0; i < 3; ++i) m[i] = (1.0 - t) * h1[i] + t * h2[i];
  return hsvToRgb(m);
}

}  // namespace

Rgb interpolateColor(ColorSpace space, const Rgb& a, const Rgb& b, double t) {
  Rgb c;
  switch (space) {
    case ColorSpace::RgbLinear:
      for (size_t i = 0; i < 3; ++i) c[i] = a[i] + (b[i] - a[i]) * t;
      break;
    case ColorSpace::Step: c = t < 0.5 ? a : b; break;
    case ColorSpace::Hsv: c = hsv(a, b, t); break;
    case ColorSpace::Diverging: c = diverging(a, b, t); break;
    case ColorSpace::Lab: {
      const auto l1 = rgbToLab(a), l2 = rgbToLab(b);
      std::array<double, 3> l;
      for (size_t i = 0; i < 3; ++i) l[i] = (1.0 - t) * l1[i] + t * l2[i];
      c = labToRgb(l);
      break;
    }
  }
  for (double& v : c) v = std::clamp(v, 0.0, 1.0);
  return c;
}

}  // namespace clvr
