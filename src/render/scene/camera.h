// The camera of CONVENTIONS.md ("Camera"): what the user says (eye/center/up
// or an orbit, perspective or orthographic) resolved against a volume's box
// into the ray parameters the kernels and the reference share.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "io/volume_info.h"
#include "shared/types.h"

namespace clvr {

/// The camera as given on the command line.
struct CameraSpec {
  std::optional<glm::dvec3> eye, center, up;  ///< all three, or none (orbit)
  double azimuth = 30.0, elevation = 20.0, distance = 3.0;  ///< --orbit AZ,EL[,DIST], degrees
  double fov = 30.0;                ///< vertical field of view, degrees
  double ortho_half_height = 0.0;   ///< > 0: parallel projection of this half height
};

/// A camera in world space: everything a ray needs, in double precision.
struct ResolvedCamera {
  glm::dvec3 eye;       ///< perspective eye, or the centre of the ortho ray plane
  glm::dvec3 forward;   ///< unit view direction
  glm::dvec3 right;     ///< unit right
  glm::dvec3 up;        ///< unit up
  double tan_half_fov = 0.0;
  double ortho_half_height = 0.0;
  int width = 0, height = 0;
  bool ortho() const { return ortho_half_height > 0.0; }
  double aspect() const { return double(width) / double(height); }
};

/// Resolves `spec` for an image of width x height of volume `v`. Throws
/// InputError for an up vector parallel to the view, eye == center, or a
/// field of view outside (0, 180).
ResolvedCamera resolveCamera(const CameraSpec& spec, const VolumeInfo& v, int width, int height);

/// The kernels' camera struct for `cam` over volume `v`.
ClvrCamera toDevice(const ResolvedCamera& cam, const VolumeInfo& v);

}  // namespace clvr
