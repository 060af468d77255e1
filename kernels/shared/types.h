/* Structs the host and the kernels share, written in the subset both C++ and
 * OpenCL C 1.2 read: fixed-width scalars, 16-byte vectors, explicit padding,
 * no bool, size_t or pointers. The host static_asserts every size
 * (src/cl/shared_types.h) and a test compares them with the device's. */
#ifndef CLVR_SHARED_TYPES_H
#define CLVR_SHARED_TYPES_H

#ifdef __OPENCL_VERSION__
typedef float4 clvr_float4;
typedef int4 clvr_int4;
#define CLVR_GLOBAL __global
/* PoCL inlines nothing by itself: without this every sample is a call. */
#define CLVR_INLINE inline __attribute__((always_inline))
#else
#include <cstdint>
typedef struct alignas(16) { float x, y, z, w; } clvr_float4;
typedef struct alignas(16) { int32_t x, y, z, w; } clvr_int4;
#define CLVR_GLOBAL
#define CLVR_INLINE inline
#endif

/* Each leaf's own sample counters (after the frame's counter_mask + 1):
 * what --stats reports as a block's samples_taken. A power of two. */
#define CLVR_LEAF_COUNTERS 4

/* Camera, already reduced to what a pixel's ray needs (CONVENTIONS.md,
 * "Camera"): world-space eye, unit forward, and right/up scaled so that pixel
 * (px, py) looks along forward + u*right + v*up with u, v in [-1, 1]. */
typedef struct {
  clvr_float4 eye;        /* perspective: ray origin; ortho: centre of the ray plane */
  clvr_float4 forward;    /* unit view direction */
  clvr_float4 right;      /* tan(fov/2)*aspect*unit_right, or half_width*unit_right (ortho) */
  clvr_float4 up;         /* tan(fov/2)*unit_up, or half_height*unit_up (ortho) */
  clvr_float4 origin;     /* volume origin (world) */
  clvr_float4 inv_spacing;/* 1 / spacing per axis */
  int width, height;      /* image size in pixels */
  int ortho;              /* 1: parallel projection */
  int pad0;
} ClvrCamera;

/* One block's launch: the samples it owns and where its data lives. */
typedef struct {
  clvr_float4 own_lo;     /* owned region in voxel coordinates: lo <= x < hi ... */
  clvr_float4 own_hi;     /* ... except where own_closed is set, lo <= x <= hi */
  clvr_int4 own_closed;   /* per axis: 1 if the block touches the volume's upper face */
  clvr_int4 data_lo;      /* first voxel stored in the block's data (global index) */
  clvr_int4 data_dims;    /* voxels stored per axis */
  clvr_int4 slot_dims;    /* allocated size of the slot holding the data (images) */
  clvr_int4 footprint;    /* x0, y0, w, h: the pixels launched */
  clvr_int4 macro_dims;   /* macro-cells per axis (xyz) and their edge in voxels (w) */
  float step;             /* world distance between samples */
  float value_scale;      /* normalized fetch (images) -> data units */
  float tf_lo;            /* data value at table entry 0 */
  float tf_scale;         /* (table_size - 1) / (tf_hi - tf_lo) */
  int tf_size;            /* entries in the transfer-function table */
  int counter_mask;       /* the frame's sample counters - 1 (a power of two minus one) */
  float ert;              /* stop a ray once its opacity reaches this */
  int leaf;               /* the block's index, for its contribution flag */
  int macro_full;         /* 1: no macro-cell is skipped (the kernels read none of them) */
  int counter_base;       /* the first of the block's own CLVR_LEAF_COUNTERS counters, after the frame's */
  int pad2, pad3;
} ClvrBlock;

#endif
