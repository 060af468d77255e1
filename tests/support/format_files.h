// Writers of small volume files in every input format clvr reads (NRRD,
// NIfTI-1, MetaImage, raw + sidecar, TIFF and PNG slices), written here
// independently of the readers so tests can round-trip known samples.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/file_dtype.h"
#include "io/volume_info.h"

namespace clvr::test {

/// Samples of a file type, native endian, and the grid they lie on.
struct FileVolume {
  Index3 dims{0, 0, 0};
  FileType type = FileType::U8;
  glm::dvec3 spacing{1, 1, 1}, origin{0, 0, 0};
  std::vector<std::byte> bytes;
  int64_t count() const { return dims[0] * dims[1] * dims[2]; }
};

/// Random samples of `t`, each exactly representable as float32 (integers of
/// at most 24 bits, floats in [-1000, 1000]), so conversions can be checked exactly.
FileVolume randomFileVolume(const Index3& dims, FileType t, uint64_t seed);
/// Sample i as a double.
double sampleAt(const FileVolume& v, int64_t i);

/// `data` with every sample's bytes reversed when big_endian.
std::string encodeSamples(const FileVolume& v, bool big_endian);
/// `data` gzip-compressed (RFC 1952), or zlib (RFC 1950) when `zlib_header`.
std::string gzipString(const std::string& data, bool zlib_header = false);
/// Writes `bytes` to `path` (binary, replacing it).
void writeBinaryFile(const std::string& path, const std::string& bytes);
/// The bytes of file `path`.
std::string readBinaryFile(const std::string& path);

/// NRRD type name for `t` ("uchar", "short", "double", ...).
std::string nrrdTypeName(FileType t);
/// A NRRD header for `v` ending in the blank line; `extra` lines are added before it.
std::string nrrdHeader(const FileVolume& v, bool gzip, bool big_endian, const std::string& extra = "");
/// Writes `v` as an attached .nrrd file.
void writeNrrd(const std::string& path, const FileVolume& v, bool gzip, bool big_endian);

/// A 352-byte NIfTI-1 header (348 + 4 extension bytes) for `v`, in the given byte order.
std::string niftiHeader(const FileVolume& v, bool big_endian, float slope = 0.0f, float inter = 0.0f);
/// Writes `v` as .nii, or gzipped as .nii.gz when `gzip`.
void writeNifti(const std::string& path, const FileVolume& v, bool gzip, bool big_endian, float slope = 0.0f,
                float inter = 0.0f);

/// MetaImage ElementType for `t` ("MET_SHORT", ...).
std::string metTypeName(FileType t);
/// A MetaImage header for `v` whose last line is "ElementDataFile = `data_file`".
std::string metaImageHeader(const FileVolume& v, bool compressed, bool big_endian, const std::string& data_file);

}  // namespace clvr::test
