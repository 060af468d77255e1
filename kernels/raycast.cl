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
 * block's macro-cell occupancy (src/render/macro_cells.h; not read with
 * blk.macro_full): with post-classification, runs of samples in empty cells
 * are skipped, which is exact because each would have added zero. (A
 * pre-integrated segment spans two samples whose cells may differ, so it
 * skips nothing.) In iso mode a cell is empty when its range excludes the
 * iso value (iso_ray).
 * Output: premultiplied RGBA for each footprint pixel in block_image (row
 * pitch cam.width), the samples taken added to counters, and
 * contributed[blk.leaf] set when any pixel got opacity.
 * Build options: -DVOXEL_T=uchar|ushort|short|float, -DSTORAGE_IMAGE or
 * -DSTORAGE_BUFFER, -DFILTER_LINEAR (images only: the sampler interpolates),
 * -DCLASSIFY_PREINTEGRATED (pre-integrated segments instead of samples),
 * -DMACRO_SHIFT=log2 of the macro-cell edge, -DCLVR_SHADING (composite
 * samples with opacity are gradient-shaded, shared/shading.h), -DCLVR_MODE_ISO
 * (the first isosurface hit instead of compositing; see iso_ray). */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"
#include "shared/block_sample.h" /* VOLUME_PARAM, fetch, sample_value */
#include "shared/shading.h"

#if defined(CLVR_SHADING) || defined(CLVR_MODE_ISO)
/* The world-space gradient at x (shared/shading.h's stencil), each point's
 * value fetched from the block's data. The 2 ghost voxels hold every point
 * for a position x in the owned region (or, in iso mode, a hit in it). */
CLVR_INLINE void gradient_at(VOLUME_PARAM, const ClvrBlock* blk, const ClvrShade* sh, const float* x, float* g) {
  float fp[3], fm[3], p[3];
  for (int a = 0; a < 3; ++a) {
    clvr_stencil_point(x, a, 1.0f, sh, p);
    fp[a] = sample_value(vol, blk, p);
    clvr_stencil_point(x, a, -1.0f, sh, p);
    fm[a] = sample_value(vol, blk, p);
  }
  clvr_gradient(fp, fm, sh, g);
}
#endif

#if defined(CLVR_MODE_ISO)
/* Iso mode for one ray: the first segment [n, n+1] (both samples in the
 * volume's box) whose values bracket the iso value, refined by bisection,
 * if its hit lies in the block's owned region. Owning segments by their hit
 * gives the same first hit as the reference: the segment is the ray's first
 * bracketing one wherever it is found, hits come in ray order, and a hit in
 * the owned region has both samples within 0.99 voxel of it, so the samples,
 * the bisection and the gradient's stencil all read the 2 ghost voxels and
 * nothing beyond (the back sample's owner would need a third ghost on its
 * upper faces for the stencil). The block therefore scans the samples within
 * one voxel of its region; values there beyond its data are clamped garbage,
 * but a segment reading them cannot have its hit in the region.
 * Writes the shaded opaque colour to rgba and returns 1 on a hit; *taken
 * counts the samples looked at. */
CLVR_INLINE int iso_ray(VOLUME_PARAM, const ClvrBlock* blk, const ClvrShade* sh, __global const uchar* macro,
                        const float* o, const float* d, const float* lo, const float* hi, const int* closed,
                        float* rgba, uint* taken) {
  const float box_lo[3] = {0.0f, 0.0f, 0.0f};
  const float box_hi[3] = {sh->box_hi.x, sh->box_hi.y, sh->box_hi.z};
  const int box_closed[3] = {1, 1, 1};
  float slo[3], shi[3];
  for (int a = 0; a < 3; ++a) {
    slo[a] = fmax(lo[a] - 1.0f, 0.0f);
    shi[a] = fmin(hi[a] + 1.0f, box_hi[a]);
  }
  int n0, n1;
  if (!clvr_sample_range(o, d, slo, shi, blk->step, 0x7fffff00, &n0, &n1)) return 0;
  int prev = n0 - 2;  /* the last sample taken, its value fprev */
  float fprev = 0.0f;
  int passed = n0 - 2; /* the last sample known to lie in an empty cell (taken or not) */
  for (int n = n0; n <= n1; ++n) {
    float x[3];
    clvr_sample_position(o, d, n, blk->step, x);
    if (!clvr_owns(x, box_lo, box_hi, box_closed)) continue;
    /* A cell whose range excludes the iso value (of an owned sample: samples
     * outside the owned region have their base voxels outside the block's
     * cells) holds no crossing, and neither does a segment between two of
     * its samples or between samples of two such cells: cells that touch
     * share voxels, so they lie on one side of the value. Such samples are
     * only taken where a segment needs them, from or into a cell that may
     * hold the value. */
    int c[3];
    const int empty = !blk->macro_full && clvr_owns(x, lo, hi, closed) && !macro[macro_cell(blk, x, c)];
    if (!empty && passed == n - 1 && prev != n - 1) {
      float xp[3];
      clvr_sample_position(o, d, n - 1, blk->step, xp);
      fprev = sample_value(vol, blk, xp);
      ++*taken;
      prev = n - 1;
    }
    if (!empty || (prev == n - 1 && passed != n - 1)) {
      const float f = sample_value(vol, blk, x);
      ++*taken;
      if (prev == n - 1 && clvr_iso_brackets(fprev, f, sh->iso)) {
        float ta = (float)(n - 1) * blk->step, tb = (float)n * blk->step, fa = fprev, xm[3];
        for (int k = 0; k < CLVR_ISO_STEPS; ++k) {
          const float tm = 0.5f * (ta + tb);
          for (int a = 0; a < 3; ++a) xm[a] = o[a] + tm * d[a];
          clvr_iso_bisect(&ta, &tb, &fa, tm, sample_value(vol, blk, xm), sh->iso);
        }
        const float th = 0.5f * (ta + tb);
        for (int a = 0; a < 3; ++a) xm[a] = o[a] + th * d[a];
        if (clvr_owns(xm, lo, hi, closed)) {
          float g[3];
          gradient_at(vol, blk, sh, xm, g);
          rgba[0] = sh->iso_rgb.x;
          rgba[1] = sh->iso_rgb.y;
          rgba[2] = sh->iso_rgb.z;
          rgba[3] = 1.0f;
          clvr_shade(rgba, g, d, sh);
#if defined(CLVR_ISO_OUT)
          clvr_iso_out(CLVR_ISO_OUT, th, g, rgba);
#endif
          return 1;
        }
      }
      prev = n;
      fprev = f;
    }
    if (empty) {
      /* On to the cell's last sample, untaken: the next sample takes it if
       * its segment out of the cell needs it. */
      const float to = fmin(cell_last_sample(blk, o, d, c), (float)n1);
      if (to > (float)n) n = (int)to;
      passed = n;
    }
  }
  return 0;
}
#endif

__kernel void raycast_block(const ClvrCamera cam, const ClvrBlock blk, VOLUME_PARAM,
                            __global const float4* tf, __global const float4* frame,
                            __global const uchar* macro, __global float4* block_image,
                            __global uint* counters, __global uint* contributed, const ClvrShade sh) {
  size_t pixel;
  float o[3], d[3];
  if (!footprint_ray(&cam, &blk, &pixel, o, d)) return;
  const float lo[3] = {blk.own_lo.x, blk.own_lo.y, blk.own_lo.z};
  const float hi[3] = {blk.own_hi.x, blk.own_hi.y, blk.own_hi.z};
  const int closed[3] = {blk.own_closed.x, blk.own_closed.y, blk.own_closed.z};

  /* Early ray termination across blocks: the frame already holds the blocks
   * in front of this one (composited on the same in-order queue). */
  const float front = frame[pixel].w;
  float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  uint taken = 0;
  int n0, n1;
#if defined(CLVR_MODE_ISO)
  if (front < blk.ert) iso_ray(vol, &blk, &sh, macro, o, d, lo, hi, closed, acc, &taken);
#else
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
      int c[3];
      if (!blk.macro_full && !macro[macro_cell(&blk, x, c)]) {
        // Jump to the last sample before the ray leaves the empty cell.
        const float last = cell_last_sample(&blk, o, d, c);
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
#if defined(CLVR_SHADING)
      // Only samples with opacity are shaded: the gradient's neighbours are
      // never read for the rest, so empty-space skipping stays exact.
      if (rgba[3] > 0.0f) {
        float g[3];
        gradient_at(vol, &blk, &sh, x, g);
        clvr_shade(rgba, g, d, &sh);
      }
#endif
      clvr_under(acc, rgba);
      ++taken;
      if (front + (1.0f - front) * acc[3] >= blk.ert) break;
    }
  }
#endif
  block_image[pixel] = (float4)(acc[0], acc[1], acc[2], acc[3]);
  if (acc[3] > 0.0f) contributed[blk.leaf] = 1u;  /* a benign race: every writer writes 1 */
  count_taken(counters, &blk, taken);
}
