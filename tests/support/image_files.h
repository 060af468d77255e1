// Reading back and writing test images through clvr's image module
// (image/image_files.h), the way clvr itself reads and writes them.
#pragma once

#include <string>
#include <vector>

#include "image/image_files.h"

namespace clvr::test {

/// Every channel of the first image in `path` as T; empty when it cannot be
/// read. `spec` (if given) receives its size and channel count.
template <class T>
std::vector<T> readImage(const std::string& path, ImageFileSpec* spec = nullptr) {
  std::string error;
  const auto in = ImageFile::open(path, error);
  ImageFileSpec s;
  std::vector<T> px;
  if (!in || !readAllAs(*in, px, s, error)) return {};
  if (spec) *spec = s;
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
