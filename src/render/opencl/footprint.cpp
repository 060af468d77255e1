// Projecting world boxes to pixel rectangles (perspective with near-plane
// clipping, or parallel).
#include "render/opencl/footprint.h"

#include <algorithm>
#include <cmath>

namespace clvr {

ProjectedRect projectBox(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi) {
  const int W = cam.width, H = cam.height;
  ProjectedRect r{1e300, 1e300, -1e300, -1e300, false, false};
  const double half_h = cam.ortho() ? cam.ortho_half_height : cam.tan_half_fov;
  const double half_w = half_h * cam.aspect();
  const double scale = std::max(glm::length(hi - lo), 1e-30);
  // Invert u = ((px+0.5)/W*2-1)*half_w and v = (1-(py+0.5)/H*2)*half_h for a
  // point with camera coordinates (u, v) on the image plane.
  const auto add = [&](double u, double w) {
    const double px = (u / half_w + 1.0) * 0.5 * W - 0.5;
    const double py = (1.0 - w / half_h) * 0.5 * H - 0.5;
    r.x0 = std::min(r.x0, px);
    r.x1 = std::max(r.x1, px);
    r.y0 = std::min(r.y0, py);
    r.y1 = std::max(r.y1, py);
  };
  glm::dvec3 corner[8];
  double depth[8];
  for (int k = 0; k < 8; ++k) {
    corner[k] = glm::dvec3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z) - cam.eye;
    depth[k] = glm::dot(corner[k], cam.forward);
  }
  if (cam.ortho()) {
    for (const auto& c : corner) add(glm::dot(c, cam.right), glm::dot(c, cam.up));
    r.visible = true;
    return r;
  }
  const glm::dvec3 rel_lo = lo - cam.eye, rel_hi = hi - cam.eye;
  const double m = 1e-9 * scale;
  if (rel_lo.x <= m && rel_lo.y <= m && rel_lo.z <= m && rel_hi.x >= -m && rel_hi.y >= -m && rel_hi.z >= -m) {
    r = ProjectedRect{-0.5, -0.5, W - 0.5, H - 0.5, true, true};  // rays start inside the box
    return r;
  }
  // The box's part in front of the near plane z = near is convex; its
  // vertices are the corners in front and the edges' crossings of the plane.
  const double near = 1e-7 * scale;
  const auto project = [&](const glm::dvec3& c, double z) { add(glm::dot(c, cam.right) / z, glm::dot(c, cam.up) / z); };
  for (int k = 0; k < 8; ++k) {
    if (depth[k] >= near) {
      project(corner[k], depth[k]);
      r.visible = true;
    }
    for (int bit = 1; bit < 8; bit <<= 1) {
      const int j = k | bit;
      if (j == k || (depth[k] >= near) == (depth[j] >= near)) continue;
      const double f = (near - depth[k]) / (depth[j] - depth[k]);
      project(corner[k] + f * (corner[j] - corner[k]), near);
    }
  }
  return r;
}

Footprint blockFootprint(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi) {
  const ProjectedRect r = projectBox(cam, lo, hi);
  if (r.inside) return Footprint{0, 0, cam.width, cam.height};
  if (!r.visible) return Footprint{};  // wholly behind the eye
  // Pixels whose centres fall inside the projected box, widened by a hundredth
  // of a pixel for the rounding of float rays (much less than that here).
  constexpr double eps = 0.01;
  const double x0 = std::max(0.0, std::ceil(r.x0 - eps)), x1 = std::min(double(cam.width - 1), std::floor(r.x1 + eps));
  const double y0 = std::max(0.0, std::ceil(r.y0 - eps)), y1 = std::min(double(cam.height - 1), std::floor(r.y1 + eps));
  if (x0 > x1 || y0 > y1) return Footprint{};
  return Footprint{int(x0), int(y0), int(x1 - x0) + 1, int(y1 - y0) + 1};
}

}  // namespace clvr
