// Reading and writing image files: the core's side of the image module
// (image_module_abi.h), which holds OpenImageIO and is loaded on first use,
// so processes that never touch an image do not pay OpenImageIO's start-up.
// The image writer, the image-stack reader, the tools and the tests all go
// through here; nothing else includes OpenImageIO.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace clvr {

/// Pixel types of image files (image_module_abi.h's clvr_pixel).
enum class PixelType { U8, I8, U16, I16, U32, I32, Half, F32, F64, Other };

struct ImageFileSpec {
  int width = 0, height = 0, depth = 1, channels = 0;
  PixelType type = PixelType::Other;
  std::string type_name;  ///< OpenImageIO's name ("uint16"), for messages
};

/// Writes `pages` images of width x height x channels `type` values, stored
/// one after another in `pixels`, to `path` (its extension picks the format;
/// pages > 1: one multi-page file, e.g. TIFF); jpeg_quality > 0 sets it.
/// Returns an empty string, or the one-line reason it failed.
std::string writeImageFile(const std::string& path, int width, int height, int channels, PixelType type,
                           const void* pixels, int pages = 1, int jpeg_quality = 0);

/// An image file open for reading.
class ImageFile {
 public:
  /// The file at `path`, or null with the one-line reason in `error`.
  static std::unique_ptr<ImageFile> open(const std::string& path, std::string& error);
  ~ImageFile();
  ImageFile(const ImageFile&) = delete;
  ImageFile& operator=(const ImageFile&) = delete;

  /// The spec of subimage (page) `subimage`; false when there is none.
  bool seek(int subimage, ImageFileSpec& spec);
  /// Rows [y0, y1) of channels [c0, c1) of `subimage` as `type`, x fastest
  /// and channels interleaved; false with the one-line reason in `error`.
  bool readRows(int subimage, int y0, int y1, int c0, int c1, PixelType type, void* out, std::string& error);
  /// The whole of subimage 0, every channel, as `type` (`spec` receives its
  /// spec); false with the reason in `error`.
  bool readAll(PixelType type, std::vector<std::byte>& out, ImageFileSpec& spec, std::string& error);

 private:
  explicit ImageFile(void* handle) : handle_(handle) {}
  void* handle_;
};

/// Bytes of one value of `type` (0 for Other).
int pixelBytes(PixelType type);

/// True if OpenImageIO has a reader for format `name` ("dicom", "tiff", ...).
bool imageFormatAvailable(const std::string& name);

/// Loads the image module now if it is not yet: a command that will write
/// an image checks before its render starts. Throws std::runtime_error,
/// naming where it looked, when it cannot.
void loadImageModule();

/// The PixelType of T (uint8_t, uint16_t or float).
template <class T>
constexpr PixelType pixelTypeFor() {
  if constexpr (std::is_same_v<T, uint8_t>) return PixelType::U8;
  else if constexpr (std::is_same_v<T, uint16_t>) return PixelType::U16;
  else {
    static_assert(std::is_same_v<T, float>, "uint8_t, uint16_t or float");
    return PixelType::F32;
  }
}

/// ImageFile::readAll as T values.
template <class T>
bool readAllAs(ImageFile& in, std::vector<T>& out, ImageFileSpec& spec, std::string& error) {
  std::vector<std::byte> bytes;
  if (!in.readAll(pixelTypeFor<T>(), bytes, spec, error)) return false;
  out.resize(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return true;
}

}  // namespace clvr
