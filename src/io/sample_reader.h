// Where an input's samples lie and how they are encoded (DataDesc, filled by
// every header parser), and the readers that deliver boxes of them in the
// file's own sample type (SampleReader): positioned reads of raw data, or a
// forward decompression cursor over gzip/zlib data (gzip_reader.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/file_dtype.h"
#include "io/region_reader.h"
#include "io/volume_info.h"

namespace clvr {

/// How the sample bytes are stored in the data file.
enum class Encoding : uint8_t { Raw, Gzip };

/// Everything a header says about where a volume's samples are.
struct DataDesc {
  std::string header;           ///< the file that described the data, named in messages
  std::string path;             ///< the file holding the samples (== header when attached)
  FileType type = FileType::U8; ///< sample type in the file
  bool big_endian = false;      ///< byte order of multi-byte samples in the file
  Encoding encoding = Encoding::Raw;
  uint64_t offset = 0;          ///< bytes of `path` before the samples (raw) or before the gzip stream
  uint64_t skip = 0;            ///< gzip: decompressed bytes before the first sample (.nii.gz header)
  VolumeInfo info;              ///< grid; info.dtype is deviceTypeFor(type, scaled())
  double slope = 1.0;           ///< stored value v means slope * v + inter (NIfTI scl_slope)
  double inter = 0.0;           ///< (NIfTI scl_inter)

  bool scaled() const { return slope != 1.0 || inter != 0.0; }
};

/// Reads boxes of samples in the file's own type.
class SampleReader {
 public:
  virtual ~SampleReader();
  /// Samples per axis.
  virtual const Index3& dims() const = 0;
  /// The file's sample type.
  virtual FileType type() const = 0;
  /// Writes the samples of `box` (inside dims) to `out`, x fastest, as
  /// native-endian values of type(); `out` holds box.count() * bytes.
  virtual void readBox(const Box3& box, std::byte* out) const = 0;
  /// What is read, for messages ("gzip data of 'x.nii.gz'").
  virtual std::string describe() const = 0;
  /// False when a box costs more than its own bytes to read (compressed data
  /// decodes from a checkpoint, image slices decode whole rows), so the input
  /// policy (store/input_source.h) reads such an input once, in order.
  virtual bool seekable() const { return true; }
  /// Bytes read from the file or decompressed so far, in the file's type
  /// (restarts included): what reading the input has cost.
  virtual uint64_t bytesDecoded() const { return 0; }
  /// The files the samples come from (a data file, or every slice), so a
  /// cache keyed by them notices a change to any.
  virtual std::vector<std::string> files() const { return {}; }
};

/// A SampleReader for `d`: positioned reads for raw data (after checking the
/// file holds offset + all samples), a decompression cursor for gzip data.
/// Validates d.info first. Throws InputError naming d.header or d.path.
std::unique_ptr<SampleReader> openSampleReader(const DataDesc& d);

/// The RegionReader over `d`: openSampleReader plus the conversion of
/// converting_reader.h to d.info.dtype.
std::unique_ptr<RegionReader> openDataDesc(const DataDesc& d);

/// Reverses the bytes of each of `count` samples of `sample_bytes` (1, 2, 4 or 8).
void swapBytesInPlace(std::byte* data, uint64_t count, int sample_bytes);

/// Calls run(file_index, out_offset, samples) for each contiguous run of `box`
/// in a dense x-fastest volume of `dims`, merging rows (and slices) that are
/// adjacent in the file. out_offset counts samples into the box's buffer.
template <typename Run>
void forEachRun(const Index3& dims, const Box3& box, Run run) {
  const uint64_t nx = uint64_t(dims[0]), ny = uint64_t(dims[1]);
  const uint64_t ex = uint64_t(box.extent(0)), ey = uint64_t(box.extent(1)), ez = uint64_t(box.extent(2));
  const auto index = [&](int64_t x, int64_t y, int64_t z) {
    return (uint64_t(z) * ny + uint64_t(y)) * nx + uint64_t(x);
  };
  if (ex == nx && ey == ny) {
    run(index(0, 0, box.lo[2]), uint64_t(0), ex * ey * ez);
  } else if (ex == nx) {
    for (uint64_t z = 0; z < ez; ++z) run(index(0, box.lo[1], box.lo[2] + int64_t(z)), z * ex * ey, ex * ey);
  } else {
    uint64_t at = 0;
    for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
      for (int64_t y = box.lo[1]; y < box.hi[1]; ++y, at += ex) run(index(box.lo[0], y, z), at, ex);
  }
}

}  // namespace clvr
