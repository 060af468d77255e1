/* How a CPU-variant kernel deals its work-groups over the device's threads
 * (packet16.h's dealt_packet). PoCL's CPU device hands each thread a
 * contiguous run of the flat group index at a time (up to 64 groups for two
 * threads, fewer as they run out), so a small footprint whose occupied part
 * falls in one run leaves the other threads idle: a slab of 10 k rays cast
 * only 1.14x faster on two threads than on one, a large block 1.76x. Up to
 * 128 groups a thread, flat group g casts group g * s mod n, s near n over
 * the golden ratio and coprime to n: a permutation under which any run of
 * consecutive g, whatever its length, spreads over the whole footprint.
 * Above that the runs are many and short, and neighbouring groups kept
 * together share the block's voxels in cache (dealt there too, round-robin,
 * Marschner-Lobb's 128^3 blocks cast 9% slower). Host and kernels: the
 * host's test checks the permutation (tests/render/kernel_variant_test.cpp). */
#ifndef CLVR_SHARED_DEAL_H
#define CLVR_SHARED_DEAL_H

#include "shared/types.h"

CLVR_INLINE unsigned clvr_gcd(unsigned a, unsigned b) {
  while (b) {
    const unsigned t = a % b;
    a = b;
    b = t;
  }
  return a;
}

CLVR_INLINE unsigned clvr_dealt_group(unsigned g, unsigned n, unsigned threads) {
  if (threads <= 1u || n < 3u || n > 128u * threads || n > 32768u) return g;
  unsigned s = (n * 40503u) >> 16;  // n / golden ratio
  while (clvr_gcd(s, n) != 1u) ++s;
  return (g * s) % n;  // < 2^30
}

#endif
