/* Ray casts one block into its block image: the CPU variant of raycast.cl.
 * Same arguments, samples, classification and outputs as raycast.cl over a
 * buffer; only the shape of the work differs, for a CPU device's SIMD units:
 * - Launch: 2D over the block's footprint in packets of 4x4 pixels, one
 *   work-item per packet (global = ceil(footprint.zw / 4)); the 16 rays of a
 *   packet are the lanes of float16/int16 variables, stepped together.
 * - Per ray the exact interval [first, last] of owned sample indices is found
 *   once: positions o + ((float)n*step)*d are monotone in n on every axis
 *   (each float operation is), so the samples clvr_owns accepts within
 *   clvr_sample_range's conservative range are one interval; a few samples at
 *   its ends are tested and the interior needs no ownership test.
 * - Inside that interval the base voxel floor(x) lies in the block's data, so
 *   only its +1 neighbour is clamped (at the volume's closed upper faces).
 * - Empty macro-cells: a lane whose sample lies in one adds nothing (masked,
 *   not counted, exactly as raycast.cl skips it) and jumps to the last sample
 *   before its ray leaves the cell, by raycast.cl's formula. A block whose
 *   cells are all occupied (blk.macro_full) skips the lookup.
 * - Everything is inlined: PoCL does not inline plain functions by itself.
 * Build options: -DVOXEL_T=uchar|ushort|short|float, -DCLASSIFY_PREINTEGRATED,
 * -DMACRO_SHIFT=log2 of the macro-cell edge. Buffers only. */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"
#include "shared/packet16.h" /* rays, owned intervals and trilinear samples of 16-ray packets */

typedef struct {
  float16 r, g, b, a;
} rgba16;

/* Table entry lookups: component c of entries idx (float4s as floats). */
#define TF16(tf, idx, c) GATHERF16(tf, ((idx) * 4 + (c)))

/* clvr_classify for 16 values. */
INL rgba16 classify16(__global const float* tf, const ClvrBlock* b, float16 value) {
  const int16 nan = isnan(value);
  float16 u = (value - b->tf_lo) * b->tf_scale;
  u = select(u, (float16)0.0f, isnan(u));
  u = clamp(u, 0.0f, (float)(b->tf_size - 1));
  const int16 i = min(convert_int16(u), b->tf_size - 2);
  const float16 f = u - convert_float16(i);
  rgba16 o;
  const float16 ar = TF16(tf, i, 0), ag = TF16(tf, i, 1), ab = TF16(tf, i, 2), aa = TF16(tf, i, 3);
  const int16 j = i + 1;
  const float16 br = TF16(tf, j, 0), bg = TF16(tf, j, 1), bb = TF16(tf, j, 2), ba = TF16(tf, j, 3);
  o.r = select(ar + (br - ar) * f, (float16)0.0f, nan);
  o.g = select(ag + (bg - ag) * f, (float16)0.0f, nan);
  o.b = select(ab + (bb - ab) * f, (float16)0.0f, nan);
  o.a = select(aa + (ba - aa) * f, (float16)0.0f, nan);
  return o;
}

/* clvr_classify_preint for 16 segments. */
INL rgba16 classify_preint16(__global const float* tf, const ClvrBlock* b, float16 sf, float16 sb) {
  const int16 nan = isnan(sf) | isnan(sb);
  float16 u = (sf - b->tf_lo) * b->tf_scale, w = (sb - b->tf_lo) * b->tf_scale;
  u = select(u, (float16)0.0f, isnan(u));
  w = select(w, (float16)0.0f, isnan(w));
  const float top = (float)(b->tf_size - 1);
  u = clamp(u, 0.0f, top);
  w = clamp(w, 0.0f, top);
  const int16 i = min(convert_int16(u), b->tf_size - 2), j = min(convert_int16(w), b->tf_size - 2);
  const float16 fu = u - convert_float16(i), fw = w - convert_float16(j);
  const int16 ia = j * b->tf_size + i, ic = ia + b->tf_size;
  rgba16 o;
#define PREINT_CHANNEL(out, c)                                                                          \
  {                                                                                                    \
    const float16 a = TF16(tf, ia, c), bb = TF16(tf, ia + 1, c);                                       \
    const float16 cc = TF16(tf, ic, c), e = TF16(tf, ic + 1, c);                                       \
    const float16 a0 = a + (bb - a) * fu, c0 = cc + (e - cc) * fu;                                     \
    out = select(a0 + (c0 - a0) * fw, (float16)0.0f, nan);                                             \
  }
  PREINT_CHANNEL(o.r, 0)
  PREINT_CHANNEL(o.g, 1)
  PREINT_CHANNEL(o.b, 2)
  PREINT_CHANNEL(o.a, 3)
#undef PREINT_CHANNEL
  return o;
}

/* clvr_under of c for the lanes in `take`, each counted; a lane whose
 * opacity with the frame in front reaches ert stops (raycast.cl's rule). */
INL void composite16(rgba16* acc, int16* taken, int16* active, rgba16 c, int16 take, float16 front, float ert) {
  const float16 k = 1.0f - acc->a;
  acc->r = select(acc->r, acc->r + k * c.r, take);
  acc->g = select(acc->g, acc->g + k * c.g, take);
  acc->b = select(acc->b, acc->b + k * c.b, take);
  acc->a = select(acc->a, acc->a + k * c.a, take);
  *taken -= take;
  *active &= ~(take & (front + (1.0f - front) * acc->a >= ert));
}

/* Occupancy of the macro-cells of 16 owned positions (-1: occupied). */
INL int16 occupied16(__global const uchar* macro, const ClvrBlock* b, const vec3x16* x, int16 live, int16* cx,
                     int16* cy, int16* cz) {
  *cx = select((int16)0, (convert_int16(floor(x->x)) - (int)b->own_lo.x) >> MACRO_SHIFT, live);
  *cy = select((int16)0, (convert_int16(floor(x->y)) - (int)b->own_lo.y) >> MACRO_SHIFT, live);
  *cz = select((int16)0, (convert_int16(floor(x->z)) - (int)b->own_lo.z) >> MACRO_SHIFT, live);
  const int16 cell = (*cz * b->macro_dims.y + *cy) * b->macro_dims.x + *cx;
  return GATHER16(uchar, macro, cell) != 0.0f;
}

/* raycast.cl's jump out of an empty cell on one axis: the ray's exit distance. */
INL float16 cell_exit(float16 t_exit, float16 o, float16 d, float lo, int16 c) {
  const float m = (float)(1 << MACRO_SHIFT);
  const float16 cell_lo = lo + convert_float16(c) * m;
  t_exit = select(t_exit, fmin(t_exit, (cell_lo + m - o) / d), d > 0.0f);
  return select(t_exit, fmin(t_exit, (cell_lo - o) / d), d < 0.0f);
}

__kernel void raycast_block(const ClvrCamera cam, const ClvrBlock blk, __global const VOXEL_T* vol,
                            __global const float4* tf4, __global const float4* frame,
                            __global const uchar* macro, __global float4* block_image,
                            __global uint* counters, __global uint* contributed) {
  __global const float* tf = (__global const float*)tf4;
  const int16 lane = (int16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const int16 gx = (int)get_global_id(0) * 4 + (lane & 3), gy = (int)get_global_id(1) * 4 + (lane >> 2);
  const int16 inside = (gx < blk.footprint.z) & (gy < blk.footprint.w);
  if (!any16(inside)) return;
  const int16 px = blk.footprint.x + gx, py = blk.footprint.y + gy;
  const int16 pixel = select((int16)0, py * cam.width + px, inside);

  vec3x16 o, d;
  pixel_rays(&cam, px, py, &o, &d);
  /* Early ray termination across blocks, as in raycast.cl. */
  __global const float* frame_f = (__global const float*)frame;
  const float16 front = GATHERF16(frame_f, pixel * 4 + 3);
  int16 n, last;
  owned_interval(&o, &d, &blk, inside & (front < blk.ert), &n, &last);
  int16 active = n <= last;
  rgba16 acc = {0.0f, 0.0f, 0.0f, 0.0f};
  int16 taken = 0;
#if defined(CLASSIFY_PREINTEGRATED)
  /* clvr_segment_end: whether segment n ends at sample n+1 (then its back
   * value is the next front value), per ray. */
  const float16 dmax = fmax(fabs(d.x), fmax(fabs(d.y), fabs(d.z)));
  const int16 exact_next = dmax * blk.step <= 0.99f;
  const float16 s = 0.99f / dmax;
  int16 carried = 0;
  float16 carried_value = 0.0f;
#endif
#if defined(CLASSIFY_PREINTEGRATED)
  while (any16(active)) {
    const vec3x16 x = position(&o, &d, n, blk.step);
    /* The front value is the last back value wherever that was sample n's
     * own position (the same float, so the same value). */
    float16 sf = carried_value;
    if (any16(active & ~carried)) sf = select(sample16(vol, &blk, &x, active, 1), carried_value, carried);
    vec3x16 xb;
    xb.x = select(x.x + d.x * s, o.x + convert_float16(n + 1) * blk.step * d.x, exact_next);
    xb.y = select(x.y + d.y * s, o.y + convert_float16(n + 1) * blk.step * d.y, exact_next);
    xb.z = select(x.z + d.z * s, o.z + convert_float16(n + 1) * blk.step * d.z, exact_next);
    const float16 sb = sample16(vol, &blk, &xb, active, 0);
    carried = exact_next;
    carried_value = sb;
    composite16(&acc, &taken, &active, classify_preint16(tf, &blk, sf, sb), active, front, blk.ert);
    n += 1;
    active &= n <= last;
  }
#else
  vec3x16 x = position(&o, &d, n, blk.step);
  float16 value = sample16(vol, &blk, &x, active, 1);
  while (any16(active)) {
    int16 take = active;
    int16 next = n + 1;
    if (!blk.macro_full) {
      int16 cx, cy, cz;
      take &= occupied16(macro, &blk, &x, active, &cx, &cy, &cz);
      const int16 skip = active & ~take;
      if (any16(skip)) {
        float16 t_exit = 3.0e38f;
        t_exit = cell_exit(t_exit, o.x, d.x, blk.own_lo.x, cx);
        t_exit = cell_exit(t_exit, o.y, d.y, blk.own_lo.y, cy);
        t_exit = cell_exit(t_exit, o.z, d.z, blk.own_lo.z, cz);
        const float16 jump = floor(t_exit / blk.step) - 1.0f;
        const int16 to = convert_int16(fmin(jump, convert_float16(last))) + 1;
        next = select(next, to, skip & (jump > convert_float16(n)));
      }
    }
    /* The next sample's corners are fetched before this one is classified:
     * its gathers do not wait for the table lookups. */
    const int16 ahead = active & (next <= last);
    const vec3x16 xn = position(&o, &d, next, blk.step);
    const float16 vn = sample16(vol, &blk, &xn, ahead, 1);
    /* Where every lane is in an empty cell, there is nothing to classify. */
    if (any16(take)) composite16(&acc, &taken, &active, classify16(tf, &blk, value), take, front, blk.ert);
    active &= ahead;
    n = next;
    x = xn;
    value = vn;
  }
#endif
#define STORE(k) \
  if (inside.s##k) block_image[pixel.s##k] = (float4)(acc.r.s##k, acc.g.s##k, acc.b.s##k, acc.a.s##k);
  STORE(0) STORE(1) STORE(2) STORE(3) STORE(4) STORE(5) STORE(6) STORE(7)
  STORE(8) STORE(9) STORE(a) STORE(b) STORE(c) STORE(d) STORE(e) STORE(f)
#undef STORE
  if (any16(inside & (acc.a > 0.0f))) contributed[blk.leaf] = 1u; /* a benign race: every writer writes 1 */
  const int group = get_group_id(1) * get_num_groups(0) + get_group_id(0);
  atomic_add(&counters[group & blk.counter_mask], (uint)(taken.s0 + taken.s1 + taken.s2 + taken.s3 + taken.s4 +
                                                         taken.s5 + taken.s6 + taken.s7 + taken.s8 + taken.s9 +
                                                         taken.sa + taken.sb + taken.sc + taken.sd + taken.se +
                                                         taken.sf));
}
