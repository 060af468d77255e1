// The OpenCL renderer across frames (OSPRay's model): made once for a volume,
// a device and the settings, it keeps what frames share -- the partition,
// the built kernels, the classification table on the device, the residency
// pool, the host brick caches, the staging arena -- and renders one frame
// per call for any camera. A block resident from an earlier frame is neither
// read nor uploaded again.
#pragma once

#include <memory>
#include <vector>

#include "cl/device_context.h"
#include "render/opencl/cl_renderer.h"
#include "render/image.h"
#include "render/scene/render_settings.h"
#include "render/render_stats.h"
#include "store/brick_source.h"

namespace clvr {

class Renderer {
 public:
  /// levels[0] at full resolution, levels[l] at 1/2^l (store/pyramid.h). The
  /// sources, the device and the settings (but for the camera) hold for every
  /// frame. Plans the partition; throws BudgetError when a budget is too small.
  Renderer(std::vector<const BrickSource*> levels, DeviceContext& dev, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders one frame from `camera`; `stats` gets this frame's figures
  /// (bytes read and uploaded by this frame; peaks so far).
  ImageRGBA render(const CameraSpec& camera, RenderStats* stats = nullptr);

  /// The partition every frame uses.
  const RenderPlan& plan() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clvr
