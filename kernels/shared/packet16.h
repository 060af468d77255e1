/* 16-ray packets for the CPU-variant kernels (raycast_cpu.cl, project_cpu.cl):
 * the 16 rays of a 4x4 pixel packet as the lanes of float16/int16 values.
 * - pixel_rays, position, owns: clvr_pixel_ray, clvr_sample_position and
 *   clvr_owns lane by lane, the same float operations; packet_rays, a
 *   work-item's packet of footprint pixels and their rays; count_taken16,
 *   the samples a packet took into the block's counters.
 * - owned_interval: per ray the exact interval [first, last] of owned sample
 *   indices, found once: positions o + ((float)n*step)*d are monotone in n on
 *   every axis (each float operation is), so the samples clvr_owns accepts
 *   within clvr_sample_range's conservative range are one interval; a few
 *   samples at its ends are tested and the interior needs no ownership test.
 * - sample16: trilinear values of a buffer block of VOXEL_T (VOXEL_IS_FLOAT
 *   for float data) at 16 positions; inside the owned interval the base voxel
 *   floor(x) lies in the block's data, so only its +1 neighbour is clamped.
 * - macro_cell16, skip_cell16 (with -DMACRO_SHIFT): the macro-cell of 16
 *   owned positions, and where a lane goes on after the cell it skips
 *   (block_sample.h's macro_cell and cell_last_sample, lane by lane).
 * Everything is inlined: PoCL does not inline plain functions by itself.
 * OpenCL only. */
#ifndef CLVR_SHARED_PACKET16_H
#define CLVR_SHARED_PACKET16_H

#include "shared/types.h"
#include "shared/sampling.h"

#define INL inline __attribute__((always_inline))
#define LANES 16
#define V(v, i) ((v).s0##i)

/* 16 loads p[idx.sK] as a float16 (the compiler emits gathers or scalar loads). */
#define VEC16_(T) T##16
#define VEC16(T) VEC16_(T)
#define GATHER16(T, p, idx)                                                                                    \
  convert_float16((VEC16(T))(p[(idx).s0], p[(idx).s1], p[(idx).s2], p[(idx).s3], p[(idx).s4], p[(idx).s5],       \
                          p[(idx).s6], p[(idx).s7], p[(idx).s8], p[(idx).s9], p[(idx).sa], p[(idx).sb],       \
                          p[(idx).sc], p[(idx).sd], p[(idx).se], p[(idx).sf]))
#define GATHERF16(p, idx)                                                                                      \
  ((float16)(p[(idx).s0], p[(idx).s1], p[(idx).s2], p[(idx).s3], p[(idx).s4], p[(idx).s5], p[(idx).s6],       \
             p[(idx).s7], p[(idx).s8], p[(idx).s9], p[(idx).sa], p[(idx).sb], p[(idx).sc], p[(idx).sd],       \
             p[(idx).se], p[(idx).sf]))

typedef struct {
  float16 x, y, z;
} vec3x16;

/* any() of a mask as an OR tree of vector halves (PoCL's any() tests the
 * lanes one by one). */
INL int any16(int16 m) {
  const int8 a = m.lo | m.hi;
  const int4 b = a.lo | a.hi;
  const int2 c = b.lo | b.hi;
  return (c.x | c.y) < 0;
}

/* clvr_pixel_ray for 16 pixels, the same float operations lane by lane. */
INL void pixel_rays(const ClvrCamera* cam, int16 px, int16 py, vec3x16* o, vec3x16* d) {
  const float16 u = (convert_float16(px) + 0.5f) / (float)cam->width * 2.0f - 1.0f;
  const float16 v = 1.0f - (convert_float16(py) + 0.5f) / (float)cam->height * 2.0f;
  vec3x16 wo, wd;
  if (cam->ortho) {
    wo.x = cam->eye.x + u * cam->right.x + v * cam->up.x;
    wo.y = cam->eye.y + u * cam->right.y + v * cam->up.y;
    wo.z = cam->eye.z + u * cam->right.z + v * cam->up.z;
    wd.x = (float16)cam->forward.x;
    wd.y = (float16)cam->forward.y;
    wd.z = (float16)cam->forward.z;
  } else {
    wo.x = (float16)cam->eye.x;
    wo.y = (float16)cam->eye.y;
    wo.z = (float16)cam->eye.z;
    wd.x = cam->forward.x + u * cam->right.x + v * cam->up.x;
    wd.y = cam->forward.y + u * cam->right.y + v * cam->up.y;
    wd.z = cam->forward.z + u * cam->right.z + v * cam->up.z;
    const float16 len = sqrt(wd.x * wd.x + wd.y * wd.y + wd.z * wd.z);
    wd.x = wd.x / len;
    wd.y = wd.y / len;
    wd.z = wd.z / len;
  }
  o->x = (wo.x - cam->origin.x) * cam->inv_spacing.x;
  o->y = (wo.y - cam->origin.y) * cam->inv_spacing.y;
  o->z = (wo.z - cam->origin.z) * cam->inv_spacing.z;
  d->x = wd.x * cam->inv_spacing.x;
  d->y = wd.y * cam->inv_spacing.y;
  d->z = wd.z * cam->inv_spacing.z;
}

/* This work-item's 4x4 packet of the block's footprint (one work-item per
 * packet, global = ceil(footprint.zw / 4)): which lanes lie in the
 * footprint, their pixels' frame indices (0 for the others) and their rays.
 * 0 when no lane does (the work-item has nothing to do). */
INL int packet_rays(const ClvrCamera* cam, const ClvrBlock* b, int16* inside, int16* pixel, vec3x16* o,
                    vec3x16* d) {
  const int16 lane = (int16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const int16 gx = (int)get_global_id(0) * 4 + (lane & 3), gy = (int)get_global_id(1) * 4 + (lane >> 2);
  *inside = (gx < b->footprint.z) & (gy < b->footprint.w);
  if (!any16(*inside)) return 0;
  const int16 px = b->footprint.x + gx, py = b->footprint.y + gy;
  *pixel = select((int16)0, py * cam->width + px, *inside);
  pixel_rays(cam, px, py, o, d);
  return 1;
}

/* Adds the samples the packet's lanes took to the frame's sample counters
 * and the block's own, as count_taken. */
INL void count_taken16(__global uint* counters, const ClvrBlock* b, int16 taken) {
  const uint n = (uint)(taken.s0 + taken.s1 + taken.s2 + taken.s3 + taken.s4 + taken.s5 + taken.s6 + taken.s7 + taken.s8 +
                        taken.s9 + taken.sa + taken.sb + taken.sc + taken.sd + taken.se + taken.sf);
  if (!n) return;
  const int group = get_group_id(1) * get_num_groups(0) + get_group_id(0);
  atomic_add(&counters[group & b->counter_mask], n);
  atomic_add(&counters[b->counter_base + (group & (CLVR_LEAF_COUNTERS - 1))], n);
}

/* clvr_sample_position for 16 rays. */
INL vec3x16 position(const vec3x16* o, const vec3x16* d, int16 n, float step) {
  const float16 t = convert_float16(n) * step;
  vec3x16 x;
  x.x = o->x + t * d->x;
  x.y = o->y + t * d->y;
  x.z = o->z + t * d->z;
  return x;
}

/* clvr_sample_range's slab test on one axis, for 16 rays. */
INL void slab(float16 o, float16 d, float lo, float hi, float16* tmin, float16* tmax, int16* hit) {
  const int16 zero = d == 0.0f;
  const float16 t1 = (lo - o) / d, t2 = (hi - o) / d;
  *hit = *hit & (~zero | ((o >= lo) & (o <= hi)));
  *tmin = select(*tmin, fmax(*tmin, fmin(t1, t2)), ~zero);
  *tmax = select(*tmax, fmin(*tmax, fmax(t1, t2)), ~zero);
}

/* clvr_owns for 16 positions: -1 where owned. */
INL int16 owns(const vec3x16* x, const ClvrBlock* b) {
  const int16 cx = b->own_closed.x ? x->x <= b->own_hi.x : x->x < b->own_hi.x;
  const int16 cy = b->own_closed.y ? x->y <= b->own_hi.y : x->y < b->own_hi.y;
  const int16 cz = b->own_closed.z ? x->z <= b->own_hi.z : x->z < b->own_hi.z;
  return (x->x >= b->own_lo.x) & (x->y >= b->own_lo.y) & (x->z >= b->own_lo.z) & cx & cy & cz;
}

/* The exact owned interval [*first, *last] of each ray (empty: first > last),
 * within clvr_sample_range's range, for the lanes in `live`. */
INL void owned_interval(const vec3x16* o, const vec3x16* d, const ClvrBlock* b, int16 live, int16* first,
                        int16* last) {
  float16 tmin = 0.0f, tmax = 3.0e38f;
  int16 hit = live;
  slab(o->x, d->x, b->own_lo.x, b->own_hi.x, &tmin, &tmax, &hit);
  slab(o->y, d->y, b->own_lo.y, b->own_hi.y, &tmin, &tmax, &hit);
  slab(o->z, d->z, b->own_lo.z, b->own_hi.z, &tmin, &tmax, &hit);
  hit &= tmin <= tmax;
  float16 f = fmax(ceil(tmin / b->step) - 2.0f, 0.0f);
  float16 l = fmin(floor(tmax / b->step) + 2.0f, (float)0x7fffff00);
  hit &= f <= l;
  int16 n0 = select((int16)1, convert_int16(select((float16)0.0f, f, hit)), hit);
  int16 n1 = select((int16)0, convert_int16(select((float16)0.0f, l, hit)), hit);
  /* Forward to the first owned sample, then back to the last one. */
  int16 scan = n0 <= n1;
  while (any16(scan)) {
    const vec3x16 x = position(o, d, n0, b->step);
    scan &= ~owns(&x, b);
    n0 = select(n0, n0 + 1, scan);
    scan &= n0 <= n1;
  }
  scan = n0 <= n1;
  while (any16(scan)) {
    const vec3x16 x = position(o, d, n1, b->step);
    scan &= ~owns(&x, b);
    n1 = select(n1, n1 - 1, scan);
    scan &= n0 <= n1;
  }
  *first = n0;
  *last = n1;
}

#if !defined(VOXEL_IS_FLOAT)
/* A 32-bit word at any byte address (x86 loads need no alignment). */
typedef uint uint_unaligned __attribute__((aligned(1)));

/* The 32-bit word at voxel index i of each lane of 8- or 16-bit data: voxel
 * i in its low bits, voxel i+1 above it (one gather for both x corners; the
 * buffer slot has kBufferSlotPadding bytes past its last voxel). */
INL uint16 words16(__global const uchar* bytes, int16 i) {
  const int16 b = i * (int)sizeof(VOXEL_T);
#define W(k) (*(__global const uint_unaligned*)(bytes + b.s##k))
  return (uint16)(W(0), W(1), W(2), W(3), W(4), W(5), W(6), W(7), W(8), W(9), W(a), W(b), W(c), W(d), W(e), W(f));
#undef W
}

/* The two voxels of words16 as floats, by VOXEL_T (constant-folded). */
INL void unpack16(uint16 w, float16* lo, float16* hi) {
  if (sizeof(VOXEL_T) == 1) {
    *lo = convert_float16(w & 0xffu);
    *hi = convert_float16((w >> 8) & 0xffu);
  } else if ((VOXEL_T)-1 < (VOXEL_T)0) {
    *lo = convert_float16(as_int16(w << 16) >> 16);
    *hi = convert_float16(as_int16(w) >> 16);
  } else {
    *lo = convert_float16(w & 0xffffu);
    *hi = convert_float16(w >> 16);
  }
}
#endif

/* Trilinear interpolation of the block's data at 16 positions, indices
 * relative to the data box. `interior`: every base voxel lies in the data
 * (owned samples), so only the +1 neighbours are clamped; otherwise (a
 * pre-integrated segment's back end) both are, as raycast.cl's fetch does. */
INL float16 sample16(__global const VOXEL_T* vol, const ClvrBlock* b, const vec3x16* x, int16 live, int interior) {
  const float16 flx = floor(x->x), fly = floor(x->y), flz = floor(x->z);
  const float16 fx = x->x - flx, fy = x->y - fly, fz = x->z - flz;
  const int16 hx = (int16)(b->data_dims.x - 1), hy = (int16)(b->data_dims.y - 1), hz = (int16)(b->data_dims.z - 1);
  int16 lx = select((int16)0, convert_int16(flx) - b->data_lo.x, live);
  int16 ly = select((int16)0, convert_int16(fly) - b->data_lo.y, live);
  int16 lz = select((int16)0, convert_int16(flz) - b->data_lo.z, live);
  int16 ux = min(lx + 1, hx), uy = min(ly + 1, hy), uz = min(lz + 1, hz);
  if (!interior) {
    lx = clamp(lx, (int16)0, hx);
    ly = clamp(ly, (int16)0, hy);
    lz = clamp(lz, (int16)0, hz);
    ux = max(ux, 0);
    uy = max(uy, 0);
    uz = max(uz, 0);
  }
  const int nx = b->data_dims.x, nxy = b->data_dims.x * b->data_dims.y;
  const int16 y0 = ly * nx, y1 = uy * nx, z0 = lz * nxy, z1 = uz * nxy;
  const int16 i00 = z0 + y0, i10 = z0 + y1, i01 = z1 + y0, i11 = z1 + y1;
#if defined(VOXEL_IS_FLOAT)
  const float16 c0 = GATHER16(VOXEL_T, vol, i00 + lx), c1 = GATHER16(VOXEL_T, vol, i00 + ux);
  const float16 c2 = GATHER16(VOXEL_T, vol, i10 + lx), c3 = GATHER16(VOXEL_T, vol, i10 + ux);
  const float16 c4 = GATHER16(VOXEL_T, vol, i01 + lx), c5 = GATHER16(VOXEL_T, vol, i01 + ux);
  const float16 c6 = GATHER16(VOXEL_T, vol, i11 + lx), c7 = GATHER16(VOXEL_T, vol, i11 + ux);
#else
  /* ux is lx or lx + 1: where the clamp made it lx, the +x corner is c0's voxel. */
  const int16 same = ux == lx;
  __global const uchar* bytes = (__global const uchar*)vol;
  float16 c0, c1, c2, c3, c4, c5, c6, c7;
  unpack16(words16(bytes, i00 + lx), &c0, &c1);
  unpack16(words16(bytes, i10 + lx), &c2, &c3);
  unpack16(words16(bytes, i01 + lx), &c4, &c5);
  unpack16(words16(bytes, i11 + lx), &c6, &c7);
  c1 = select(c1, c0, same);
  c3 = select(c3, c2, same);
  c5 = select(c5, c4, same);
  c7 = select(c7, c6, same);
#endif
  /* clvr_lerp8, lane by lane. */
  const float16 x00 = c0 + (c1 - c0) * fx, x10 = c2 + (c3 - c2) * fx;
  const float16 x01 = c4 + (c5 - c4) * fx, x11 = c6 + (c7 - c6) * fx;
  const float16 ya = x00 + (x10 - x00) * fy, yb = x01 + (x11 - x01) * fy;
  float16 r = ya + (yb - ya) * fz;
#if defined(VOXEL_IS_FLOAT)
  /* clvr_trilinear's non-finite rule for the lanes whose plain result is not
   * finite (only float data has such corners). */
  const int16 odd = live & ~((r - r) == 0.0f);
  if (any16(odd)) {
    float cs[8][LANES], fs[3][LANES], rs[LANES];
    vstore16(c0, 0, cs[0]); vstore16(c1, 0, cs[1]); vstore16(c2, 0, cs[2]); vstore16(c3, 0, cs[3]);
    vstore16(c4, 0, cs[4]); vstore16(c5, 0, cs[5]); vstore16(c6, 0, cs[6]); vstore16(c7, 0, cs[7]);
    vstore16(fx, 0, fs[0]); vstore16(fy, 0, fs[1]); vstore16(fz, 0, fs[2]);
    vstore16(r, 0, rs);
    for (int k = 0; k < LANES; ++k) {
      float c[8] = {cs[0][k], cs[1][k], cs[2][k], cs[3][k], cs[4][k], cs[5][k], cs[6][k], cs[7][k]};
      const float f[3] = {fs[0][k], fs[1][k], fs[2][k]};
      if (rs[k] - rs[k] != 0.0f) rs[k] = clvr_trilinear(c, f);
    }
    r = vload16(0, rs);
  }
#endif
  return r;
}

#if defined(MACRO_SHIFT)
/* The index in the block's cell grid of the macro-cells of 16 owned
 * positions' trilinear base voxels, and their cells per axis (0 for lanes
 * not `live`). */
INL int16 macro_cell16(const ClvrBlock* b, const vec3x16* x, int16 live, int16* cx, int16* cy, int16* cz) {
  *cx = select((int16)0, (convert_int16(floor(x->x)) - (int)b->own_lo.x) >> MACRO_SHIFT, live);
  *cy = select((int16)0, (convert_int16(floor(x->y)) - (int)b->own_lo.y) >> MACRO_SHIFT, live);
  *cz = select((int16)0, (convert_int16(floor(x->z)) - (int)b->own_lo.z) >> MACRO_SHIFT, live);
  return (*cz * b->macro_dims.y + *cy) * b->macro_dims.x + *cx;
}

/* The ray's exit distance from cell c on one axis (cell_last_sample's):
 * one division by the face the ray leaves by, the same float operations. */
INL float16 cell_exit16(float16 t_exit, float16 o, float16 d, float lo, int16 c) {
  const float m = (float)(1 << MACRO_SHIFT);
  const float16 cell_lo = lo + convert_float16(c) * m;
  const float16 face = select(cell_lo, cell_lo + m, d > 0.0f);
  return select(t_exit, fmin(t_exit, (face - o) / d), d != 0.0f);
}

/* block_sample.h's cell_last_sample for 16 rays in cells (cx, cy, cz). */
INL float16 cell_last16(const vec3x16* o, const vec3x16* d, const ClvrBlock* b, int16 cx, int16 cy, int16 cz) {
  float16 t_exit = 3.0e38f;
  t_exit = cell_exit16(t_exit, o->x, d->x, b->own_lo.x, cx);
  t_exit = cell_exit16(t_exit, o->y, d->y, b->own_lo.y, cy);
  t_exit = cell_exit16(t_exit, o->z, d->z, b->own_lo.z, cz);
  return floor(t_exit / b->step) - 1.0f;
}

/* The sample the lanes in `skip` go on from after their cell (cx, cy, cz):
 * the one after the last sample before the ray leaves the cell, at most
 * last + 1, where that is past sample n; `next` for the other lanes. */
INL int16 skip_cell16(const vec3x16* o, const vec3x16* d, const ClvrBlock* b, int16 n, int16 last, int16 next,
                      int16 skip, int16 cx, int16 cy, int16 cz) {
  const float16 jump = cell_last16(o, d, b, cx, cy, cz);
  const int16 to = convert_int16(fmin(jump, convert_float16(last))) + 1;
  return select(next, to, skip & (jump > convert_float16(n)));
}
#endif

#endif
