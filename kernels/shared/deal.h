/* How a CPU-variant kernel deals its work-groups over the device's threads
 * (packet16.h's dealt_packet). PoCL's CPU device hands each thread a
 * contiguous run of the flat group index at a time (up to 64 groups for two
 * threads, fewer as they run out), so a small footprint whose occupied part
 * falls in one run leaves the other threads idle: a slab of 10 k rays cast
 * only 1.14x faster on two threads than on one. Up to 128 groups a thread,
 * flat group g casts group clvr_dealt_group(g): the groups dealt round-robin
 * into `threads` piles laid end to end (pile t holds t, t + threads, ...),
 * so every run spans the footprint. Above that the runs are many, and
 * neighbouring groups kept together keep the block's voxels in cache (dealt
 * there too, Marschner-Lobb's 128^3 blocks cast 9% slower). A permutation of
 * [0, n); host and kernels (tests/render/kernel_variant_test.cpp). */
#ifndef CLVR_SHARED_DEAL_H
#define CLVR_SHARED_DEAL_H

#include "shared/types.h"

CLVR_INLINE unsigned clvr_dealt_group(unsigned g, unsigned n, unsigned threads) {
  if (threads <= 1u || n > 128u * threads) return g;
  const unsigned q = n / threads, r = n % threads;  // the first r piles hold q + 1
  unsigned t, k;
  if (g < r * (q + 1u)) {
    t = g / (q + 1u);
    k = g % (q + 1u);
  } else {
    t = r + (g - r * (q + 1u)) / q;
    k = (g - r * (q + 1u)) % q;
  }
  return k * threads + t;
}

#endif
