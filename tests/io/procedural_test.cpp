// The demo field's pruned knot distance and the parallel sampling give
// exactly what the plain loops give (the references, kept here).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "io/procedural.h"

namespace clvr {
namespace {

// demoField as first written: the knot distance over all 240 points.
double demoFieldByScan(double x, double y, double z) {
  const double pi = 3.14159265358979323846;
  double dmin = 1e9;
  for (int i = 0; i < 240; ++i) {
    const double t = 2.0 * pi * i / 240.0, rr = 0.45 + 0.2 * std::cos(3.0 * t);
    const std::array<double, 3> c{rr * std::cos(2.0 * t), rr * std::sin(2.0 * t), 0.25 * std::sin(3.0 * t)};
    dmin = std::min(dmin, (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]));
  }
  const double knot = std::exp(-dmin / (2 * 0.07 * 0.07));
  const double r = std::sqrt(x * x + y * y + z * z);
  const double shell = 0.3 * std::exp(-std::pow((r - 0.9) / 0.05, 2.0)) * (0.6 + 0.4 * std::sin(8 * x) * std::sin(8 * y));
  const double core = std::exp(-r * r / (2 * 0.12 * 0.12));
  return std::min(1.0, std::max({0.85 * knot, shell, core}));
}

TEST(Procedural, DemoFieldEqualsTheFullKnotScanBitForBit) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int near_knot = 0;
  for (int i = 0; i < 40000; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    const double a = demoField(x, y, z), b = demoFieldByScan(x, y, z);
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << x << " " << y << " " << z;
    near_knot += a > 0.5;
  }
  EXPECT_GT(near_knot, 20);  // the knot itself was sampled, not only empty space
}

TEST(Procedural, ParallelSamplingEqualsASerialLoop) {
  VolumeInfo v;
  v.dims = {23, 17, 13};
  for (const DType t : {DType::U8, DType::U16, DType::F32}) {
    v.dtype = t;
    const std::vector<std::byte> got = sampleField(v, demoField);
    std::vector<std::byte> expect;
    const auto c = [&](int64_t i, int a) { return -1.0 + 2.0 * double(i) / double(v.dims[a] - 1); };
    for (int64_t z = 0; z < v.dims[2]; ++z)
      for (int64_t y = 0; y < v.dims[1]; ++y)
        for (int64_t x = 0; x < v.dims[0]; ++x) {
          const double s = std::clamp(demoFieldByScan(c(x, 0), c(y, 1), c(z, 2)), 0.0, 1.0);
          std::byte b[4];
          if (t == DType::U8) b[0] = std::byte(uint8_t(std::lround(s * 255.0)));
          if (t == DType::U16) { const uint16_t q = uint16_t(std::lround(s * 65535.0)); std::memcpy(b, &q, 2); }
          if (t == DType::F32) { const float q = float(s); std::memcpy(b, &q, 4); }
          expect.insert(expect.end(), b, b + dtypeBytes(t));
        }
    EXPECT_TRUE(got == expect) << dtypeName(t);
  }
}

}  // namespace
}  // namespace clvr
