/* The occlusion test before a block is read (composite and iso modes): sets
 * visible[index] when some footprint pixel whose ray can take a sample in the
 * block's owned box [lo, hi] (voxel coordinates of cam; clvr_sample_range's
 * conservative test, as the ray casters clip their rays) is below
 * `threshold` opacity, so the block could still show. The footprint is the
 * box's bounding rectangle on screen: its corners' rays miss the box, and a
 * background pixel there must not keep a block that the frame hides
 * everywhere its rays go. Clears nothing. Launch: 2D over footprint.zw. */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"

__kernel void footprint_visible(const ClvrCamera cam, const float4 lo4, const float4 hi4, const float step,
                                const int4 footprint, const float threshold, __global const float4* frame,
                                __global uint* visible, const int index) {
  const int gx = get_global_id(0), gy = get_global_id(1);
  if (gx >= footprint.z || gy >= footprint.w) return;
  const int px = footprint.x + gx, py = footprint.y + gy;
  if (!(frame[(size_t)py * (size_t)cam.width + (size_t)px].w < threshold)) return;
  const float lo[3] = {lo4.x, lo4.y, lo4.z}, hi[3] = {hi4.x, hi4.y, hi4.z};
  if (clvr_pixel_meets_box(&cam, px, py, lo, hi, step)) visible[index] = 1u;
}
