// Image comparison.
#include "render/image.h"

#include <cmath>
#include <limits>

namespace clvr {

float maxAbsDifference(const ImageRGBA& a, const ImageRGBA& b) {
  if (a.width != b.width || a.height != b.height) return std::numeric_limits<float>::infinity();
  float m = 0.0f;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    const float d = std::fabs(a.rgba[i] - b.rgba[i]);
    if (!(d <= m)) m = d;  // NaN propagates as the largest difference
  }
  return m;
}

}  // namespace clvr
