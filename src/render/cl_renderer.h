// The out-of-core OpenCL render of one frame: partition the store for the
// device at hand, visit the BSP leaves front to back, bring each needed block
// through the host brick cache into a device slot, ray cast it into a block
// image and composite that under the frame.
#pragma once

#include "cl/device_context.h"
#include "partition/bsp.h"
#include "render/image.h"
#include "render/render_settings.h"
#include "render/render_stats.h"
#include "store/brick_source.h"

namespace clvr {

/// The partition a render will use, with the budgets it was derived from.
struct RenderPlan {
  BspTree tree;
  Storage storage = Storage::Buffer;
  SlotShape slot;
  int slots = 1;
  uint64_t fixed_bytes = 0;   ///< frame, block image, table, counters
  uint64_t device_mem = 0;    ///< the limit all device memory stays under
};

/// Derives the partition and slot pool for `src` on `dev` under `settings`.
/// Throws BudgetError when --device-mem cannot hold the frame buffers plus
/// the smallest block (one brick with ghosts), saying the minimum.
RenderPlan planRender(const BrickSource& src, DeviceContext& dev, const RenderSettings& settings,
                      const TfTable& table);

/// Renders one frame of `src` on `dev`.
ImageRGBA renderOpenCL(const BrickSource& src, DeviceContext& dev, const RenderSettings& settings,
                       RenderStats* stats = nullptr);

/// The pixels [x0, x0+w) x [y0, y0+h) whose rays may meet the world-space box
/// [lo, hi]; w = 0 when none do. Conservative by a pixel.
struct Footprint {
  int x0 = 0, y0 = 0, w = 0, h = 0;
};
Footprint blockFootprint(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace clvr
