// A rendered frame: premultiplied RGBA floats, row 0 at the top.
#pragma once

#include <cstddef>
#include <vector>

namespace clvr {

struct ImageRGBA {
  int width = 0, height = 0;
  std::vector<float> rgba;  ///< 4 floats per pixel, rows top to bottom

  ImageRGBA() = default;
  ImageRGBA(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0.0f) {}
  float* at(int x, int y) { return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4]; }
  const float* at(int x, int y) const { return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4]; }
};

/// Largest absolute difference of any channel of any pixel (infinity when the
/// sizes differ).
float maxAbsDifference(const ImageRGBA& a, const ImageRGBA& b);

}  // namespace clvr
