// NIfTI-1 volumes (.nii, .nii.gz): a hand-written parser of the 348-byte
// header (see README.md, "Formats", for why not libniftiio) and a
// RegionReader that streams the samples, rescaled by scl_slope/scl_inter.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "io/region_reader.h"
#include "io/sample_reader.h"

namespace clvr {

/// Bytes of a NIfTI-1 header.
constexpr size_t kNiftiHeaderBytes = 348;

/// Parses the NIfTI-1 header in the first `n` bytes at `bytes` (n >= 348)
/// of file `path`. Byte order comes from sizeof_hdr (348 in either order);
/// magic must be "n+1" (single file). dim[0] in 1..7 with dims 4..7 equal to
/// 1; datatype uint8, int8, int16, uint16, int32, uint32, float32 or float64;
/// pixdim[1..3] the spacing; vox_offset a whole number >= 348 (the data's
/// offset: in the file for .nii, in the decompressed stream when `gzip`);
/// scl_slope != 0 with (slope, inter) != (1, 0) rescales to float32.
/// Orientation (qform/sform) is not applied. Throws InputError naming `path`
/// and the field. Touches no file.
DataDesc parseNiftiHeader(const std::byte* bytes, size_t n, const std::string& path, bool gzip);

/// Opens a .nii or .nii.gz file (gzip detected by its magic bytes).
std::unique_ptr<RegionReader> openNifti(const std::string& path);

}  // namespace clvr
