// Double-precision midpoint-rule ray integration and the step-halving loop.
#include "render/check/converged_reference.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "render/scene/camera.h"
#include "util/error.h"

namespace clvr {
namespace {

/// sampling.h's clvr_trilinear in double: NaN corner -> NaN; an infinite
/// corner with positive weight -> that infinity (both signs: NaN); an
/// infinite corner with zero weight does not count.
double trilinear(const double* c, const double* f) {
  const auto lerp8 = [&](const double* g) {
    const double x00 = g[0] + (g[1] - g[0]) * f[0], x10 = g[2] + (g[3] - g[2]) * f[0];
    const double x01 = g[4] + (g[5] - g[4]) * f[0], x11 = g[6] + (g[7] - g[6]) * f[0];
    const double y0 = x00 + (x10 - x00) * f[1], y1 = x01 + (x11 - x01) * f[1];
    return y0 + (y1 - y0) * f[2];
  };
  const double r = lerp8(c);
  if (std::isfinite(r)) return r;
  double g[8];
  bool pos = false, neg = false;
  for (int k = 0; k < 8; ++k) {
    g[k] = c[k];
    if (std::isnan(c[k])) return c[k];
    if (std::isinf(c[k])) {
      const bool weighted = ((k & 1) ? f[0] > 0 : f[0] < 1) && ((k & 2) ? f[1] > 0 : f[1] < 1) &&
                            ((k & 4) ? f[2] > 0 : f[2] < 1);
      pos = pos || (weighted && c[k] > 0);
      neg = neg || (weighted && c[k] < 0);
      g[k] = 0.0;
    }
  }
  if (pos && neg) return std::numeric_limits<double>::quiet_NaN();
  if (pos) return std::numeric_limits<double>::infinity();
  if (neg) return -std::numeric_limits<double>::infinity();
  return lerp8(g);
}

}  // namespace

ImageRGBA renderConvergedAt(const std::vector<float>& volume, const VolumeInfo& info, const RenderSettings& s,
                            double step) {
  CLVR_CHECK(int64_t(volume.size()) == info.voxelCount() && step > 0.0);
  const ResolvedCamera cam = resolveCamera(s.camera, info, s.width, s.height);
  const double half_h = cam.ortho() ? cam.ortho_half_height : cam.tan_half_fov;
  const glm::dvec3 right = cam.right * (half_h * cam.aspect()), up = cam.up * half_h;
  const int64_t nx = info.dims[0], ny = info.dims[1], nz = info.dims[2];
  const double hi[3] = {double(nx - 1), double(ny - 1), double(nz - 1)};
  const auto voxel = [&](int64_t x, int64_t y, int64_t z) {
    x = std::clamp<int64_t>(x, 0, nx - 1);
    y = std::clamp<int64_t>(y, 0, ny - 1);
    z = std::clamp<int64_t>(z, 0, nz - 1);
    return double(volume[size_t((z * ny + y) * nx + x)]);
  };
  const TransferFunction& tf = s.tf;

  ImageRGBA img(s.width, s.height);
  std::atomic<int> next_row{0};
  const auto worker = [&] {
    for (int py = next_row++; py < s.height; py = next_row++) {
      for (int px = 0; px < s.width; ++px) {
        const double u = (px + 0.5) / s.width * 2.0 - 1.0, v = 1.0 - (py + 0.5) / s.height * 2.0;
        glm::dvec3 wo = cam.eye, wd = cam.forward;
        if (cam.ortho()) wo += u * right + v * up;
        else wd = glm::normalize(cam.forward + u * right + v * up);
        const glm::dvec3 o = (wo - info.origin) / info.spacing, d = wd / info.spacing;
        // Clip to the box in voxel coordinates, and to t >= 0.
        double tmin = 0.0, tmax = std::numeric_limits<double>::infinity();
        bool hit = true;
        for (int a = 0; a < 3; ++a) {
          if (d[a] == 0.0) {
            hit = hit && o[a] >= 0.0 && o[a] <= hi[a];
          } else {
            double t1 = (0.0 - o[a]) / d[a], t2 = (hi[a] - o[a]) / d[a];
            if (t1 > t2) std::swap(t1, t2);
            tmin = std::max(tmin, t1);
            tmax = std::min(tmax, t2);
          }
        }
        double acc[4] = {0, 0, 0, 0};
        if (hit && tmax > tmin) {
          const int64_t m = std::max<int64_t>(1, int64_t(std::ceil((tmax - tmin) / step)));
          const double h = (tmax - tmin) / double(m);
          for (int64_t k = 0; k < m && acc[3] < 1.0 - 1e-12; ++k) {
            const glm::dvec3 x = o + (tmin + (double(k) + 0.5) * h) * d;
            double c[8], f[3];
            int64_t i0[3];
            for (int a = 0; a < 3; ++a) {
              const double fl = std::floor(x[a]);
              i0[a] = int64_t(fl);
              f[a] = x[a] - fl;
            }
            for (int q = 0; q < 8; ++q) c[q] = voxel(i0[0] + (q & 1), i0[1] + ((q >> 1) & 1), i0[2] + (q >> 2));
            const double value = trilinear(c, f);
            if (std::isnan(value)) continue;
            const auto rgba = tf.evaluate(value);
            const double alpha = 1.0 - std::pow(1.0 - rgba[3], h / tf.unit_distance);
            const double w = (1.0 - acc[3]) * alpha;
            acc[0] += w * rgba[0];
            acc[1] += w * rgba[1];
            acc[2] += w * rgba[2];
            acc[3] += w;
          }
        }
        float* p = img.at(px, py);
        for (int c = 0; c < 4; ++c) p[c] = float(acc[c]);
      }
    }
  };
  const unsigned threads = std::max(1u, std::min(std::thread::hardware_concurrency(), 16u));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return img;
}

ConvergedReference convergedReference(const std::vector<float>& volume, const VolumeInfo& info,
                                      const RenderSettings& s, double tolerance, int max_halvings,
                                      double start_step) {
  ConvergedReference r;
  r.step = start_step > 0.0 ? start_step : s.stepFor(info.spacing);
  r.image = renderConvergedAt(volume, info, s, r.step);
  while (r.halvings < max_halvings) {
    ImageRGBA finer = renderConvergedAt(volume, info, s, r.step * 0.5);
    r.last_change = maxAbsDifference(finer, r.image);
    r.image = std::move(finer);
    r.step *= 0.5;
    ++r.halvings;
    if (r.last_change <= tolerance) {
      r.converged = true;
      break;
    }
  }
  return r;
}

}  // namespace clvr
