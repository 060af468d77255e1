/* The frame of the projection modes (shared/projection.h): merging block
 * images, the cull test made before a block is read, and the final colours.
 * The frame and the block image hold one accumulator (v, n, 0, 0) per pixel,
 * row pitch `width`; the frame starts at (clvr_project_identity, 0, 0, 0).
 * Build option: -DPROJECT_MODE=1|2|3 (mip, minip, average). */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"
#include "shared/projection.h"

/* Merges a block image into the frame by max, min or (sum, count): blocks
 * may come in any order. Launch: 2D over footprint.zw. */
__kernel void project_merge(const int4 footprint, const int width, __global const float4* block_image,
                            __global float4* frame) {
  const int gx = get_global_id(0), gy = get_global_id(1);
  if (gx >= footprint.z || gy >= footprint.w) return;
  const size_t i = (size_t)(footprint.y + gy) * (size_t)width + (size_t)(footprint.x + gx);
  const float4 f = frame[i], b = block_image[i];
  float v = f.x, n = f.y;
  clvr_project_merge(PROJECT_MODE, &v, &n, b.x, b.y);
  frame[i] = (float4)(v, n, 0.0f, 0.0f);
}

/* The cull test before a block is read: sets needed[index] when some pixel
 * of the footprint whose ray can take a sample in the block's box [lo, hi]
 * (voxel coordinates of cam; clvr_sample_range's conservative test) is not
 * settled against the block's bound (clvr_project_settled). Launch: 2D over
 * footprint.zw. */
__kernel void project_needed(const ClvrCamera cam, const float4 lo4, const float4 hi4, const float step,
                             const int4 footprint, const float bound, __global const float4* frame,
                             __global uint* needed, const int index) {
  const int gx = get_global_id(0), gy = get_global_id(1);
  if (gx >= footprint.z || gy >= footprint.w) return;
  const int px = footprint.x + gx, py = footprint.y + gy;
  const float4 f = frame[(size_t)py * (size_t)cam.width + (size_t)px];
  if (clvr_project_settled(PROJECT_MODE, f.x, f.y, bound)) return;
  const float lo[3] = {lo4.x, lo4.y, lo4.z}, hi[3] = {hi4.x, hi4.y, hi4.z};
  if (clvr_pixel_meets_box(&cam, px, py, lo, hi, step)) needed[index] = 1u;
}

/* Turns each accumulator into its premultiplied colour through the
 * uncorrected table (clvr_project_resolve), in place. Launch: 1D over the
 * pixels (count). */
__kernel void project_resolve(const int count, __global const float4* tf, const int tf_size, const float tf_lo,
                              const float tf_scale, __global float4* frame) {
  const int i = get_global_id(0);
  if (i >= count) return;
  const float4 f = frame[i];
  float rgba[4];
  clvr_project_resolve(PROJECT_MODE, tf, tf_size, tf_lo, tf_scale, f.x, f.y, rgba);
  frame[i] = (float4)(rgba[0], rgba[1], rgba[2], rgba[3]);
}
