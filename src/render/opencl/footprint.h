// Where a world-space box lands on screen: the pixels whose rays may meet it,
// for launching a block's kernel over its footprint and for the cost model's
// ray count.
#pragma once

#include <glm/glm.hpp>

#include "render/scene/camera.h"

namespace clvr {

/// The pixels [x0, x0+w) x [y0, y0+h) whose rays may meet the world-space box
/// [lo, hi]: those whose centres project into the box's bounding rectangle
/// (within 0.01 pixel); everything when the eye is inside the box; w = 0
/// when none do.
struct Footprint {
  int x0 = 0, y0 = 0, w = 0, h = 0;
};
Footprint blockFootprint(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi);

/// The box's projected bounding rectangle in (unclipped, fractional) pixel
/// units, and whether any of it lies in front of the eye; for the cost
/// model's on-screen fraction. `inside` is set when the eye is in the box.
struct ProjectedRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool visible = false, inside = false;
};
ProjectedRect projectBox(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace clvr
