// PNG through libpng, without the image module: PNG is what renders write
// most, and this way a render to PNG never loads OpenImageIO and the ~260
// libraries it brings in (~0.3 s of a one-frame process). Other formats
// (and every image read) go through the module (image_files.h).
#pragma once

#include <cstdint>
#include <string>

namespace clvr {

/// Writes width x height 8-bit RGB pixels (row after row, no padding) to
/// `path` as a PNG; an empty string, or the one-line reason it failed.
std::string writePngRgb8(const std::string& path, int width, int height, const uint8_t* rgb);

}  // namespace clvr
