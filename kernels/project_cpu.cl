/* Projects one block into its block image: the CPU variant of project.cl.
 * Same arguments, samples and outputs as project.cl over a buffer; the shape
 * of the work is raycast_cpu.cl's: one work-item per 4x4 pixel packet
 * (global = ceil(footprint.zw / 4)), the 16 rays the lanes of float16/int16
 * variables (shared/packet16.h), each ray's exact owned interval found once,
 * and the next sample's corners fetched before this one is taken. A lane the
 * frame has settled against `bound` takes no sample (clvr_project_settled),
 * a lane stops once its own extreme reaches the bound, and (unless
 * blk.macro_full) a lane in a macro-cell it has settled with the frame
 * (clvr_project_cell_settled) takes nothing and jumps to the cell's end, by
 * raycast_cpu.cl's jump, as in project.cl.
 * Build options: -DPROJECT_MODE=1|2|3 (mip, minip, average),
 * -DVOXEL_T=uchar|ushort|short|float, -DVOXEL_IS_FLOAT, -DMACRO_SHIFT=log2
 * of the macro-cell edge. Buffers only. */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "shared/sampling.h"
#include "shared/packet16.h"
#include "shared/projection.h"

/* clvr_project_settled for 16 pixels (-1: settled). */
INL int16 settled16(float16 v, float16 n, float bound) {
  if (PROJECT_MODE == CLVR_PROJECT_MIP) return (n > 0.0f) & (v >= bound);
  if (PROJECT_MODE == CLVR_PROJECT_MINIP) return (n > 0.0f) & (v <= bound);
  return (int16)0;
}

/* clvr_project_cell_settled for 16 lanes (-1: the lane may skip the cell
 * of bound cb), the ray's (v, n) against the frame's (fv, fn). */
INL int16 cell_settled16(float16 v, float16 n, float16 fv, float16 fn, float16 cb) {
  const int16 have = (n > 0.0f) | (fn > 0.0f);
  if (PROJECT_MODE == CLVR_PROJECT_MIP) return isnan(cb) | (have & (fmax(v, fv) >= cb));
  if (PROJECT_MODE == CLVR_PROJECT_MINIP) return isnan(cb) | (have & (fmin(v, fv) <= cb));
  return (int16)0;
}

/* clvr_project_add of `value` for the lanes in `take` (NaN values are empty). */
INL void add16(float16* v, float16* n, float16 value, int16 take) {
  take &= value == value;
  if (PROJECT_MODE == CLVR_PROJECT_MIP) *v = select(*v, value, take & (value > *v));
  else if (PROJECT_MODE == CLVR_PROJECT_MINIP) *v = select(*v, value, take & (value < *v));
  else *v = select(*v, *v + value, take);
  *n = select(*n, *n + 1.0f, take);
}

__kernel void project_block(const ClvrCamera cam, const ClvrBlock blk, __global const VOXEL_T* vol,
                            const float bound, __global const float4* frame, __global const VOXEL_T* cells,
                            __global float4* block_image, __global uint* counters, __global uint* contributed) {
  int16 inside, pixel;
  vec3x16 o, d;
  if (!packet_rays(&cam, &blk, &inside, &pixel, &o, &d)) return;
  __global const float* frame_f = (__global const float*)frame;
  const float16 before_v = GATHERF16(frame_f, pixel * 4), before_n = GATHERF16(frame_f, pixel * 4 + 1);
  int16 n, last;
  owned_interval(&o, &d, &blk, inside & ~settled16(before_v, before_n, bound), &n, &last);
  int16 active = n <= last;
  float16 v = clvr_project_identity(PROJECT_MODE), count = 0.0f;
  int16 taken = 0;
  /* Each sample's cell is tested before its corners are fetched (as
   * raycast_cpu.cl's composite loop): a lane whose cell cannot change its
   * value is never gathered, and neither is a packet where no lane's is. */
  int16 cx = 0, cy = 0, cz = 0;
  const vec3x16 x = position(&o, &d, n, blk.step);
  int16 take = active;
  if (!blk.macro_full) {
    const float16 cb = GATHER16(VOXEL_T, cells, macro_cell16(&blk, &x, active, &cx, &cy, &cz));
    take &= ~cell_settled16(v, count, before_v, before_n, cb);
  }
  float16 value = any16(take) ? sample16(vol, &blk, &x, take, 1) : (float16)0.0f;
  while (any16(active)) {
    int16 next = n + 1;
    const int16 skip = active & ~take;
    if (any16(skip)) next = skip_cell16(&o, &d, &blk, n, last, next, skip, cx, cy, cz);
    add16(&v, &count, value, take);
    taken -= take;
    active &= (next <= last) & ~settled16(v, count, bound); /* project.cl's stop at the bound */
    const vec3x16 xn = position(&o, &d, next, blk.step);
    take = active;
    if (!blk.macro_full) {
      const float16 cb = GATHER16(VOXEL_T, cells, macro_cell16(&blk, &xn, active, &cx, &cy, &cz));
      take &= ~cell_settled16(v, count, before_v, before_n, cb);
    }
    value = any16(take) ? sample16(vol, &blk, &xn, take, 1) : (float16)0.0f;
    n = next;
  }
#define STORE(k) \
  if (inside.s##k) block_image[pixel.s##k] = (float4)(v.s##k, count.s##k, 0.0f, 0.0f);
  STORE(0) STORE(1) STORE(2) STORE(3) STORE(4) STORE(5) STORE(6) STORE(7)
  STORE(8) STORE(9) STORE(a) STORE(b) STORE(c) STORE(d) STORE(e) STORE(f)
#undef STORE
  int changed = 0;
#define CHANGED(k) \
  changed |= inside.s##k && clvr_project_changes(PROJECT_MODE, before_v.s##k, before_n.s##k, v.s##k, count.s##k);
  CHANGED(0) CHANGED(1) CHANGED(2) CHANGED(3) CHANGED(4) CHANGED(5) CHANGED(6) CHANGED(7)
  CHANGED(8) CHANGED(9) CHANGED(a) CHANGED(b) CHANGED(c) CHANGED(d) CHANGED(e) CHANGED(f)
#undef CHANGED
  if (changed) contributed[blk.leaf] = 1u; /* a benign race: every writer writes 1 */
  count_taken16(counters, &blk, taken);
}
