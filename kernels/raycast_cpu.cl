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
 *   cells are all occupied (blk.macro_full) skips the lookup. In iso mode a
 *   cell is empty when its range excludes the iso value (iso16).
 *   (The jump and a sample's cell: shared/packet16.h.)
 * - Everything is inlined: PoCL does not inline plain functions by itself.
 * - Shading (-DCLVR_SHADING) and iso mode (-DCLVR_MODE_ISO) are
 *   shared/shading.h lane by lane; iso mode scans as raycast.cl's iso_ray.
 * Build options: -DVOXEL_T=uchar|ushort|short|float, -DCLASSIFY_PREINTEGRATED,
 * -DMACRO_SHIFT=log2 of the macro-cell edge, -DCLVR_SHADING, -DCLVR_MODE_ISO.
 * Buffers only. */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"
#include "shared/packet16.h" /* rays, owned intervals and trilinear samples of 16-ray packets */
#include "shared/shading.h"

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
  return GATHER16(uchar, macro, macro_cell16(b, x, live, cx, cy, cz)) != 0.0f;
}

#if defined(CLVR_SHADING) || defined(CLVR_MODE_ISO)
/* clvr_stencil_point on one axis for 16 positions. */
INL float16 stencil16(float16 v, float hi) {
  return select(select(v, (float16)hi, v > hi), (float16)0.0f, v < 0.0f);
}

/* The world-space gradient at 16 positions (gradient_at of raycast.cl). */
INL vec3x16 gradient16(__global const VOXEL_T* vol, const ClvrBlock* b, const ClvrShade* sh, const vec3x16* x,
                       int16 live) {
  vec3x16 p = *x, g;
  p.x = stencil16(x->x + 1.0f, sh->box_hi.x);
  float16 fp = sample16(vol, b, &p, live, 0);
  p.x = stencil16(x->x - 1.0f, sh->box_hi.x);
  g.x = (fp - sample16(vol, b, &p, live, 0)) / (2.0f * sh->spacing.x);
  p.x = x->x;
  p.y = stencil16(x->y + 1.0f, sh->box_hi.y);
  fp = sample16(vol, b, &p, live, 0);
  p.y = stencil16(x->y - 1.0f, sh->box_hi.y);
  g.y = (fp - sample16(vol, b, &p, live, 0)) / (2.0f * sh->spacing.y);
  p.y = x->y;
  p.z = stencil16(x->z + 1.0f, sh->box_hi.z);
  fp = sample16(vol, b, &p, live, 0);
  p.z = stencil16(x->z - 1.0f, sh->box_hi.z);
  g.z = (fp - sample16(vol, b, &p, live, 0)) / (2.0f * sh->spacing.z);
  return g;
}

/* Voxels idx..idx+1 (pair) or idx..idx+3 (quad) of 16 lanes as floats:
 * 32-bit word gathers as sample16 does (one word holds 4 uchar or 2 16-bit
 * voxels), or one gather per voxel for float data. */
INL void pair16(__global const VOXEL_T* vol, int16 idx, float16* a, float16* b) {
#if defined(VOXEL_IS_FLOAT)
  *a = GATHER16(VOXEL_T, vol, idx);
  *b = GATHER16(VOXEL_T, vol, idx + 1);
#else
  unpack16(words16((__global const uchar*)vol, idx), a, b);
#endif
}
INL void quad16(__global const VOXEL_T* vol, int16 idx, float16* a, float16* b, float16* c, float16* d) {
#if defined(VOXEL_IS_FLOAT)
  pair16(vol, idx, a, b);
  pair16(vol, idx + 2, c, d);
#else
  if (sizeof(VOXEL_T) == 1) {
    const uint16 w = words16((__global const uchar*)vol, idx);
    *a = convert_float16(w & 0xffu);
    *b = convert_float16((w >> 8) & 0xffu);
    *c = convert_float16((w >> 16) & 0xffu);
    *d = convert_float16(w >> 24);
  } else {
    pair16(vol, idx, a, b);
    pair16(vol, idx + 2, c, d);
  }
#endif
}

INL float16 lerp16(float16 a, float16 b, float16 f) { return a + (b - a) * f; }

/* gradient16 where every lane's stencil lies inside the block's data by a
 * voxel (no clamping, no volume face): the 6 stencil points share one 4x4x4
 * neighbourhood, read as 12 rows of voxels instead of 6 trilinear fetches of
 * 8 corners. Each point's interpolant is clvr_lerp8's order (x, then y, then
 * z) with the sample's own fractions, which differ from those of x +- e_a by
 * float rounding of the position only. Returns 0 (and nothing) when some
 * lane's stencil is not interior. */
INL int gradient16_interior(__global const VOXEL_T* vol, const ClvrBlock* b, const ClvrShade* sh, const vec3x16* x,
                            int16 live, vec3x16* g) {
  const float16 flx = floor(x->x), fly = floor(x->y), flz = floor(x->z);
  const float16 fx = x->x - flx, fy = x->y - fly, fz = x->z - flz;
  const int16 lx = select((int16)1, convert_int16(flx) - b->data_lo.x, live);
  const int16 ly = select((int16)1, convert_int16(fly) - b->data_lo.y, live);
  const int16 lz = select((int16)1, convert_int16(flz) - b->data_lo.z, live);
  const int16 ok = (lx >= 1) & (ly >= 1) & (lz >= 1) & (lx + 2 < b->data_dims.x) & (ly + 2 < b->data_dims.y) &
                   (lz + 2 < b->data_dims.z);
  if (any16(~ok)) return 0;
  const int nx = b->data_dims.x, nxy = b->data_dims.x * b->data_dims.y;
  const int16 row = lz * nxy + ly * nx + lx; /* voxel (lx, ly, lz) */
  /* The 4 rows through the sample's own cell, x from lx-1 to lx+2: each
   * lerped in x at x-1, x and x+1. */
  float16 xm[2][2], x0[2][2], xp[2][2];
  for (int k = 0; k < 4; ++k) {
    const int yy = k & 1, zz = k >> 1;
    float16 a, c0, c1, d;
    quad16(vol, row + yy * nx + zz * nxy - 1, &a, &c0, &c1, &d);
    xm[yy][zz] = lerp16(a, c0, fx);
    x0[yy][zz] = lerp16(c0, c1, fx);
    xp[yy][zz] = lerp16(c1, d, fx);
  }
  /* Rows just outside the cell in y (ly-1, ly+2) and z (lz-1, lz+2). */
  float16 ym[2], yp[2], zm[2], zp[2];
  for (int k = 0; k < 2; ++k) {
    float16 a, c;
    pair16(vol, row - nx + k * nxy, &a, &c);
    ym[k] = lerp16(a, c, fx);
    pair16(vol, row + 2 * nx + k * nxy, &a, &c);
    yp[k] = lerp16(a, c, fx);
    pair16(vol, row + k * nx - nxy, &a, &c);
    zm[k] = lerp16(a, c, fx);
    pair16(vol, row + k * nx + 2 * nxy, &a, &c);
    zp[k] = lerp16(a, c, fx);
  }
  /* clvr_lerp8's y then z for each stencil point. */
#define YZ(c00, c10, c01, c11) lerp16(lerp16(c00, c10, fy), lerp16(c01, c11, fy), fz)
  const float16 fxp = YZ(xp[0][0], xp[1][0], xp[0][1], xp[1][1]);
  const float16 fxm = YZ(xm[0][0], xm[1][0], xm[0][1], xm[1][1]);
  const float16 fyp = YZ(x0[1][0], yp[0], x0[1][1], yp[1]);
  const float16 fym = YZ(ym[0], x0[0][0], ym[1], x0[0][1]);
  const float16 fzp = YZ(x0[0][1], x0[1][1], zp[0], zp[1]);
  const float16 fzm = YZ(zm[0], zm[1], x0[0][0], x0[1][0]);
#undef YZ
#if defined(VOXEL_IS_FLOAT)
  /* A non-finite corner needs clvr_trilinear's rule: the general path. */
  if (any16(live & ~isfinite(fxp + fxm + fyp + fym + fzp + fzm))) return 0;
#endif
  g->x = (fxp - fxm) / (2.0f * sh->spacing.x);
  g->y = (fyp - fym) / (2.0f * sh->spacing.y);
  g->z = (fzp - fzm) / (2.0f * sh->spacing.z);
  return 1;
}

/* clvr_shade for the lanes in `mask`, with gradient g. */
INL void phong16(const vec3x16* g, const ClvrShade* sh, const vec3x16* d, int16 mask, rgba16* c) {
  const float16 wx = d->x * sh->spacing.x, wy = d->y * sh->spacing.y, wz = d->z * sh->spacing.z;
  const float16 g2 = g->x * g->x + g->y * g->y + g->z * g->z;
  const float16 w2 = wx * wx + wy * wy + wz * wz;
  const float ka = sh->material.x, kd = sh->material.y, ks = sh->material.z;
  float16 cs = (g->x * wx + g->y * wy + g->z * wz) / sqrt(g2 * w2);
  cs = fmin(fabs(cs), 1.0f);
  const int16 flat = ~(g2 > 0.0f) | ~(g2 < 3.0e38f);
  const float16 diffuse = select(ka + kd * cs, (float16)(ka + kd), flat);
  /* clvr_spec_pow lane by lane (the exponent is the same for every lane). */
  const float p = sh->material.w;
  float16 power;
  if (p == floor(p) && p >= 1.0f && p <= 64.0f) {
    int e = (int)p;
    float16 b = cs;
    power = 1.0f;
    while (e > 0) {
      if (e & 1) power = power * b;
      b = b * b;
      e >>= 1;
    }
  } else {
    power = exp2(p * log2(cs));
  }
  const float16 specular = select(ks * power, (float16)0.0f, flat);
  c->r = select(c->r, c->r * diffuse + c->a * specular, mask);
  c->g = select(c->g, c->g * diffuse + c->a * specular, mask);
  c->b = select(c->b, c->b * diffuse + c->a * specular, mask);
}

/* clvr_shade for the lanes in `mask`, the gradient taken at x. */
INL void shade16(__global const VOXEL_T* vol, const ClvrBlock* b, const ClvrShade* sh, const vec3x16* x,
                 const vec3x16* d, int16 mask, rgba16* c) {
  vec3x16 g;
  if (!gradient16_interior(vol, b, sh, x, mask, &g)) g = gradient16(vol, b, sh, x, mask);
  phong16(&g, sh, d, mask, c);
}
#endif

#if defined(CLVR_MODE_ISO)
/* raycast.cl's iso_ray for 16 rays: the segments are owned by their hit, so
 * each ray scans the samples within one voxel of the owned region (in the
 * volume's box) and stops at the first bracketing segment whose bisected hit
 * the block owns, jumping over the cells that exclude the iso value. */
INL rgba16 iso16(__global const VOXEL_T* vol, const ClvrBlock* b, const ClvrShade* sh, __global const uchar* macro,
                 const vec3x16* o, const vec3x16* d, int16 live, int16* taken) {
  float16 tmin = 0.0f, tmax = 3.0e38f;
  int16 hit = live;
  slab(o->x, d->x, fmax(b->own_lo.x - 1.0f, 0.0f), fmin(b->own_hi.x + 1.0f, sh->box_hi.x), &tmin, &tmax, &hit);
  slab(o->y, d->y, fmax(b->own_lo.y - 1.0f, 0.0f), fmin(b->own_hi.y + 1.0f, sh->box_hi.y), &tmin, &tmax, &hit);
  slab(o->z, d->z, fmax(b->own_lo.z - 1.0f, 0.0f), fmin(b->own_hi.z + 1.0f, sh->box_hi.z), &tmin, &tmax, &hit);
  hit &= tmin <= tmax;
  const float16 f0 = fmax(ceil(tmin / b->step) - 2.0f, 0.0f);
  const float16 l0 = fmin(floor(tmax / b->step) + 2.0f, (float)0x7fffff00);
  hit &= f0 <= l0;
  int16 n = convert_int16(select((float16)0.0f, f0, hit));
  const int16 last = convert_int16(select((float16)0.0f, l0, hit));
  int16 active = hit;
  int16 prev_in = 0;      /* the lane took its sample n - 1 (fprev) */
  int16 prev_empty = 0;   /* its sample n - 1 lies in an empty cell, taken or not */
  float16 fprev = 0.0f;
  const float v = sh->iso;
  rgba16 acc = {0.0f, 0.0f, 0.0f, 0.0f};
  while (any16(active)) {
    const vec3x16 x = position(o, d, n, b->step);
    const int16 in = active & (x.x >= 0.0f) & (x.y >= 0.0f) & (x.z >= 0.0f) & (x.x <= sh->box_hi.x) &
                     (x.y <= sh->box_hi.y) & (x.z <= sh->box_hi.z);
    /* iso_ray's cells that exclude the value: their samples are taken only
     * where a segment from or into a cell that may hold it needs them. */
    int16 empty = 0, cx = 0, cy = 0, cz = 0;
    if (!b->macro_full) {
      const int16 owned = in & owns(&x, b);
      empty = owned & (GATHER16(uchar, macro, macro_cell16(b, &x, owned, &cx, &cy, &cz)) == 0.0f);
    }
    /* A lane out of an empty cell into one that may hold the value takes
     * the empty cell's last sample first (n - 1, in this iteration's one
     * gather) and comes back to n in the next. */
    const int16 back = in & ~empty & prev_empty & ~prev_in;
    vec3x16 xs = x;
    if (any16(back)) {
      const vec3x16 xp = position(o, d, n - 1, b->step);
      xs.x = select(x.x, xp.x, back);
      xs.y = select(x.y, xp.y, back);
      xs.z = select(x.z, xp.z, back);
    }
    const int16 take = in & (~empty | (prev_in & ~prev_empty));
    /* A packet whose lanes all cross empty cells gathers nothing. */
    const float16 f = any16(take) ? sample16(vol, b, &xs, take, 0) : (float16)0.0f;
    *taken -= take;
    /* clvr_iso_brackets lane by lane. */
    const int16 br = take & prev_in &
                     ((fprev == v) | ((fprev != f) & (((fprev <= v) & (f >= v)) | ((fprev >= v) & (f <= v)))));
    if (any16(br)) {
      float16 ta = convert_float16(n - 1) * b->step, tb = convert_float16(n) * b->step, fa = fprev;
      vec3x16 xm;
      for (int k = 0; k < CLVR_ISO_STEPS; ++k) {
        const float16 tm = 0.5f * (ta + tb);
        xm.x = o->x + tm * d->x;
        xm.y = o->y + tm * d->y;
        xm.z = o->z + tm * d->z;
        const float16 fm = sample16(vol, b, &xm, br, 0);
        const int16 front = ((fa <= v) & (fm >= v)) | ((fa >= v) & (fm <= v));
        tb = select(tb, tm, front);
        ta = select(tm, ta, front);
        fa = select(fm, fa, front);
      }
      const float16 th = 0.5f * (ta + tb);
      xm.x = o->x + th * d->x;
      xm.y = o->y + th * d->y;
      xm.z = o->z + th * d->z;
      const int16 own = br & owns(&xm, b);
      if (any16(own)) {
        rgba16 c = {(float16)sh->iso_rgb.x, (float16)sh->iso_rgb.y, (float16)sh->iso_rgb.z, (float16)1.0f};
        vec3x16 g;
        if (!gradient16_interior(vol, b, sh, &xm, own, &g)) g = gradient16(vol, b, sh, &xm, own);
        phong16(&g, sh, d, own, &c);
#if CLVR_ISO_OUT == 1
        c.r = c.g = c.b = th;
#elif CLVR_ISO_OUT == 2
        const float16 len = sqrt(g.x * g.x + g.y * g.y + g.z * g.z);
        c.r = g.x / len;
        c.g = g.y / len;
        c.b = g.z / len;
#endif
        acc.r = select(acc.r, c.r, own);
        acc.g = select(acc.g, c.g, own);
        acc.b = select(acc.b, c.b, own);
        acc.a = select(acc.a, c.a, own);
        active &= ~own;
      }
    }
    /* A sample out of the box leaves both flags clear: no segment to it. */
    fprev = select(fprev, f, take);
    prev_in = take;
    prev_empty = empty | back;
    int16 next = select(n + 1, n, back);
    if (any16(empty)) {
      /* On to the cell's last sample, untaken (iso_ray). */
      const float16 to = fmin(cell_last16(o, d, b, cx, cy, cz), convert_float16(last));
      const int16 jump = empty & (to > convert_float16(n));
      next = select(next, convert_int16(to) + 1, jump);
      prev_in &= ~jump;
    }
    n = next;
    active &= n <= last;
  }
  return acc;
}
#endif

__kernel void raycast_block(const ClvrCamera cam, const ClvrBlock blk, __global const VOXEL_T* vol,
                            __global const float4* tf4, __global const float4* frame,
                            __global const uchar* macro, __global float4* block_image,
                            __global uint* counters, __global uint* contributed, const ClvrShade sh) {
  __global const float* tf = (__global const float*)tf4;
  int16 inside, pixel;
  vec3x16 o, d;
  if (!packet_rays(&cam, &blk, &inside, &pixel, &o, &d)) return;
  /* Early ray termination across blocks, as in raycast.cl. */
  __global const float* frame_f = (__global const float*)frame;
  const float16 front = GATHERF16(frame_f, pixel * 4 + 3);
  int16 taken = 0;
#if defined(CLVR_MODE_ISO)
  const rgba16 acc = iso16(vol, &blk, &sh, macro, &o, &d, inside & (front < blk.ert), &taken);
#else
  int16 n, last;
  owned_interval(&o, &d, &blk, inside & (front < blk.ert), &n, &last);
  int16 active = n <= last;
  rgba16 acc = {0.0f, 0.0f, 0.0f, 0.0f};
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
    rgba16 c = classify_preint16(tf, &blk, sf, sb);
#if defined(CLVR_SHADING)
    /* A segment is shaded by the gradient at its front sample. */
    const int16 lit = active & (c.a > 0.0f);
    if (any16(lit)) shade16(vol, &blk, &sh, &x, &d, lit, &c);
#endif
    composite16(&acc, &taken, &active, c, active, front, blk.ert);
    n += 1;
    active &= n <= last;
  }
#else
  /* Each sample's macro-cell is looked up before its corners are fetched,
   * so a sample in an empty cell is never gathered, and an iteration where
   * every lane's next sample lies in one gathers nothing but the cell. */
  vec3x16 x = position(&o, &d, n, blk.step);
  int16 cx = 0, cy = 0, cz = 0;
  int16 occ = blk.macro_full ? active : active & occupied16(macro, &blk, &x, active, &cx, &cy, &cz);
  float16 value = any16(occ) ? sample16(vol, &blk, &x, occ, 1) : (float16)0.0f;
  while (any16(active)) {
    const int16 take = occ;
    int16 next = n + 1;
    const int16 skip = active & ~take;
    if (any16(skip)) next = skip_cell16(&o, &d, &blk, n, last, next, skip, cx, cy, cz);
    /* The next sample's corners are fetched before this one is classified:
     * its gathers do not wait for the table lookups. */
    const int16 ahead = active & (next <= last);
    const vec3x16 xn = position(&o, &d, next, blk.step);
    const int16 occ_n = blk.macro_full ? ahead : ahead & occupied16(macro, &blk, &xn, ahead, &cx, &cy, &cz);
    const float16 vn = any16(occ_n) ? sample16(vol, &blk, &xn, occ_n, 1) : (float16)0.0f;
    /* Where every lane is in an empty cell, there is nothing to classify. */
    if (any16(take)) {
      rgba16 c = classify16(tf, &blk, value);
#if defined(CLVR_SHADING)
      /* Only samples with opacity are shaded (raycast.cl's rule). */
      const int16 lit = take & (c.a > 0.0f);
      if (any16(lit)) shade16(vol, &blk, &sh, &x, &d, lit, &c);
#endif
      composite16(&acc, &taken, &active, c, take, front, blk.ert);
    }
    active &= ahead;
    occ = occ_n & active;
    n = next;
    x = xn;
    value = vn;
  }
#endif
#endif /* CLVR_MODE_ISO */
#define STORE(k) \
  if (inside.s##k) block_image[pixel.s##k] = (float4)(acc.r.s##k, acc.g.s##k, acc.b.s##k, acc.a.s##k);
  STORE(0) STORE(1) STORE(2) STORE(3) STORE(4) STORE(5) STORE(6) STORE(7)
  STORE(8) STORE(9) STORE(a) STORE(b) STORE(c) STORE(d) STORE(e) STORE(f)
#undef STORE
  if (any16(inside & (acc.a > 0.0f))) contributed[blk.leaf] = 1u; /* a benign race: every writer writes 1 */
  count_taken16(counters, &blk, taken);
}
