/* A block's voxels as the GPU-variant kernels (raycast.cl, project.cl) read
 * them: the VOLUME_PARAM kernel argument (a 3D image or a buffer, chosen by
 * STORAGE_IMAGE / STORAGE_BUFFER, voxels of VOXEL_T), a clamped voxel fetch
 * and the trilinear value at a position (the image sampler's filter with
 * FILTER_LINEAR, else clvr_trilinear of 8 fetches). OpenCL only. */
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

#endif
