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

/// A window of a frame's pixels: columns x0 .. x0 + w - 1, rows y0 .. y0 + h - 1.
struct FrameWindow {
  int x0 = 0, y0 = 0, w = 0, h = 0;
};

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
  /// The same frame, of which only `window` (within the frame) is read back
  /// from the device: the image is window.w x window.h, its pixel (0, 0) the
  /// frame's (x0, y0). A rank under MPI composites only its region's
  /// footprint, and a whole frame read back and cut was most of the bytes
  /// it copied.
  ImageRGBA render(const CameraSpec& camera, RenderStats* stats, const FrameWindow& window);

  /// The partition every frame uses.
  const RenderPlan& plan() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clvr
