// Projection modes: names, refused settings and block value bounds.
#include "render/scene/projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shared/projection.h"
#include "util/error.h"

namespace clvr {

bool isProjection(RenderMode m) {
  return m == RenderMode::Mip || m == RenderMode::Minip || m == RenderMode::Average;
}

int projectionKernelMode(RenderMode m) {
  CLVR_CHECK(isProjection(m));
  return m == RenderMode::Mip ? CLVR_PROJECT_MIP : m == RenderMode::Minip ? CLVR_PROJECT_MINIP : CLVR_PROJECT_AVERAGE;
}

const char* projectionName(RenderMode m) {
  return m == RenderMode::Mip ? "mip" : m == RenderMode::Minip ? "minip" : "average";
}

void checkProjectionSettings(const RenderSettings& s) {
  if (!isProjection(s.mode)) return;
  if (s.classify == Classify::Preintegrated)
    throw InputError(fmt("--classify preintegrated: not with --mode ", projectionName(s.mode),
                         " (a projection takes sample values; use --classify post)"));
  if (s.shading) throw InputError(fmt("--shading: not with --mode ", projectionName(s.mode), " (nothing to shade)"));
}

float projectionNoBound(RenderMode m) { return m == RenderMode::Minip ? -INFINITY : INFINITY; }

float projectionBound(RenderMode m, const BrickSource& src, const Box3& bases) {
  const float none = projectionNoBound(m);
  if (src.ghost() < 1) return none;
  const int64_t edge = src.brickSize();
  const Index3 grid = src.brickGrid();
  Index3 b0, b1;
  for (int a = 0; a < 3; ++a) {
    if (bases.hi[a] <= bases.lo[a]) return none;
    b0[a] = std::clamp<int64_t>(bases.lo[a] / edge, 0, grid[a] - 1);
    b1[a] = std::clamp<int64_t>((bases.hi[a] - 1) / edge, 0, grid[a] - 1);
  }
  float lo = INFINITY, hi = -INFINITY;
  bool any = false;
  for (int64_t z = b0[2]; z <= b1[2]; ++z)
    for (int64_t y = b0[1]; y <= b1[1]; ++y)
      for (int64_t x = b0[0]; x <= b1[0]; ++x) {
        const BrickInfo& b = src.brick(src.brickIndex({x, y, z}));
        // A recorded brick without a range is all NaN, ghosts included:
        // every sample based in it has a NaN corner and is not taken.
        if (!b.has_range && src.rangesRecorded()) continue;
        if (!b.has_range) return none;
        lo = std::min(lo, b.vmin);
        hi = std::max(hi, b.vmax);
        any = true;
      }
  if (!any) return std::numeric_limits<float>::quiet_NaN();
  return m == RenderMode::Mip ? hi : m == RenderMode::Minip ? lo : none;
}

}  // namespace clvr
