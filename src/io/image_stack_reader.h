// Volumes made of 2D images through OpenImageIO: a multi-page TIFF (one page
// per z slice), or a sorted folder or glob of single-slice TIFF, PNG or DICOM
// files. Every slice must have the same size, channel count and type.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "image/image_files.h"  // imageFormatAvailable
#include "io/region_reader.h"
#include "io/sample_reader.h"

namespace clvr {

/// A SampleReader over image slices; readBox reads the rows it needs of each
/// slice it touches (ImageFile::readRows), so memory is one box. Channel 0 is
/// the sample value (greyscale images have only that one). Image files carry
/// no slice spacing, so the volume's spacing is 1 unless --spacing is given
/// (open_volume.h). Thread-safe (a mutex).
class ImageStackReader : public SampleReader {
 public:
  /// A multi-page file (`files` has one entry) or one file per slice, in order.
  /// Opens every slice's header and throws InputError naming the first slice
  /// whose size, channel count or type differs from slice 0, or that cannot be read.
  explicit ImageStackReader(std::vector<std::string> files, std::string what);
  ~ImageStackReader() override;

  const Index3& dims() const override { return dims_; }
  FileType type() const override { return type_; }
  void readBox(const Box3& box, std::byte* out) const override;
  std::string describe() const override { return what_; }
  bool seekable() const override { return false; }
  uint64_t bytesDecoded() const override;
  std::vector<std::string> files() const override { return files_; }

 private:
  std::vector<std::string> files_;
  std::string what_;
  bool multipage_ = false;
  Index3 dims_{0, 0, 0};
  int channels_ = 1;
  FileType type_ = FileType::U8;
  mutable std::mutex mu_;
  mutable uint64_t decoded_ = 0;  // scanline bytes OIIO delivered
};

/// The slice files of `spec`: a directory (its .tif, .tiff, .png and .dcm
/// files) or a glob pattern ("scan/slice_*.png"), sorted in natural order
/// (slice2 before slice10). Throws InputError if none match.
std::vector<std::string> listSliceFiles(const std::string& spec);

/// Opens an image stack (a multi-page TIFF path, a directory or a glob) as a
/// RegionReader of the device type.
std::unique_ptr<RegionReader> openImageStack(const std::string& spec);

}  // namespace clvr
