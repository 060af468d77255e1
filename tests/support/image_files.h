// Reading back and writing test images through clvr's image module
// (image/image_files.h), the way clvr itself reads and writes them.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "image/image_files.h"

namespace clvr::test {

template <class T>
constexpr PixelType pixelTypeFor() {
  if constexpr (std::is_same_v<T, uint8_t>) return PixelType::U8;
  else if constexpr (std::is_same_v<T, uint16_t>) return PixelType::U16;
  else {
    static_assert(std::is_same_v<T, float>, "uint8_t, uint16_t or float");
    return PixelType::F32;
  }
}

/// Every channel of the first image in `path` as T; empty when it cannot be
/// read. `spec` (if given) receives its size and channel count.
template <class T>
std::vector<T> readImage(const std::string& path, ImageFileSpec* spec = nullptr) {
  std::string error;
  const auto in = ImageFile::open(path, error);
  if (!in) return {};
  ImageFileSpec s;
  std::vector<std::byte> bytes;
  if (!in->readAll(pixelTypeFor<T>(), bytes, s, error)) return {};
  if (spec) *spec = s;
  std::vector<T> px(bytes.size() / sizeof(T));
  std::memcpy(px.data(), bytes.data(), px.size() * sizeof(T));
  return px;
}

/// Writes `pages` images of width x height x channels T values to `path`
/// (pages > 1: one multi-page file); "" or why it failed.
template <class T>
std::string writeImage(const std::string& path, int width, int height, int channels, const T* pixels,
                       int pages = 1) {
  return writeImageFile(path, width, height, channels, pixelTypeFor<T>(), pixels, pages);
}

}  // namespace clvr::test
