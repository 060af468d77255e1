/* The shading and isosurface rules of CONVENTIONS.md ("Shading and render
 * modes") as functions that the kernels and the C++ reference renderer both
 * compile: the gradient's stencil positions and differences, Blinn-Phong with
 * a headlight, and the isosurface's bracketing test and bisection step. Each
 * path supplies its own trilinear fetch (sampling.h's clvr_trilinear over its
 * data) and calls these between fetches, so the floats match everywhere. */
#ifndef CLVR_SHARED_SHADING_H
#define CLVR_SHARED_SHADING_H

#include "shared/sampling.h"
#include "shared/types.h"

#ifndef __OPENCL_VERSION__
#include <cmath>
#define CLVR_EXP2 std::exp2
#define CLVR_LOG2 std::log2
#else
#define CLVR_EXP2 exp2
#define CLVR_LOG2 log2
#endif

/* What shading and iso mode need besides the block: the lattice's spacing
 * (world units per voxel at the block's pyramid level), the volume's box in
 * voxel coordinates [0, box_hi], the material and the iso value and colour. */
typedef struct {
  clvr_float4 spacing;  /* xyz: world units per voxel */
  clvr_float4 box_hi;   /* xyz: dims - 1, the box's upper corner in voxels */
  clvr_float4 material; /* ka, kd, ks, p */
  clvr_float4 iso_rgb;  /* xyz: the isosurface's colour (tf at iso, or --iso-color) */
  float iso;            /* the iso value V */
  int pad0, pad1, pad2;
} ClvrShade;

/* Position of the gradient's stencil point x + sign * e_axis, clamped to the
 * box on that axis (CONVENTIONS.md: a position outside the box is first
 * clamped to it). */
CLVR_INLINE void clvr_stencil_point(const float* x, int axis, float sign, const ClvrShade* sh, float* p) {
  p[0] = x[0];
  p[1] = x[1];
  p[2] = x[2];
  const float hi = axis == 0 ? sh->box_hi.x : (axis == 1 ? sh->box_hi.y : sh->box_hi.z);
  float v = x[axis] + sign;
  v = v < 0.0f ? 0.0f : (v > hi ? hi : v);
  p[axis] = v;
}

/* The world-space gradient from the interpolant at the six stencil points:
 * fp[a] = f(x + e_a), fm[a] = f(x - e_a). */
CLVR_INLINE void clvr_gradient(const float* fp, const float* fm, const ClvrShade* sh, float* g) {
  g[0] = (fp[0] - fm[0]) / (2.0f * sh->spacing.x);
  g[1] = (fp[1] - fm[1]) / (2.0f * sh->spacing.y);
  g[2] = (fp[2] - fm[2]) / (2.0f * sh->spacing.z);
}

/* c^p for c in [0, 1] and p > 0: by squaring and multiplying while p is a
 * whole number up to 64 (the default 10 costs 5 multiplications, where a
 * general power costs a logarithm and an exponential), else as
 * exp2(p * log2(c)). Every path calls this, so all take the same route. */
CLVR_INLINE float clvr_spec_pow(float c, float p) {
  if (p == CLVR_FLOOR(p) && p >= 1.0f && p <= 64.0f) {
    int e = (int)p;
    float r = 1.0f, b = c;
    while (e > 0) {
      if (e & 1) r = r * b;
      b = b * b;
      e >>= 1;
    }
    return r;
  }
  return CLVR_EXP2(p * CLVR_LOG2(c));
}

/* The factors Blinn-Phong applies to a sample: premultiplied rgb becomes
 * rgb * (*diffuse) + alpha * (*specular). `d` is the ray's direction in voxel
 * coordinates (sampling.h's clvr_pixel_ray); d * spacing is the world
 * direction, and the headlight's l = -that, so the half vector is l too.
 * Two-sided: |n . l|. A zero gradient gives ka + kd and no highlight; so
 * does one whose squared length is not a finite float (NaN or infinite data
 * in the stencil, or |g| above 1.7e19). */
CLVR_INLINE void clvr_phong_factors(const float* g, const float* d, const ClvrShade* sh, float* diffuse,
                                    float* specular) {
  const float wx = d[0] * sh->spacing.x, wy = d[1] * sh->spacing.y, wz = d[2] * sh->spacing.z;
  const float g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  const float w2 = wx * wx + wy * wy + wz * wz;
  const float ka = sh->material.x, kd = sh->material.y, ks = sh->material.z;
  if (!(g2 > 0.0f) || !(g2 < 3.0e38f)) {
    *diffuse = ka + kd;
    *specular = 0.0f;
    return;
  }
  float c = (g[0] * wx + g[1] * wy + g[2] * wz) / CLVR_SQRT(g2 * w2);
  c = c < 0.0f ? -c : c;
  c = c > 1.0f ? 1.0f : c;
  *diffuse = ka + kd * c;
  *specular = ks * clvr_spec_pow(c, sh->material.w);
}

/* Shades premultiplied rgba in place; opacity is unchanged. */
CLVR_INLINE void clvr_shade(float* rgba, const float* g, const float* d, const ClvrShade* sh) {
  float diffuse, specular;
  clvr_phong_factors(g, d, sh, &diffuse, &specular);
  rgba[0] = rgba[0] * diffuse + rgba[3] * specular;
  rgba[1] = rgba[1] * diffuse + rgba[3] * specular;
  rgba[2] = rgba[2] * diffuse + rgba[3] * specular;
}

/* Whether a segment with end values fa, fb brackets v:
 * (fa - v) * (fb - v) <= 0 with fa != fb, or fa == v. Written with
 * comparisons so that huge or tiny differences cannot overflow or underflow
 * the product; a NaN end never brackets. */
CLVR_INLINE int clvr_iso_brackets(float fa, float fb, float v) {
  if (fa == v) return 1;
  if (fa == fb) return 0;
  return (fa <= v && fb >= v) || (fa >= v && fb <= v);
}

/* One bisection step on [*ta, *tb] with *fa = f(*ta), given fm = f(tm) at the
 * midpoint tm = 0.5f * (*ta + *tb): keeps the half whose ends bracket v
 * ((fa - v) * (fm - v) <= 0 keeps the front half). */
CLVR_INLINE void clvr_iso_bisect(float* ta, float* tb, float* fa, float tm, float fm, float v) {
  const int front = (*fa <= v && fm >= v) || (*fa >= v && fm <= v);
  if (front) {
    *tb = tm;
  } else {
    *ta = tm;
    *fa = fm;
  }
}

/* Test hook (RenderSettings::iso_out; kernels built with -DCLVR_ISO_OUT=1 or
 * 2): what an iso pixel holds instead of its shaded colour, so that tests can
 * check the hit itself: 1: the hit's distance t along the ray (world units)
 * in r, g and b; 2: the unit gradient g / |g| at the hit. Opacity stays 1, so
 * blocks merge exactly as they do for colour. */
CLVR_INLINE void clvr_iso_out(int what, float t, const float* g, float* rgba) {
  if (what == 1) {
    rgba[0] = rgba[1] = rgba[2] = t;
  } else {
    const float len = CLVR_SQRT(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    rgba[0] = g[0] / len;
    rgba[1] = g[1] / len;
    rgba[2] = g[2] / len;
  }
  rgba[3] = 1.0f;
}

/* Bisection steps of an isosurface hit (CONVENTIONS.md: 8). */
#define CLVR_ISO_STEPS 8

#endif
