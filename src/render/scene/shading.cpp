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
