// Planning the out-of-core OpenCL render: the partition of the store for the
// device at hand and its slot pool, block footprints and level choice; and
// renderOpenCL, one frame through a Renderer (render/renderer.h), which
// visits the BSP leaves front to back, brings each needed block through the
// host brick cache into a device slot, ray casts it into a block image and
// composites that under the frame.
#pragma once

#include <functional>
#include <vector>

#include "cl/device_context.h"
#include "partition/bsp.h"
#include "render/opencl/footprint.h"
#include "render/image.h"
#include "render/scene/render_settings.h"
#include "render/render_stats.h"
#include "store/brick_source.h"

namespace clvr {

/// Sample counters the kernels spread their counts over (keeps each far from 2^32).
constexpr int kSampleCounters = 1024;

/// The partition a render will use, with the budgets it was derived from.
struct RenderPlan {
  BspTree tree;
  Storage storage = Storage::Buffer;
  KernelVariant kernel = KernelVariant::Gpu;
  SlotShape slot;
  int slots = 1;
  uint64_t fixed_bytes = 0;   ///< frame, block image, table, counters, flags
  uint64_t macro_bytes = 0;   ///< the macro-cell buffer (largest block's cells, macroCellBytes each)
  uint64_t device_mem = 0;    ///< the limit all device memory stays under
  CostModel cost;             ///< the terms the partition was chosen by
  /// The model's work of every leaf of `tree` (by index; none for empty
  /// leaves) seen by another camera, with the page cache as it is then;
  /// empty where the model has no view (fixed block costs). The partition is
  /// chosen for the settings' camera; a renderer's later frames see the
  /// volume from elsewhere, and their blocks' predictions (and the history
  /// the model is refitted from) must be of their own view.
  std::function<std::vector<BlockWork>(const ResolvedCamera&)> leaf_work;
};

/// What a render reads and samples of each brick, before any view: the
/// bricks culled unread (1 each: those the transfer function makes
/// transparent, by their range or, in composite mode without pre-integration
/// or coarser levels, by every one of their macro-cells; in iso mode
/// isoExcludedBricks) and the share of each
/// brick's samples the rays take (the rest they jump over). The partition
/// and, under MPI, the ranks' regions are priced by these.
struct BrickCulling {
  std::vector<uint8_t> empty;
  std::vector<float> occupied;
};
/// `coarsest_level`: the coarsest pyramid level a block may be drawn from
/// (coarsestLevel), which iso mode's culling must allow for.
BrickCulling cullBricks(const BrickSource& src, const RenderSettings& settings, const TfTable& table,
                        int coarsest_level);
/// The coarsest level chooseLevel may pick for a pyramid of `levels` levels
/// under settings.lod (0 when it is 0).
int coarsestLevel(const RenderSettings& settings, int levels);

/// Derives the partition and slot pool for `src` on `dev` under `settings`.
/// Throws BudgetError when --device-mem cannot hold the frame buffers plus
/// the smallest block (one brick with ghosts), saying the minimum.
/// `coarsest_level`: the coarsest pyramid level a block may be drawn from
/// (0 without levels), which iso mode's brick culling must allow for.
RenderPlan planRender(const BrickSource& src, DeviceContext& dev, const RenderSettings& settings,
                      const TfTable& table, int coarsest_level = 0);

/// Device bytes a render of `src` holds whatever the partition: the frame and
/// block images, the transfer-function table, counters and flags.
uint64_t fixedDeviceBytes(const BrickSource& src, const RenderSettings& settings);
/// Macro-cells (render/macro_cells.h) of a block owning `core`.
uint64_t macroCellCount(const Box3& core);
/// The smallest --device-mem that renders `src`: the fixed bytes plus the
/// largest brick with ghosts and its macro-cells.
uint64_t minimumDeviceMemory(const BrickSource& src, const RenderSettings& settings);

/// Renders one frame of `src` on `dev` (a Renderer for one frame; sequences
/// keep a Renderer).
ImageRGBA renderOpenCL(const BrickSource& src, DeviceContext& dev, const RenderSettings& settings,
                       RenderStats* stats = nullptr);
/// Renders one frame of a pyramid: levels[0] at full resolution, levels[l]
/// at 1/2^l (store/pyramid.h); settings.lod picks the level per block.
ImageRGBA renderOpenCL(const std::vector<const BrickSource*>& levels, DeviceContext& dev,
                       const RenderSettings& settings, RenderStats* stats = nullptr);

/// The level a block spanning the world box [lo, hi] is drawn at: settings.lod
/// when >= 0, else (auto) the coarsest of `levels` whose voxel, seen from the
/// block's nearest point, spans at most settings.lod_pixels pixels.
int chooseLevel(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& spacing,
                int levels, const RenderSettings& settings);



}  // namespace clvr
