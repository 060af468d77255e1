// Assembling a render block's samples from the cached bricks that cover it:
// the step between the cache stage and the device upload.
#pragma once

#include <cstddef>

#include "cache/brick_cache.h"

namespace clvr {

/// Fills `out` (data_box.count() samples, x fastest) with the samples of
/// `data_box`, which must be non-empty and inside the volume. For every brick
/// whose core meets data_box it copies data_box ∩ core from that brick, read
/// through `cache`; the cores tile the volume, so every sample is written
/// exactly once. `src` must be the cache's source. A brick that holds one
/// value (isConstantBrick) is filled with it and never read: empty space
/// inside a block costs no I/O. Returns the bricks filled so.
int64_t assembleBlock(BrickCache& cache, const BrickSource& src, const Box3& data_box, std::byte* out);

/// Fills `out` with the samples of `data_box` from the bricks of the box
/// `bricks` (brick-grid coordinates) alone, ghosts included: a block reads its
/// own bricks and nothing else, so its ghost ring costs no extra brick reads.
/// `data_box` must lie within those bricks' data boxes (a block's core grown
/// by at most the ghost width); overlapping ghosts hold equal samples.
/// Constant bricks are filled, not read, as in assembleBlock. From a source
/// that holds the whole volume in memory (BrickSource::residentSamples) the
/// data box is one copy, in rows of its own width, not brick by brick
/// through the cache; the cache counts the bricks as read (constant ones as
/// filled) all the same.
int64_t assembleBlockFromBricks(BrickCache& cache, const BrickSource& src, const Box3& bricks, const Box3& data_box,
                                std::byte* out);

}  // namespace clvr
