// Partial images as tiles (a rectangle of a frame's pixels) and the merge
// rule of each render mode, pluggable into every compositing scheme:
// composite and iso merge premultiplied RGBA by 'over' in visibility order
// (an iso hit is opaque, so the front-most hit wins); mip, minip and average
// merge the projection accumulators (v, n, 0, 0) of kernels/shared/projection.h
// (v the max, min or sum of the samples, n their count) by max, min or sum of
// v and the sum of n, independent of order, exactly as the kernels merge
// blocks. The schedules (composite_schedule.h) hand each rule its parts
// front to back either way.
#pragma once

#include <vector>

#include "mpi/composite_schedule.h"
#include "render/image.h"
#include "render/scene/render_settings.h"

namespace clvr {

/// A rectangle of a frame: rgba holds rect.w * rect.h pixels of 4 floats, rows top down.
struct Tile {
  PixelRect rect;
  std::vector<float> rgba;
};

enum class MergeRule { Over, Max, Min, SumCount };
/// The rule that merges partial images of `mode` (CONVENTIONS.md, "Shading
/// and render modes").
MergeRule mergeRuleFor(RenderMode mode);
/// A pixel no part covers, before the first merge: 0 for 'over', the
/// accumulator (identity, 0, 0, 0) for the projections.
void mergeIdentity(MergeRule rule, float* pixel);

/// The pixels of `t` in `rect` (inside t.rect), packed.
std::vector<float> extract(const Tile& t, const PixelRect& rect);
/// A tile over `rect` holding the rule's identity.
Tile blankTile(const PixelRect& rect, MergeRule rule);
/// Merges `part` (packed pixels of `part_rect`, inside acc.rect) behind what
/// `acc` holds so far: acc = acc (front) merged with part (back).
void mergeBehind(MergeRule rule, Tile& acc, const PixelRect& part_rect, const float* part);
/// Copies `t` into `frame`.
void pasteTile(const Tile& t, ImageRGBA& frame);

/// Runs `schedule` in one process on every rank's tile (tiles[r] over
/// schedule.initial[r]); returns the final image (for tests and the
/// benchmark's check of the MPI exchange).
ImageRGBA compositeInMemory(const CompositeSchedule& schedule, const std::vector<Tile>& tiles, MergeRule rule,
                            int width, int height);

}  // namespace clvr
