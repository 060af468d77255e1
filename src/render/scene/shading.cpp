// The host side of shading and iso mode.
#include "render/scene/shading.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace clvr {

ClvrShade shadeParams(const RenderSettings& s, const VolumeInfo& v) {
  ClvrShade sh{};
  sh.spacing = {float(v.spacing.x), float(v.spacing.y), float(v.spacing.z), 0.0f};
  sh.box_hi = {float(v.dims[0] - 1), float(v.dims[1] - 1), float(v.dims[2] - 1), 0.0f};
  sh.material = {s.material.ka, s.material.kd, s.material.ks, s.material.p};
  glm::dvec3 rgb(1.0);
  if (s.iso_color) {
    rgb = *s.iso_color;
  } else if (!s.tf.points.empty() && !std::isnan(s.iso)) {
    const std::array<double, 4> c = s.tf.evaluate(s.iso);
    rgb = glm::dvec3(c[0], c[1], c[2]);
  }
  sh.iso_rgb = {float(rgb.x), float(rgb.y), float(rgb.z), 1.0f};
  sh.iso = std::isnan(s.iso) ? 0.0f : float(s.iso);
  return sh;
}

bool readsGradient(const RenderSettings& s) { return s.shading || s.mode == RenderMode::Iso; }

std::string shadingDefines(const RenderSettings& s) {
  std::string d;
  if (s.mode == RenderMode::Iso) d += " -DCLVR_MODE_ISO";
  if (s.mode == RenderMode::Iso && s.iso_out) d += fmt(" -DCLVR_ISO_OUT=", s.iso_out);
  else if (s.shading) d += " -DCLVR_SHADING";
  return d;
}

void checkGhostsForGradient(const RenderSettings& s, const std::vector<const BrickSource*>& levels) {
  if (!readsGradient(s)) return;
  for (const BrickSource* l : levels)
    if (l->ghost() < 2 && l->brickCount() > 1)
      throw InputError(fmt(s.mode == RenderMode::Iso ? "--mode iso" : "--shading", ": ", l->describe(), " stores ",
                           l->ghost(), " ghost voxel", l->ghost() == 1 ? "" : "s",
                           " per face; the gradient's stencil needs 2 (convert it again with --ghost 2)"));
}

bool brickExcludesIso(const BrickInfo& b, double iso) { return b.has_range && rangeExcludesIso(b.vmin, b.vmax, iso); }

std::vector<uint8_t> isoExcludedBricks(const BrickSource& src, double iso, int coarsest_level) {
  const Index3 grid = src.brickGrid();
  const size_t n = size_t(src.brickCount());
  // Each brick's range, NaN where it has none (which then spreads through
  // the min and max below and keeps every brick in reach).
  std::vector<float> lo(n), hi(n);
  for (size_t i = 0; i < n; ++i) {
    const BrickInfo& b = src.brick(int64_t(i));
    lo[i] = b.has_range ? b.vmin : NAN;
    hi[i] = b.has_range ? b.vmax : NAN;
  }
  const int64_t reach = coarsest_level > 0 ? int64_t(2) << coarsest_level : 0;  // level-0 voxels
  const int64_t r = (reach + src.brickSize() - 1) / src.brickSize();             // bricks
  // The union over the (2r+1)^3 bricks round each: three passes of a 1D window.
  const auto nanMin = [](float a, float b) { return std::isnan(a) || std::isnan(b) ? NAN : std::min(a, b); };
  const auto nanMax = [](float a, float b) { return std::isnan(a) || std::isnan(b) ? NAN : std::max(a, b); };
  for (int a = 0; a < 3 && r > 0; ++a) {
    const int64_t stride = a == 0 ? 1 : a == 1 ? grid[0] : grid[0] * grid[1];
    std::vector<float> lo2(lo), hi2(hi);
    for (size_t i = 0; i < n; ++i) {
      const int64_t at = (int64_t(i) / stride) % grid[a];
      for (int64_t d = std::max(-r, -at); d <= std::min(r, grid[a] - 1 - at); ++d) {
        const size_t j = size_t(int64_t(i) + d * stride);
        lo2[i] = nanMin(lo2[i], lo[j]), hi2[i] = nanMax(hi2[i], hi[j]);
      }
    }
    lo.swap(lo2), hi.swap(hi2);
  }
  std::vector<uint8_t> out(n, 0);
  for (size_t i = 0; i < n; ++i) out[i] = !std::isnan(lo[i]) && rangeExcludesIso(lo[i], hi[i], iso) ? 1 : 0;
  return out;
}

bool rangeExcludesIso(float lo, float hi, double iso) {
  if (lo > hi) return true;
  // The kernels compare float(iso). Float rounding may carry an interpolant
  // of huge float corners a few ulps past them, hence the margin.
  const double v = double(float(iso));
  const double margin = (std::fabs(double(lo)) + std::fabs(double(hi))) * 1e-6;
  return v < double(lo) - margin || v > double(hi) + margin;
}

double maxIsoStep(const glm::dvec3& spacing) { return 0.99 * std::min({spacing.x, spacing.y, spacing.z}); }

void checkIsoStep(const RenderSettings& s, const glm::dvec3& spacing) {
  if (s.mode != RenderMode::Iso) return;
  const double step = s.stepFor(spacing), most = maxIsoStep(spacing);
  if (step > most)
    throw InputError(fmt("--step ", step, ": --mode iso needs a step of at most 0.99 * min(spacing) = ", most,
                         " (a longer segment would leave its block's ghost voxels)"));
}

}  // namespace clvr
