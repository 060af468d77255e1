// Procedural fields and their sampling into a volume.
#include "io/procedural.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>
#include <atomic>

#include "util/error.h"

namespace clvr {

namespace {

// Samples slice z of `f` into its place in `out`.
template <typename Coord>
void sampleSlice(const VolumeInfo& v, const std::function<double(double, double, double)>& f, const Coord& coord,
                 int64_t z, std::byte* out) {
  const int bpv = dtypeBytes(v.dtype);
  size_t at = size_t(z * v.dims[1] * v.dims[0]) * size_t(bpv);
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
}

}  // namespace

std::vector<std::byte> sampleField(const VolumeInfo& v, const std::function<double(double, double, double)>& f) {
  std::vector<std::byte> out(v.bytes());
  const auto coord = [&](int64_t i, int a) { return v.dims[a] > 1 ? -1.0 + 2.0 * double(i) / double(v.dims[a] - 1) : 0.0; };
  // Slices in parallel (the demo volume is on every `--demo` run's start-up
  // path); each sample is computed alone, so the result does not depend on
  // the thread count. `f` must be safe to call from several threads.
  std::atomic<int64_t> next{0};
  const auto slices = [&] {
    for (int64_t z; (z = next++) < v.dims[2];) sampleSlice(v, f, coord, z, out.data());
  };
  const unsigned threads = unsigned(std::clamp<int64_t>(std::thread::hardware_concurrency(), 1, std::min<int64_t>(16, v.dims[2])));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(slices);
  slices();
  for (auto& t : pool) t.join();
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

namespace {

// The smallest squared distance from (x, y, z) to `points`, exactly as the
// plain loop over all of them computes it, but skipping runs of kRun
// consecutive points whose bounding box is no nearer than the best so far.
// The skip is exact in floating point: a box's axis gap is at most every
// point's axis distance, rounding is monotonic, and the sums are formed in
// the same order, so no skipped point's computed distance is below the box's.
double knotDistance2(double x, double y, double z) {
  constexpr size_t kRun = 12;
  // A (2,3) torus knot as 240 points along its curve, computed once.
  static const std::vector<std::array<double, 3>> points = [] {
    const double pi = 3.14159265358979323846;
    std::vector<std::array<double, 3>> p;
    for (int i = 0; i < 240; ++i) {
      const double t = 2.0 * pi * i / 240.0, rr = 0.45 + 0.2 * std::cos(3.0 * t);
      p.push_back({rr * std::cos(2.0 * t), rr * std::sin(2.0 * t), 0.25 * std::sin(3.0 * t)});
    }
    return p;
  }();
  struct Box {
    double lo[3], hi[3];
  };
  static const std::vector<Box> boxes = [] {
    std::vector<Box> b;
    for (size_t i = 0; i < points.size(); i += kRun) {
      Box box{{1e9, 1e9, 1e9}, {-1e9, -1e9, -1e9}};
      for (size_t k = i; k < std::min(points.size(), i + kRun); ++k)
        for (int a = 0; a < 3; ++a) {
          box.lo[a] = std::min(box.lo[a], points[k][size_t(a)]);
          box.hi[a] = std::max(box.hi[a], points[k][size_t(a)]);
        }
      b.push_back(box);
    }
    return b;
  }();
  // Start with the run that held the previous sample's nearest point (the
  // next sample is its neighbour), then visit only runs whose box is nearer
  // than the best distance so far. Which run comes first changes the work,
  // never the result: the minimum of the same computed values.
  thread_local size_t last = 0;
  const double q[3] = {x, y, z};
  double dmin = 1e9;
  size_t best = last;
  const auto scan = [&](size_t r) {
    for (size_t k = r * kRun; k < std::min(points.size(), (r + 1) * kRun); ++k) {
      const auto& c = points[k];
      const double d = (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]);
      if (d < dmin) dmin = d, best = r;
    }
  };
  scan(last);
  for (size_t r = 0; r < boxes.size(); ++r) {
    if (r == last) continue;
    double g[3];
    for (int a = 0; a < 3; ++a) g[a] = std::max({0.0, boxes[r].lo[a] - q[a], q[a] - boxes[r].hi[a]});
    if (g[0] * g[0] + g[1] * g[1] + g[2] * g[2] < dmin) scan(r);
  }
  last = best;
  return dmin;
}

}  // namespace

double demoField(double x, double y, double z) {
  const double dmin = knotDistance2(x, y, z);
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
