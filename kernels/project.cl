/* Projects one block into its block image: the maximum, minimum or sum and
 * count of the sample values each ray takes in the block (shared/projection.h),
 * the GPU variant. Launch: 2D over the block's screen footprint
 * (blk.footprint.zw), one work-item per pixel. Each ray takes exactly the
 * samples the block owns (shared/sampling.h), NaN values empty. A pixel the
 * frame has already settled against `bound` (the block's largest value for
 * mip, smallest for minip; clvr_project_settled) takes no sample: the block
 * cannot change it; a ray whose own extreme reaches the bound stops. Unless
 * blk.macro_full, a ray also jumps over each macro-cell whose bound it has
 * settled with the frame (clvr_project_cell_settled; average never does).
 * All of it is lossless: no sample skipped could change the merged pixel.
 * Inputs: the camera, the block, its voxels (a 3D image or a buffer, chosen
 * by STORAGE_IMAGE / STORAGE_BUFFER), bound, the frame's accumulators so
 * far (float4 (v, n, 0, 0) per pixel, row pitch cam.width), and the
 * macro-cells' bounds (largest value for mip, smallest for minip, NaN for a
 * cell of no value) as VOXEL_T, x fastest over blk.macro_dims.
 * Output: the block's accumulator (v, n, 0, 0) for each footprint pixel in
 * block_image, the samples taken added to counters, and contributed[blk.leaf]
 * set when the block changes some pixel of the frame.
 * Build options: -DPROJECT_MODE=1|2|3 (mip, minip, average), -DVOXEL_T=...,
 * -DSTORAGE_IMAGE or -DSTORAGE_BUFFER, -DFILTER_LINEAR (images only),
 * -DMACRO_SHIFT=log2 of the macro-cell edge. */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"
#include "shared/block_sample.h"
#include "shared/projection.h"

__kernel void project_block(const ClvrCamera cam, const ClvrBlock blk, VOLUME_PARAM, const float bound,
                            __global const float4* frame, __global const VOXEL_T* cells,
                            __global float4* block_image, __global uint* counters, __global uint* contributed) {
  size_t pixel;
  float o[3], d[3];
  if (!footprint_ray(&cam, &blk, &pixel, o, d)) return;
  const float lo[3] = {blk.own_lo.x, blk.own_lo.y, blk.own_lo.z};
  const float hi[3] = {blk.own_hi.x, blk.own_hi.y, blk.own_hi.z};
  const int closed[3] = {blk.own_closed.x, blk.own_closed.y, blk.own_closed.z};

  const float4 before = frame[pixel];
  float v = clvr_project_identity(PROJECT_MODE), count = 0.0f;
  uint taken = 0;
  int n0, n1;
  if (!clvr_project_settled(PROJECT_MODE, before.x, before.y, bound) &&
      clvr_sample_range(o, d, lo, hi, blk.step, 0x7fffff00, &n0, &n1)) {
    for (int n = n0; n <= n1; ++n) {
      float x[3];
      clvr_sample_position(o, d, n, blk.step, x);
      if (!clvr_owns(x, lo, hi, closed)) continue;
      if (!blk.macro_full) {
        int c[3];
        const float cell_bound =
            fetched_bound(&blk, (float)cells[macro_cell(&blk, x, c)], PROJECT_MODE == CLVR_PROJECT_MIP);
        if (clvr_project_cell_settled(PROJECT_MODE, v, count, before.x, before.y, cell_bound)) {
          const float last = cell_last_sample(&blk, o, d, c);
          if (last > (float)n) n = (int)fmin(last, (float)n1);
          continue;
        }
      }
      clvr_project_add(PROJECT_MODE, &v, &count, sample_value(vol, &blk, x));
      ++taken;
      /* No later sample of the block can pass its bound: the ray is done. */
      if (clvr_project_settled(PROJECT_MODE, v, count, bound)) break;
    }
  }
  block_image[pixel] = (float4)(v, count, 0.0f, 0.0f);
  if (clvr_project_changes(PROJECT_MODE, before.x, before.y, v, count)) contributed[blk.leaf] = 1u; /* benign race */
  count_taken(counters, &blk, taken);
}
