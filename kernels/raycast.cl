/* Ray casts one block into its block image.
 * Launch: 2D over the block's screen footprint (blk.footprint.zw), one
 * work-item per pixel. Each ray takes exactly the samples the block owns
 * (shared/sampling.h), classifies them through the transfer-function table
 * and composites them front to back. A ray stops once the frame's opacity in
 * front of the block plus its own reaches blk.ert (a pixel already at ert is
 * skipped): early ray termination across blocks, lossless at ert = 1.
 * Inputs: the camera, the block, its voxels (a 3D image or a buffer, chosen
 * by STORAGE_IMAGE / STORAGE_BUFFER), the table (1D, or 2D over front and
 * back values with CLASSIFY_PREINTEGRATED), the frame so far, and the
 * block's macro-cell occupancy (src/render/macro_cells.h): with
 * post-classification, runs of samples in empty cells are skipped, which is
 * exact because each would have added zero. (A pre-integrated segment spans
 * two samples whose cells may differ, so it skips nothing.)
 * Output: premultiplied RGBA for each footprint pixel in block_image (row
 * pitch cam.width), the samples taken added to counters, and
 * contributed[blk.leaf] set when any pixel got opacity.
 * Build options: -DVOXEL_T=uchar|ushort|short|float, -DSTORAGE_IMAGE or
 * -DSTORAGE_BUFFER, -DFILTER_LINEAR (images only: the sampler interpolates),
 * -DCLASSIFY_PREINTEGRATED (pre-integrated segments instead of samples),
 * -DMACRO_SHIFT=log2 of the macro-cell edge. */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"
#include "shared/block_sample.h" /* VOLUME_PARAM, fetch, sample_value */

__kernel void raycast_block(const ClvrCamera cam, const ClvrBlock blk, VOLUME_PARAM,
                            __global const float4* tf, __global const float4* frame,
                            __global const uchar* macro, __global float4* block_image,
                            __global uint* counters, __global uint* contributed) {
  const int gx = get_global_id(0), gy = get_global_id(1);
  if (gx >= blk.footprint.z || gy >= blk.footprint.w) return;
  const int px = blk.footprint.x + gx, py = blk.footprint.y + gy;
  const size_t pixel = (size_t)py * (size_t)cam.width + (size_t)px;

  float o[3], d[3];
  clvr_pixel_ray(&cam, px, py, o, d);
  const float lo[3] = {blk.own_lo.x, blk.own_lo.y, blk.own_lo.z};
  const float hi[3] = {blk.own_hi.x, blk.own_hi.y, blk.own_hi.z};
  const int closed[3] = {blk.own_closed.x, blk.own_closed.y, blk.own_closed.z};
  const int4 lo_i = convert_int4(blk.own_lo);

  /* Early ray termination across blocks: the frame already holds the blocks
   * in front of this one (composited on the same in-order queue). */
  const float front = frame[pixel].w;
  float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  uint taken = 0;
  int n0, n1;
  if (front < blk.ert && clvr_sample_range(o, d, lo, hi, blk.step, 0x7fffff00, &n0, &n1)) {
#if defined(CLASSIFY_PREINTEGRATED)
    int carried = -1;
    float carried_value = 0.0f;
#endif
    for (int n = n0; n <= n1; ++n) {
      float x[3];
      clvr_sample_position(o, d, n, blk.step, x);
      if (!clvr_owns(x, lo, hi, closed)) continue;
#if !defined(CLASSIFY_PREINTEGRATED)
      // The macro-cell of the sample's trilinear base voxel (cells are
      // 1 << MACRO_SHIFT voxels; base - lo >= 0 for an owned sample).
      const int cx = ((int)floor(x[0]) - lo_i.x) >> MACRO_SHIFT;
      const int cy = ((int)floor(x[1]) - lo_i.y) >> MACRO_SHIFT;
      const int cz = ((int)floor(x[2]) - lo_i.z) >> MACRO_SHIFT;
      if (!macro[(cz * blk.macro_dims.y + cy) * blk.macro_dims.x + cx]) {
        // Jump to the last sample before the ray leaves the cell; every
        // sample skipped lies inside it (one step of margin for rounding).
        const float m = (float)(1 << MACRO_SHIFT);
        const float cell_lo[3] = {lo[0] + (float)cx * m, lo[1] + (float)cy * m, lo[2] + (float)cz * m};
        float t_exit = 3.0e38f;
        for (int a = 0; a < 3; ++a) {
          if (d[a] > 0.0f) t_exit = fmin(t_exit, (cell_lo[a] + m - o[a]) / d[a]);
          else if (d[a] < 0.0f) t_exit = fmin(t_exit, (cell_lo[a] - o[a]) / d[a]);
        }
        const float last = floor(t_exit / blk.step) - 1.0f;
        if (last > (float)n) n = (int)fmin(last, (float)n1);
        continue;
      }
#endif
      float rgba[4];
#if defined(CLASSIFY_PREINTEGRATED)
      const float sf = n == carried ? carried_value : sample_value(vol, &blk, x);
      float xb[3];
      const int exact_next = clvr_segment_end(o, d, n, blk.step, x, xb);
      const float sb = sample_value(vol, &blk, xb);
      carried = exact_next ? n + 1 : -1;
      carried_value = sb;
      clvr_classify_preint(tf, blk.tf_size, blk.tf_lo, blk.tf_scale, sf, sb, rgba);
#else
      clvr_classify(tf, blk.tf_size, blk.tf_lo, blk.tf_scale, sample_value(vol, &blk, x), rgba);
#endif
      clvr_under(acc, rgba);
      ++taken;
      if (front + (1.0f - front) * acc[3] >= blk.ert) break;
    }
  }
  block_image[pixel] = (float4)(acc[0], acc[1], acc[2], acc[3]);
  if (acc[3] > 0.0f) contributed[blk.leaf] = 1u;  /* a benign race: every writer writes 1 */
  const int group = get_group_id(1) * get_num_groups(0) + get_group_id(0);
  atomic_add(&counters[group & blk.counter_mask], taken);
}
