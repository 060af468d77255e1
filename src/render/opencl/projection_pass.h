// The device side of the projection modes (--mode mip|minip|average) for the
// Renderer: the per-block projection kernel (kernels/project.cl or
// project_cpu.cl), the frame's merge, cull test and final colours
// (kernels/project_merge.cl). The frame holds accumulators (v, n) until
// resolve() turns them into premultiplied colours.
#pragma once

#include <string>

#include "cl/device_context.h"
#include "render/opencl/footprint.h"
#include "render/opencl/kernel_variant.h"
#include "render/scene/render_settings.h"
#include "render/scene/transfer_function.h"
#include "shared/types.h"

namespace clvr {

class ProjectionPass {
 public:
  /// `cast_defines`: the ray caster's build defines for the render's data
  /// (kernelDefines, not pre-integrated).
  ProjectionPass(DeviceContext& dev, RenderMode mode, KernelVariant variant, const std::string& cast_defines);

  /// Whether blocks are culled by value (mip, minip) and cast in order of
  /// their bound (descending for mip, ascending for minip): the frame then
  /// settles early and later blocks are culled before they are read.
  bool culls() const { return mode_ != RenderMode::Average; }
  /// Whether bound `a` comes before `b` in that order.
  bool before(float a, float b) const { return mode_ == RenderMode::Mip ? a > b : a < b; }
  /// The stats' reason for a block the value test culled.
  const char* culledReason() const { return mode_ == RenderMode::Mip ? "mip_below" : "minip_above"; }

  /// The empty accumulator (no sample yet).
  cl_float4 emptyPixel() const;
  /// Enqueues filling `frame` with the empty accumulator.
  void clear(cl::Buffer& frame, uint64_t pixels);
  /// Enqueues the projection of a block over blk.footprint into block_image
  /// (launch shape of `variant`); `bound` as projectionBound, `cells` the
  /// block's projectionCellBounds (read unless blk.macro_full).
  void cast(const ClvrCamera& cam, const ClvrBlock& blk, cl::Memory& voxels, float bound, cl::Buffer& frame,
            cl::Buffer& cells, cl::Buffer& block_image, cl::Buffer& counters, cl::Buffer& contributed,
            cl::Event* done);
  /// Enqueues merging block_image into frame over `fp`.
  void merge(const Footprint& fp, int width, cl::Buffer& block_image, cl::Buffer& frame, cl::Event* done);
  /// Enqueues the cull test of a block (owned box [lo, hi] in cam's voxel
  /// coordinates): needed[index] becomes 1 unless the frame is settled
  /// against `bound` at every footprint pixel whose ray meets the box.
  void testNeeded(const ClvrCamera& cam, const float* lo, const float* hi, float step, const Footprint& fp,
                  float bound, cl::Buffer& frame, cl::Buffer& needed, int index);
  /// Enqueues turning every accumulator of `frame` into its colour through
  /// `tf` (the device copy of `table`, buildUncorrectedTfTable).
  void resolve(cl::Buffer& frame, uint64_t pixels, cl::Buffer& tf, const TfTable& table);

 private:
  DeviceContext& dev_;
  RenderMode mode_;
  KernelVariant variant_;
  cl::Kernel project_, merge_, needed_, resolve_;
  size_t local_;
};

}  // namespace clvr
