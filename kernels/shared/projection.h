/* The projection modes of CONVENTIONS.md ("Shading and render modes") as
 * functions the kernels (project.cl, project_cpu.cl, project_merge.cl) and
 * the C++ reference renderer both compile. A ray, a block's part of a ray and
 * a frame pixel all hold one accumulator (v, n): v the maximum (mip), minimum
 * (minip) or sum (average) of the sample values taken, n how many were taken
 * (a float: exact below 2^24 samples per ray). NaN samples are empty and not
 * taken. Accumulators merge by max, min or (sum, count), so blocks merge in
 * any order; a pixel is TF(v) (average: TF(v / n)) through a table without
 * opacity correction, and 0 where n = 0. */
#ifndef CLVR_SHARED_PROJECTION_H
#define CLVR_SHARED_PROJECTION_H

#include "shared/types.h"
#include "shared/sampling.h"

#ifndef __OPENCL_VERSION__
#include <cmath>
#endif

/* The mode numbers (the kernels' -DPROJECT_MODE). */
#define CLVR_PROJECT_MIP 1
#define CLVR_PROJECT_MINIP 2
#define CLVR_PROJECT_AVERAGE 3

/* v of an accumulator that holds no sample: the identity of the merge. */
CLVR_INLINE float clvr_project_identity(int mode) {
  if (mode == CLVR_PROJECT_MIP) return -INFINITY;
  if (mode == CLVR_PROJECT_MINIP) return INFINITY;
  return 0.0f;
}

/* Merges (bv, bn) into (*v, *n); a sample is (value, 1). */
CLVR_INLINE void clvr_project_merge(int mode, float* v, float* n, float bv, float bn) {
  if (mode == CLVR_PROJECT_MIP) *v = bv > *v ? bv : *v;
  else if (mode == CLVR_PROJECT_MINIP) *v = bv < *v ? bv : *v;
  else *v = *v + bv;
  *n = *n + bn;
}

/* Takes one sample value; a NaN value is empty (not taken). */
CLVR_INLINE void clvr_project_add(int mode, float* v, float* n, float value) {
  if (value == value) clvr_project_merge(mode, v, n, value, 1.0f);
}

/* Whether a block whose every value is at most (mip) or at least (minip)
 * `bound` leaves the pixel (v, n) unchanged: it already holds a sample at
 * least (most) that. Never for average: every sample counts. This is the
 * lossless cull test, per pixel in the kernels and per footprint before a
 * block is read. */
CLVR_INLINE int clvr_project_settled(int mode, float v, float n, float bound) {
  if (!(n > 0.0f)) return 0;
  if (mode == CLVR_PROJECT_MIP) return v >= bound;
  if (mode == CLVR_PROJECT_MINIP) return v <= bound;
  return 0;
}

/* Whether a ray may skip a macro-cell whose every value is at most (mip)
 * or at least (minip) `cell_bound`: no sample of it can change the ray's
 * accumulator (v, n) merged with the frame's (fv, fn) in front. The
 * per-sample form of clvr_project_settled, against the extreme of the two
 * (both only grow towards it), and always for a cell of no value (NaN
 * bound: every sample has a NaN corner). Never for average. Lossless, so
 * the pixel stays the reference's; only the count n of a mip or minip ray
 * (which no pixel shows beyond n > 0) comes out lower. */
CLVR_INLINE int clvr_project_cell_settled(int mode, float v, float n, float fv, float fn, float cell_bound) {
  if (mode == CLVR_PROJECT_AVERAGE) return 0;
  if (cell_bound != cell_bound) return 1;
  const int have = n > 0.0f || fn > 0.0f;
  if (mode == CLVR_PROJECT_MIP) return have && (v > fv ? v : fv) >= cell_bound;
  return have && (v < fv ? v : fv) <= cell_bound;
}

/* Whether merging (bv, bn) changes the pixel (v, n)'s colour (for the stats'
 * contributing blocks): a first sample, a new extreme, or any sample of a mean. */
CLVR_INLINE int clvr_project_changes(int mode, float v, float n, float bv, float bn) {
  if (!(bn > 0.0f)) return 0;
  if (!(n > 0.0f) || mode == CLVR_PROJECT_AVERAGE) return 1;
  return mode == CLVR_PROJECT_MIP ? bv > v : bv < v;
}

/* The pixel of accumulator (v, n): premultiplied (a*r, a*g, a*b, a) of the
 * value through `table` (built without opacity correction), 0 without a
 * sample. A mean of +Inf and -Inf samples is NaN: empty, as a NaN sample. */
CLVR_INLINE void clvr_project_resolve(int mode, CLVR_GLOBAL const clvr_float4* table, int size, float lo,
                                      float scale, float v, float n, float* rgba) {
  if (!(n > 0.0f)) {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0f;
    return;
  }
  clvr_classify(table, size, lo, scale, mode == CLVR_PROJECT_AVERAGE ? v / n : v, rgba);
}

#endif
