// Reading and writing image files: the core's side of the image module
// (image_module_abi.h), which holds OpenImageIO and is loaded on first use,
// so processes that never touch an image do not pay OpenImageIO's start-up.
// The image writer, the image-stack reader, the tools and the tests all go
// through here; nothing else includes OpenImageIO.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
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

/// Whether the image module is loaded in this process (it is loaded by the
/// first call above): start-up tests check that a process that touches no
/// image never loads it.
bool imageModuleLoaded();

}  // namespace clvr
