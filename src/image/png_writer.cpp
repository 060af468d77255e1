// PNG output through libpng's simplified API.
#include "image/png_writer.h"

#include <cstring>

#include <png.h>

namespace clvr {

std::string writePngRgb8(const std::string& path, int width, int height, const uint8_t* rgb) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(width);
  image.height = png_uint_32(height);
  image.format = PNG_FORMAT_RGB;
  if (png_image_write_to_file(&image, path.c_str(), 0, rgb, 0, nullptr)) return {};
  const std::string message = image.message[0] ? image.message : "libpng failed";
  png_image_free(&image);
  return message;
}

}  // namespace clvr
