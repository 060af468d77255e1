/* The sampling rules of CONVENTIONS.md as functions that the kernels and the
 * C++ reference renderer both compile, so a sample's position, its owner block
 * and its classification are computed by the same expressions everywhere.
 * Both sides compile with floating-point contraction off (FP_CONTRACT OFF in
 * the kernels, -ffp-contract=off on the host) and, where the device offers it,
 * correctly rounded division and sqrt; then a sample position is the same
 * float on the host and on the device, and the half-open ownership test gives
 * every sample to exactly one block. All positions are in voxel coordinates
 * x = (p - origin) / spacing; t stays a world-space distance. */
#ifndef CLVR_SHARED_SAMPLING_H
#define CLVR_SHARED_SAMPLING_H

#include "shared/types.h"

#ifndef __OPENCL_VERSION__
#include <cmath>
#define CLVR_SQRT std::sqrt
#define CLVR_FLOOR std::floor
#define CLVR_CEIL std::ceil
#else
#define CLVR_SQRT sqrt
#define CLVR_FLOOR floor
#define CLVR_CEIL ceil
#endif

/* The ray of pixel (px, py), sampled at the pixel's centre: origin o and
 * direction d in voxel coordinates, so that x(t) = o + t*d. */
CLVR_INLINE void clvr_pixel_ray(const ClvrCamera* cam, int px, int py, float* o, float* d) {
  const float u = ((float)px + 0.5f) / (float)cam->width * 2.0f - 1.0f;
  const float v = 1.0f - ((float)py + 0.5f) / (float)cam->height * 2.0f;
  float wo[3], wd[3];
  if (cam->ortho) {
    wo[0] = cam->eye.x + u * cam->right.x + v * cam->up.x;
    wo[1] = cam->eye.y + u * cam->right.y + v * cam->up.y;
    wo[2] = cam->eye.z + u * cam->right.z + v * cam->up.z;
    wd[0] = cam->forward.x;
    wd[1] = cam->forward.y;
    wd[2] = cam->forward.z;
  } else {
    wo[0] = cam->eye.x;
    wo[1] = cam->eye.y;
    wo[2] = cam->eye.z;
    wd[0] = cam->forward.x + u * cam->right.x + v * cam->up.x;
    wd[1] = cam->forward.y + u * cam->right.y + v * cam->up.y;
    wd[2] = cam->forward.z + u * cam->right.z + v * cam->up.z;
    const float len = CLVR_SQRT(wd[0] * wd[0] + wd[1] * wd[1] + wd[2] * wd[2]);
    wd[0] = wd[0] / len;
    wd[1] = wd[1] / len;
    wd[2] = wd[2] / len;
  }
  o[0] = (wo[0] - cam->origin.x) * cam->inv_spacing.x;
  o[1] = (wo[1] - cam->origin.y) * cam->inv_spacing.y;
  o[2] = (wo[2] - cam->origin.z) * cam->inv_spacing.z;
  d[0] = wd[0] * cam->inv_spacing.x;
  d[1] = wd[1] * cam->inv_spacing.y;
  d[2] = wd[2] * cam->inv_spacing.z;
}

/* Position of sample n of a ray: the sample at world distance n*step. */
CLVR_INLINE void clvr_sample_position(const float* o, const float* d, int n, float step, float* x) {
  const float t = (float)n * step;
  x[0] = o[0] + t * d[0];
  x[1] = o[1] + t * d[1];
  x[2] = o[2] + t * d[2];
}

/* A conservative range [*n0, *n1] of sample indices whose positions may lie in
 * the box [lo, hi]; the caller tests each sample exactly. Returns 0 when the
 * ray misses the box. The range is widened by two samples so that rounding in
 * the slab test never drops a sample the exact test would keep. */
CLVR_INLINE int clvr_sample_range(const float* o, const float* d, const float* lo, const float* hi,
                                  float step, int max_samples, int* n0, int* n1) {
  float tmin = 0.0f;
  float tmax = 3.0e38f;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {
      if (o[a] < lo[a] || o[a] > hi[a]) return 0;
    } else {
      float t1 = (lo[a] - o[a]) / d[a];
      float t2 = (hi[a] - o[a]) / d[a];
      if (t1 > t2) { const float s = t1; t1 = t2; t2 = s; }
      if (t1 > tmin) tmin = t1;
      if (t2 < tmax) tmax = t2;
    }
  }
  if (tmin > tmax) return 0;
  float first = CLVR_CEIL(tmin / step) - 2.0f;
  float last = CLVR_FLOOR(tmax / step) + 2.0f;
  if (first < 0.0f) first = 0.0f;
  if (last > (float)max_samples) last = (float)max_samples;
  if (first > last) return 0;
  *n0 = (int)first;
  *n1 = (int)last;
  return 1;
}

/* Whether the ray of pixel (px, py) may take a sample in the box [lo, hi]
 * (clvr_sample_range): the cull tests made before a block is read count only
 * the pixels whose rays meet the block, not its whole footprint rectangle. */
CLVR_INLINE int clvr_pixel_meets_box(const ClvrCamera* cam, int px, int py, const float* lo, const float* hi,
                                     float step) {
  float o[3], d[3];
  clvr_pixel_ray(cam, px, py, o, d);
  int n0, n1;
  return clvr_sample_range(o, d, lo, hi, step, 0x7fffff00, &n0, &n1);
}

/* Whether position x lies in the half-open region [lo, hi) (closed at hi on
 * the axes where closed[a] is set: the blocks touching the volume's upper
 * faces own those faces). */
CLVR_INLINE int clvr_owns(const float* x, const float* lo, const float* hi, const int* closed) {
  for (int a = 0; a < 3; ++a) {
    if (x[a] < lo[a]) return 0;
    if (closed[a] ? x[a] > hi[a] : x[a] >= hi[a]) return 0;
  }
  return 1;
}

/* Trilinear weights: base voxel i0 = floor(x) and fractions f; the neighbour
 * i0 + 1 is clamped by the caller to the last voxel of the volume. */
CLVR_INLINE void clvr_trilinear_base(const float* x, int* i0, float* f) {
  for (int a = 0; a < 3; ++a) {
    const float fl = CLVR_FLOOR(x[a]);
    i0[a] = (int)fl;
    f[a] = x[a] - fl;
  }
}

/* The plain trilinear interpolation of the 8 corners c[(dz*2 + dy)*2 + dx]. */
CLVR_INLINE float clvr_lerp8(const float* c, const float* f) {
  const float x00 = c[0] + (c[1] - c[0]) * f[0];
  const float x10 = c[2] + (c[3] - c[2]) * f[0];
  const float x01 = c[4] + (c[5] - c[4]) * f[0];
  const float x11 = c[6] + (c[7] - c[6]) * f[0];
  const float y0 = x00 + (x10 - x00) * f[1];
  const float y1 = x01 + (x11 - x01) * f[1];
  return y0 + (y1 - y0) * f[2];
}

/* Trilinear interpolation with the non-finite rule (float data):
 * - a NaN corner makes the sample NaN, which classifies as empty;
 * - an infinite corner with positive weight makes the sample that infinity
 *   (+Inf and -Inf together: NaN, empty), which classifies as the transfer
 *   function's end;
 * - an infinite corner with zero weight does not contribute.
 * Finite corners take the plain path: any non-finite corner makes the plain
 * result non-finite (x - Inf and Inf * 0 are), so one test on the result
 * sends exactly those samples to the rule. */
CLVR_INLINE float clvr_trilinear(const float* c, const float* f) {
  const float r = clvr_lerp8(c, f);
  if (r - r == 0.0f) return r;  /* finite (NaN - NaN and Inf - Inf are NaN) */
  float g[8];
  float pos = 0.0f, neg = 0.0f;
  int npos = 0, nneg = 0;
  for (int k = 0; k < 8; ++k) {
    g[k] = c[k];
    if (!(c[k] == c[k])) return c[k];
    if (c[k] - c[k] != 0.0f) {
      const int weighted = ((k & 1) ? f[0] > 0.0f : f[0] < 1.0f) && ((k & 2) ? f[1] > 0.0f : f[1] < 1.0f) &&
                           ((k & 4) ? f[2] > 0.0f : f[2] < 1.0f);
      if (weighted && c[k] > 0.0f) { pos = c[k]; ++npos; }
      if (weighted && c[k] < 0.0f) { neg = c[k]; ++nneg; }
      g[k] = 0.0f;
    }
  }
  if (npos > 0 && nneg > 0) return pos + neg; /* Inf + -Inf: NaN */
  if (npos > 0) return pos;
  if (nneg > 0) return neg;
  return clvr_lerp8(g, f); /* may still overflow for huge finite corners: then Inf or NaN, as above */
}

/* Classifies a data value through the transfer-function table: premultiplied
 * RGB and opacity already corrected for the step (see
 * src/render/transfer_function.h), linearly interpolated between entries and
 * clamped at the ends. A NaN value is empty. */
CLVR_INLINE void clvr_classify(CLVR_GLOBAL const clvr_float4* table, int size, float lo, float scale,
                               float value, float* rgba) {
  if (!(value == value)) {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0f;
    return;
  }
  float u = (value - lo) * scale;
  if (!(u == u)) u = 0.0f; /* +-Inf times a zero scale (single-point table) */
  if (u < 0.0f) u = 0.0f;
  if (u > (float)(size - 1)) u = (float)(size - 1);
  int i = (int)u;
  if (i > size - 2) i = size - 2;
  const float f = u - (float)i;
  const clvr_float4 a = table[i];
  const clvr_float4 b = table[i + 1];
  rgba[0] = a.x + (b.x - a.x) * f;
  rgba[1] = a.y + (b.y - a.y) * f;
  rgba[2] = a.z + (b.z - a.z) * f;
  rgba[3] = a.w + (b.w - a.w) * f;
}

/* Pre-integrated classification (Engel et al. 2001): sample n stands for the
 * segment from sample n to sample n+1, along which the data is taken to vary
 * linearly from the front value sf to the back value sb. The table holds,
 * for size x size (front, back) pairs at entry (i, j) = table[j*size + i],
 * the segment's premultiplied RGB and opacity integrated for the step; it is
 * bilinearly interpolated and clamped at the ends like the 1D table. A
 * segment with a NaN end is empty. */
CLVR_INLINE void clvr_classify_preint(CLVR_GLOBAL const clvr_float4* table, int size, float lo, float scale,
                                      float sf, float sb, float* rgba) {
  if (!(sf == sf) || !(sb == sb)) {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0f;
    return;
  }
  float u = (sf - lo) * scale, w = (sb - lo) * scale;
  if (!(u == u)) u = 0.0f;
  if (!(w == w)) w = 0.0f;
  const float top = (float)(size - 1);
  u = u < 0.0f ? 0.0f : (u > top ? top : u);
  w = w < 0.0f ? 0.0f : (w > top ? top : w);
  int i = (int)u, j = (int)w;
  if (i > size - 2) i = size - 2;
  if (j > size - 2) j = size - 2;
  const float fu = u - (float)i, fw = w - (float)j;
  const clvr_float4 a = table[j * size + i];
  const clvr_float4 b = table[j * size + i + 1];
  const clvr_float4 c = table[(j + 1) * size + i];
  const clvr_float4 e = table[(j + 1) * size + i + 1];
  const float a0 = a.x + (b.x - a.x) * fu, a1 = a.y + (b.y - a.y) * fu;
  const float a2 = a.z + (b.z - a.z) * fu, a3 = a.w + (b.w - a.w) * fu;
  const float c0 = c.x + (e.x - c.x) * fu, c1 = c.y + (e.y - c.y) * fu;
  const float c2 = c.z + (e.z - c.z) * fu, c3 = c.w + (e.w - c.w) * fu;
  rgba[0] = a0 + (c0 - a0) * fw;
  rgba[1] = a1 + (c1 - a1) * fw;
  rgba[2] = a2 + (c2 - a2) * fw;
  rgba[3] = a3 + (c3 - a3) * fw;
}

/* The back end xb of sample n's segment. While a step moves less than 0.99
 * voxel on every axis this is sample n+1's own position (returns 1: its
 * value is the next segment's front value), which the 2 ghost voxels of the
 * block owning sample n cover. For longer steps the back end is pulled in to
 * 0.99 voxel along the ray from x = sample n (returns 0): the segment keeps
 * the full step length but takes its back value there, so every path
 * evaluates it inside the owning block's ghosts. */
CLVR_INLINE int clvr_segment_end(const float* o, const float* d, int n, float step, const float* x, float* xb) {
  float dmax = d[0] < 0.0f ? -d[0] : d[0];
  const float d1 = d[1] < 0.0f ? -d[1] : d[1], d2 = d[2] < 0.0f ? -d[2] : d[2];
  if (d1 > dmax) dmax = d1;
  if (d2 > dmax) dmax = d2;
  if (dmax * step <= 0.99f) {
    clvr_sample_position(o, d, n + 1, step, xb);
    return 1;
  }
  const float s = 0.99f / dmax;
  xb[0] = x[0] + d[0] * s;
  xb[1] = x[1] + d[1] * s;
  xb[2] = x[2] + d[2] * s;
  return 0;
}

/* Front-to-back "under" compositing of premultiplied src behind dst. */
CLVR_INLINE void clvr_under(float* dst, const float* src) {
  const float k = 1.0f - dst[3];
  dst[0] = dst[0] + k * src[0];
  dst[1] = dst[1] + k * src[1];
  dst[2] = dst[2] + k * src[2];
  dst[3] = dst[3] + k * src[3];
}

#endif
