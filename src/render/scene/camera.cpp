// Camera resolution: orbit and look-at, perspective and orthographic.
#include "render/scene/camera.h"

#include <cmath>

#include "util/error.h"

namespace clvr {

ResolvedCamera resolveCamera(const CameraSpec& spec, const VolumeInfo& v, int width, int height) {
  if (width <= 0 || height <= 0) throw InputError(fmt("--size ", width, "x", height, ": expected positive sizes"));
  if (!(spec.fov > 0.0 && spec.fov < 180.0))
    throw InputError(fmt("--fov ", spec.fov, ": expected an angle in (0, 180) degrees"));
  const glm::dvec3 c = 0.5 * (v.boxLo() + v.boxHi());
  const double radius = std::max(0.5 * glm::length(v.boxHi() - v.boxLo()), 1e-9);

  glm::dvec3 eye, center, up;
  if (spec.eye) {
    eye = *spec.eye;
    center = spec.center.value_or(c);
    up = spec.up.value_or(glm::dvec3(0, 0, 1));
  } else {
    const double az = glm::radians(spec.azimuth), el = glm::radians(spec.elevation);
    center = c;
    eye = c + spec.distance * radius *
                  glm::dvec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    up = std::abs(std::abs(spec.elevation) - 90.0) < 1e-9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    if (!(spec.distance > 0.0)) throw InputError(fmt("--orbit distance ", spec.distance, ": expected > 0"));
  }
  const glm::dvec3 view = center - eye;
  if (glm::length(view) <= 0.0) throw InputError("--eye equals --center: the view direction is undefined");

  ResolvedCamera cam;
  cam.width = width;
  cam.height = height;
  cam.forward = glm::normalize(view);
  const glm::dvec3 r = glm::cross(cam.forward, up);
  if (glm::length(r) < 1e-12 * glm::length(up) || glm::length(up) == 0.0)
    throw InputError("--up is parallel to the view direction (or zero): choose another up vector");
  cam.right = glm::normalize(r);
  cam.up = glm::cross(cam.right, cam.forward);
  cam.tan_half_fov = std::tan(glm::radians(spec.fov) * 0.5);
  cam.ortho_half_height = spec.ortho_half_height;
  if (cam.ortho()) {
    // The ray plane passes through c - R*forward; its centre is where the
    // line through `center` along the view meets it.
    const glm::dvec3 p = c - radius * cam.forward;
    cam.eye = center + glm::dot(p - center, cam.forward) * cam.forward;
  } else {
    cam.eye = eye;
  }
  return cam;
}

static clvr_float4 f4(const glm::dvec3& v) { return {float(v.x), float(v.y), float(v.z), 0.0f}; }

ClvrCamera toDevice(const ResolvedCamera& cam, const VolumeInfo& v) {
  ClvrCamera d{};
  const double half_h = cam.ortho() ? cam.ortho_half_height : cam.tan_half_fov;
  d.eye = f4(cam.eye);
  d.forward = f4(cam.forward);
  d.right = f4(cam.right * (half_h * cam.aspect()));
  d.up = f4(cam.up * half_h);
  d.origin = f4(v.origin);
  d.inv_spacing = f4(1.0 / v.spacing);
  d.width = cam.width;
  d.height = cam.height;
  d.ortho = cam.ortho() ? 1 : 0;
  return d;
}

}  // namespace clvr
