// Tiles and the modes' merge rules (tile_merge.h).
#include "mpi/tile_merge.h"

#include <algorithm>
#include <limits>

#include "util/error.h"

namespace clvr {

MergeRule mergeRuleFor(RenderMode mode) {
  switch (mode) {
    case RenderMode::Composite:
    case RenderMode::Iso: return MergeRule::Over;
    case RenderMode::Mip: return MergeRule::Max;
    case RenderMode::Minip: return MergeRule::Min;
    case RenderMode::Average: return MergeRule::SumCount;
  }
  return MergeRule::Over;
}

void mergeIdentity(MergeRule rule, float* px) {
  // As clvr_project_identity: v starts below (mip) or above (minip) any sample.
  px[0] = rule == MergeRule::Max   ? -std::numeric_limits<float>::infinity()
          : rule == MergeRule::Min ? std::numeric_limits<float>::infinity()
                                   : 0.0f;
  px[1] = px[2] = px[3] = 0.0f;
}

std::vector<float> extract(const Tile& t, const PixelRect& r) {
  CLVR_CHECK(r.empty() || intersect(t.rect, r) == r);
  std::vector<float> out(size_t(r.pixels()) * 4);
  for (int y = 0; y < r.h; ++y)
    std::copy_n(&t.rgba[(size_t(r.y0 - t.rect.y0 + y) * size_t(t.rect.w) + size_t(r.x0 - t.rect.x0)) * 4],
                size_t(r.w) * 4, &out[size_t(y) * size_t(r.w) * 4]);
  return out;
}

Tile blankTile(const PixelRect& rect, MergeRule rule) {
  Tile t{rect, std::vector<float>(size_t(rect.pixels()) * 4)};
  for (size_t i = 0; i < t.rgba.size(); i += 4) mergeIdentity(rule, &t.rgba[i]);
  return t;
}

void mergeBehind(MergeRule rule, Tile& acc, const PixelRect& r, const float* part) {
  CLVR_CHECK(r.empty() || intersect(acc.rect, r) == r);
  for (int y = 0; y < r.h; ++y) {
    float* a = &acc.rgba[(size_t(r.y0 - acc.rect.y0 + y) * size_t(acc.rect.w) + size_t(r.x0 - acc.rect.x0)) * 4];
    const float* b = part + size_t(y) * size_t(r.w) * 4;
    for (int x = 0; x < r.w; ++x, a += 4, b += 4) {
      switch (rule) {
        case MergeRule::Over: {
          // Front to back with premultiplied colour, as the kernels composite blocks.
          const float t = 1.0f - a[3];
          for (int c = 0; c < 4; ++c) a[c] += t * b[c];
          break;
        }
        // The projections' accumulators (v, n), as clvr_project_merge.
        case MergeRule::Max:
          a[0] = std::max(a[0], b[0]);
          a[1] += b[1];
          break;
        case MergeRule::Min:
          a[0] = std::min(a[0], b[0]);
          a[1] += b[1];
          break;
        case MergeRule::SumCount:
          a[0] += b[0];
          a[1] += b[1];
          break;
      }
    }
  }
}

void pasteTile(const Tile& t, ImageRGBA& frame) {
  for (int y = 0; y < t.rect.h; ++y)
    std::copy_n(&t.rgba[size_t(y) * size_t(t.rect.w) * 4], size_t(t.rect.w) * 4,
                &frame.rgba[(size_t(t.rect.y0 + y) * size_t(frame.width) + size_t(t.rect.x0)) * 4]);
}

ImageRGBA compositeInMemory(const CompositeSchedule& s, const std::vector<Tile>& tiles, MergeRule rule, int width,
                            int height) {
  std::vector<Tile> held = tiles;
  for (const CompositeRound& round : s.rounds) {
    std::vector<Tile> next(held.size());
    for (size_t r = 0; r < held.size(); ++r) {
      next[r] = blankTile(round.valid[r], rule);
      for (const PixelTransfer& part : round.parts[r]) {
        const std::vector<float> px = extract(held[size_t(part.peer)], part.rect);
        mergeBehind(rule, next[r], part.rect, px.data());
      }
    }
    held = std::move(next);
  }
  ImageRGBA img(width, height);
  for (const Tile& t : held) pasteTile(t, img);
  return img;
}

}  // namespace clvr
