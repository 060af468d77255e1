// The converged reference: the volume rendering integral of CONVENTIONS.md
// evaluated in double precision (exact piecewise-linear transfer function, no
// table, exact opacity correction) at a step small enough that halving it
// changes no pixel by more than a tolerance. Error metrics are measured
// against it.
#pragma once

#include <vector>

#include "render/image.h"
#include "render/scene/render_settings.h"

namespace clvr {

/// Renders `volume` in double precision at `step` (world units). Each ray is
/// clipped to the volume's box (and to t >= 0) and integrated with the
/// midpoint rule over ceil(length / step) equal segments, so the boundary
/// partial steps cost no accuracy: the error falls as step^2 where the
/// interpolant and the transfer function are smooth. Trilinear interpolation
/// and the non-finite rule are those of kernels/shared/sampling.h (in double);
/// settings.ert and the classification mode are ignored (the limit is the same).
ImageRGBA renderConvergedAt(const std::vector<float>& volume, const VolumeInfo& info, const RenderSettings& settings,
                            double step);

/// The outcome of convergedReference.
struct ConvergedReference {
  ImageRGBA image;           ///< the render at `step`
  double step = 0.0;         ///< the step of `image` (world units)
  int halvings = 0;          ///< halvings from the starting step
  double last_change = 0.0;  ///< max |pixel change| of the last halving
  bool converged = false;    ///< last_change <= tolerance
};

/// Renders at `start_step` (0: settings.stepFor(spacing)) and halves the step
/// until no channel of any pixel changes by more than `tolerance`, at most
/// `max_halvings` times.
ConvergedReference convergedReference(const std::vector<float>& volume, const VolumeInfo& info,
                                      const RenderSettings& settings, double tolerance = 1e-4, int max_halvings = 8,
                                      double start_step = 0.0);

}  // namespace clvr
