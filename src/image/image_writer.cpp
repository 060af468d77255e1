// Image output: PNG through libpng (png_writer.h), the other formats through
// the image module (image_files.h).
#include "image/image_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>

#include <unistd.h>

#include "image/image_files.h"
#include "image/png_writer.h"
#include "util/error.h"

namespace clvr {
namespace {

std::string extensionOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

}  // namespace

void checkImagePath(const std::string& path) {
  const std::string ext = extensionOf(path);
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".exr" && ext != ".tif" && ext != ".tiff")
    throw InputError(
        fmt("-o '", path, "': unsupported image format '", ext, "' (expected .png, .jpg, .exr or .tif)"));
  if (ext != ".png") loadImageModule();  // PNG is written by libpng (png_writer.h)
}

std::vector<float> compositeOverBackground(const ImageRGBA& img, const glm::dvec3& bg) {
  std::vector<float> rgb(size_t(img.width) * size_t(img.height) * 3);
  for (size_t i = 0; i < rgb.size() / 3; ++i) {
    const float* p = &img.rgba[i * 4];
    for (int c = 0; c < 3; ++c) rgb[i * 3 + size_t(c)] = float(p[c] + (1.0 - p[3]) * bg[c]);
  }
  return rgb;
}

void writeImage(const std::string& path, const ImageRGBA& img, const glm::dvec3& background) {
  checkImagePath(path);
  const std::string ext = extensionOf(path);
  const std::vector<float> rgb = compositeOverBackground(img, background);
  const std::filesystem::path target(path);
  const std::filesystem::path tmp =
      target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + ext);

  PixelType type = PixelType::F32;
  std::vector<uint8_t> u8;
  std::vector<uint16_t> u16;
  const void* pixels = rgb.data();
  const bool jpeg = ext == ".jpg" || ext == ".jpeg";
  if (ext == ".png" || jpeg) {
    type = PixelType::U8;
    u8.resize(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i) u8[i] = uint8_t(std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f));
    pixels = u8.data();
  } else if (ext == ".tif" || ext == ".tiff") {
    type = PixelType::U16;
    u16.resize(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i)
      u16[i] = uint16_t(std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 65535.0f));
    pixels = u16.data();
  }
  // JPEG quality 95: visually lossless, ~1/8 the PNG size.
  const std::string err = ext == ".png" ? writePngRgb8(tmp.string(), img.width, img.height, u8.data())
                                        : writeImageFile(tmp.string(), img.width, img.height, 3, type, pixels, 1,
                                                         jpeg ? 95 : 0);
  if (!err.empty()) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw InputError(fmt("-o '", path, "': cannot write the image (", err, ")"));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(fmt("-o '", path, "': cannot move the image into place (", ec.message(), ")"));
  }
}

}  // namespace clvr
