/* A block's voxels as the GPU-variant kernels (raycast.cl, project.cl) read
 * them: the VOLUME_PARAM kernel argument (a 3D image or a buffer, chosen by
 * STORAGE_IMAGE / STORAGE_BUFFER, voxels of VOXEL_T), a clamped voxel fetch
 * and the trilinear value at a position (the image sampler's filter with
 * FILTER_LINEAR, else clvr_trilinear of 8 fetches), a work-item's pixel
 * and ray and its samples' count, and the macro-cell
 * an owned sample lies in and the last sample before its ray leaves it
 * (with -DMACRO_SHIFT). OpenCL only. */
#ifndef CLVR_SHARED_BLOCK_SAMPLE_H
#define CLVR_SHARED_BLOCK_SAMPLE_H

#include "shared/types.h"
#include "shared/sampling.h"

#if defined(STORAGE_IMAGE)
#define VOLUME_PARAM __read_only image3d_t vol
__constant sampler_t kNearest = CLK_NORMALIZED_COORDS_FALSE | CLK_ADDRESS_CLAMP_TO_EDGE | CLK_FILTER_NEAREST;
__constant sampler_t kLinear = CLK_NORMALIZED_COORDS_FALSE | CLK_ADDRESS_CLAMP_TO_EDGE | CLK_FILTER_LINEAR;
#elif defined(STORAGE_BUFFER)
#define VOLUME_PARAM __global const VOXEL_T* vol
#else
#error "define STORAGE_IMAGE or STORAGE_BUFFER"
#endif

/* Voxel (x, y, z) of the block's data, local indices, clamped to the data. */
CLVR_INLINE float fetch(VOLUME_PARAM, const ClvrBlock* blk, int x, int y, int z) {
  x = clamp(x, 0, blk->data_dims.x - 1);
  y = clamp(y, 0, blk->data_dims.y - 1);
  z = clamp(z, 0, blk->data_dims.z - 1);
#if defined(STORAGE_IMAGE)
  return read_imagef(vol, kNearest, (int4)(x, y, z, 0)).x * blk->value_scale;
#else
  const size_t i = ((size_t)z * (size_t)blk->data_dims.y + (size_t)y) * (size_t)blk->data_dims.x + (size_t)x;
  return (float)vol[i];
#endif
}

/* This work-item's pixel of the block's footprint (one work-item per pixel):
 * its frame index and its ray; 0 outside the footprint. */
CLVR_INLINE int footprint_ray(const ClvrCamera* cam, const ClvrBlock* blk, size_t* pixel, float* o, float* d) {
  const int gx = get_global_id(0), gy = get_global_id(1);
  if (gx >= blk->footprint.z || gy >= blk->footprint.w) return 0;
  const int px = blk->footprint.x + gx, py = blk->footprint.y + gy;
  *pixel = (size_t)py * (size_t)cam->width + (size_t)px;
  clvr_pixel_ray(cam, px, py, o, d);
  return 1;
}

/* Adds a work-item's samples to the frame's sample counters (spread over
 * blk.counter_mask + 1 of them by work-group) and to its block's own
 * (CLVR_LEAF_COUNTERS from blk.counter_base). */
CLVR_INLINE void count_taken(__global uint* counters, const ClvrBlock* blk, uint taken) {
  if (!taken) return;
  const int group = get_group_id(1) * get_num_groups(0) + get_group_id(0);
  atomic_add(&counters[group & blk->counter_mask], taken);
  atomic_add(&counters[blk->counter_base + (group & (CLVR_LEAF_COUNTERS - 1))], taken);
}

/* A bound on the values fetch returns for voxels of value at most (`upper`)
 * or at least (!upper) c: c itself from a buffer. From an image of a
 * normalised format the sampler converts c (c / max, or c * (1 / max); the
 * specification allows either, and PoCL's is the second) and fetch scales
 * it back by value_scale, which need not give c: the larger of the two
 * conversions (the smaller for !upper), so that a bound compares equal with
 * the samples of the voxel it came from on either, and never passes them. */
CLVR_INLINE float fetched_bound(const ClvrBlock* blk, float c, int upper) {
#if defined(STORAGE_IMAGE)
  const float s = blk->value_scale;
  if (s != 1.0f && c == c) {
    const float a = fmax(c / s, -1.0f) * s, b = fmax(c * (1.0f / s), -1.0f) * s;
    return upper ? fmax(a, b) : fmin(a, b);
  }
#endif
  return c;
}

/* The data value at voxel position x (global voxel coordinates). */
CLVR_INLINE float sample_value(VOLUME_PARAM, const ClvrBlock* blk, const float* x) {
#if defined(STORAGE_IMAGE) && defined(FILTER_LINEAR)
  /* Clamped to the block's data, as the manual path clamps its indices: a
   * slot may be larger than the block, and a pre-integrated segment's back
   * end may lie just past the volume's faces. */
  const float4 p = (float4)(clamp(x[0] - (float)blk->data_lo.x, 0.0f, (float)(blk->data_dims.x - 1)) + 0.5f,
                            clamp(x[1] - (float)blk->data_lo.y, 0.0f, (float)(blk->data_dims.y - 1)) + 0.5f,
                            clamp(x[2] - (float)blk->data_lo.z, 0.0f, (float)(blk->data_dims.z - 1)) + 0.5f, 0.0f);
  return read_imagef(vol, kLinear, p).x * blk->value_scale;
#else
  int i0[3];
  float f[3];
  clvr_trilinear_base(x, i0, f);
  const int lx = i0[0] - blk->data_lo.x, ly = i0[1] - blk->data_lo.y, lz = i0[2] - blk->data_lo.z;
  float c[8];
  c[0] = fetch(vol, blk, lx, ly, lz);
  c[1] = fetch(vol, blk, lx + 1, ly, lz);
  c[2] = fetch(vol, blk, lx, ly + 1, lz);
  c[3] = fetch(vol, blk, lx + 1, ly + 1, lz);
  c[4] = fetch(vol, blk, lx, ly, lz + 1);
  c[5] = fetch(vol, blk, lx + 1, ly, lz + 1);
  c[6] = fetch(vol, blk, lx, ly + 1, lz + 1);
  c[7] = fetch(vol, blk, lx + 1, ly + 1, lz + 1);
  return clvr_trilinear(c, f);
#endif
}

#if defined(MACRO_SHIFT)
/* The index in the block's cell grid of the macro-cell of owned position
 * x's trilinear base voxel (cells are 1 << MACRO_SHIFT voxels from own_lo;
 * base - own_lo >= 0 for an owned sample), and its cell per axis in c. */
CLVR_INLINE int macro_cell(const ClvrBlock* blk, const float* x, int* c) {
  c[0] = ((int)floor(x[0]) - (int)blk->own_lo.x) >> MACRO_SHIFT;
  c[1] = ((int)floor(x[1]) - (int)blk->own_lo.y) >> MACRO_SHIFT;
  c[2] = ((int)floor(x[2]) - (int)blk->own_lo.z) >> MACRO_SHIFT;
  return (c[2] * blk->macro_dims.y + c[1]) * blk->macro_dims.x + c[0];
}

/* The last sample index (a float, maybe below the current one) before the
 * ray o + t d leaves cell c: every sample from the current one up to it
 * lies inside the cell (one step of margin for rounding). */
CLVR_INLINE float cell_last_sample(const ClvrBlock* blk, const float* o, const float* d, const int* c) {
  const float m = (float)(1 << MACRO_SHIFT);
  const float cell_lo[3] = {blk->own_lo.x + (float)c[0] * m, blk->own_lo.y + (float)c[1] * m,
                            blk->own_lo.z + (float)c[2] * m};
  float t_exit = 3.0e38f;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0f) t_exit = fmin(t_exit, (cell_lo[a] + m - o[a]) / d[a]);
    else if (d[a] < 0.0f) t_exit = fmin(t_exit, (cell_lo[a] - o[a]) / d[a]);
  }
  return floor(t_exit / blk->step) - 1.0f;
}
#endif

#endif
