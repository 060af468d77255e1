// Procedural fields and their sampling into a volume.
#include "io/procedural.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "util/error.h"

namespace clvr {

std::vector<std::byte> sampleField(const VolumeInfo& v, const std::function<double(double, double, double)>& f) {
  const int bpv = dtypeBytes(v.dtype);
  std::vector<std::byte> out(v.bytes());
  const auto coord = [&](int64_t i, int a) { return v.dims[a] > 1 ? -1.0 + 2.0 * double(i) / double(v.dims[a] - 1) : 0.0; };
  size_t at = 0;
  for (int64_t z = 0; z < v.dims[2]; ++z)
    for (int64_t y = 0; y < v.dims[1]; ++y)
      for (int64_t x = 0; x < v.dims[0]; ++x, at += size_t(bpv)) {
        const double s = std::clamp(f(coord(x, 0), coord(y, 1), coord(z, 2)), 0.0, 1.0);
        switch (v.dtype) {
          case DType::U8: { const uint8_t q = uint8_t(std::lround(s * 255.0)); std::memcpy(&out[at], &q, 1); break; }
          case DType::U16: { const uint16_t q = uint16_t(std::lround(s * 65535.0)); std::memcpy(&out[at], &q, 2); break; }
          case DType::I16: { const int16_t q = int16_t(std::lround(s * 65535.0 - 32768.0)); std::memcpy(&out[at], &q, 2); break; }
          case DType::F32: { const float q = float(s); std::memcpy(&out[at], &q, 4); break; }
        }
      }
  return out;
}

double marschnerLobb(double x, double y, double z) {
  const double pi = 3.14159265358979323846, fm = 6.0, alpha = 0.25;
  const double r = std::sqrt(x * x + y * y);
  const double rho_r = std::cos(2.0 * pi * fm * std::cos(pi * r / 2.0));
  return (1.0 - std::sin(pi * z / 2.0) + alpha * (1.0 + rho_r)) / (2.0 * (1.0 + alpha));
}

double smoothField(double x, double y, double z) {
  const auto blob = [](double dx, double dy, double dz, double s) { return std::exp(-(dx * dx + dy * dy + dz * dz) / (2 * s * s)); };
  const double r = std::sqrt(x * x + y * y + z * z);
  const double shell = 0.35 * std::exp(-std::pow((r - 0.8) / 0.08, 2.0));
  return std::min(1.0, 0.9 * blob(x - 0.3, y + 0.1, z, 0.25) + 0.7 * blob(x + 0.35, y - 0.2, z + 0.15, 0.2) + shell);
}

double demoField(double x, double y, double z) {
  const double pi = 3.14159265358979323846;
  // A (2,3) torus knot as 240 points along its curve, computed once.
  static const std::vector<std::array<double, 3>> knot_points = [pi] {
    std::vector<std::array<double, 3>> p;
    for (int i = 0; i < 240; ++i) {
      const double t = 2.0 * pi * i / 240.0, rr = 0.45 + 0.2 * std::cos(3.0 * t);
      p.push_back({rr * std::cos(2.0 * t), rr * std::sin(2.0 * t), 0.25 * std::sin(3.0 * t)});
    }
    return p;
  }();
  double dmin = 1e9;
  for (const auto& c : knot_points)
    dmin = std::min(dmin, (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]));
  const double knot = std::exp(-dmin / (2 * 0.07 * 0.07));
  const double r = std::sqrt(x * x + y * y + z * z);
  const double shell = 0.3 * std::exp(-std::pow((r - 0.9) / 0.05, 2.0)) * (0.6 + 0.4 * std::sin(8 * x) * std::sin(8 * y));
  const double core = std::exp(-r * r / (2 * 0.12 * 0.12));
  return std::min(1.0, std::max({0.85 * knot, shell, core}));
}

std::function<double(double, double, double)> namedField(const std::string& name) {
  if (name == "demo") return demoField;
  if (name == "marschner-lobb") return marschnerLobb;
  if (name == "smooth") return smoothField;
  throw InputError(fmt("unknown procedural volume '", name, "' (expected demo, marschner-lobb or smooth)"));
}

}  // namespace clvr
