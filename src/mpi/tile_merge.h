// Partial images as tiles (a rectangle of premultiplied RGBA) and the merge
// rule of each render mode, pluggable into every compositing scheme:
// composite and iso merge by 'over' in visibility order (an iso hit is
// opaque, so the front-most hit wins), mip and minip by max and min, and
// average by (sum, count), all three independent of order. The schedules
// (composite_schedule.h) hand each rule its parts front to back either way.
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
/// and render modes"). Max, Min and SumCount act per channel on the frame a
/// rank renders before its values go through the transfer function; until
/// the Renderer hands out such frames for mip, minip and average, the MPI
/// path renders composite and iso only (mpi_render.cpp says so).
MergeRule mergeRuleFor(RenderMode mode);
/// The value of a pixel no part covers, before the first merge.
float mergeIdentity(MergeRule rule);

/// `frame`'s pixels in `rect`.
Tile cutTile(const ImageRGBA& frame, const PixelRect& rect);
/// The pixels of `t` in `rect` (inside t.rect), packed.
std::vector<float> extract(const Tile& t, const PixelRect& rect);
/// A tile over `rect` holding the rule's identity.
Tile blankTile(const PixelRect& rect, MergeRule rule);
/// Merges `part` (packed pixels of `part_rect`, inside acc.rect) behind what
/// `acc` holds so far: acc = acc (front) merged with part (back).
void mergeBehind(MergeRule rule, Tile& acc, const PixelRect& part_rect, const float* part);
/// Pixels that still hold the identity become 0 (no sample: CONVENTIONS.md).
void clearIdentity(MergeRule rule, Tile& t);
/// Copies `t` into `frame`.
void pasteTile(const Tile& t, ImageRGBA& frame);

/// Runs `schedule` in one process on every rank's tile (tiles[r] over
/// schedule.initial[r]); returns the final image (for tests and the
/// benchmark's check of the MPI exchange).
ImageRGBA compositeInMemory(const CompositeSchedule& schedule, const std::vector<Tile>& tiles, MergeRule rule,
                            int width, int height);

}  // namespace clvr
