// The image writer stage: a frame composited over the background and written
// through OpenImageIO (the image module, image_files.h), atomically (a
// temporary file renamed into place, so a failed write leaves nothing behind).
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "render/image.h"

namespace clvr {

/// Writes `img` (premultiplied RGBA) over `background` to `path`; the
/// extension picks the format: .png and .jpg/.jpeg (quality 95) 8-bit
/// (rounding clamp(x,0,1)*255),
/// .tif 16-bit, .exr float. Throws InputError for other extensions or when
/// the file cannot be written.
void writeImage(const std::string& path, const ImageRGBA& img, const glm::dvec3& background);

/// Checks that `path` has an extension writeImage supports and that the
/// image module loads (before a render starts, so a long render does not
/// end in a format error).
void checkImagePath(const std::string& path);

/// The final RGB of every pixel: C + (1 - A) * background, as floats.
std::vector<float> compositeOverBackground(const ImageRGBA& img, const glm::dvec3& background);

}  // namespace clvr
