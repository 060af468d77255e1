// Raw volumes: a file of samples in x-fastest order, described by a JSON
// sidecar (readRawSidecar) and checked against that description before any
// stage reads it (validateRawFile).
#pragma once

#include <cstdint>
#include <string>

#include "io/sample_reader.h"
#include "io/volume_info.h"

namespace clvr {

/// Where a raw volume's samples are and how they are laid out.
struct RawDesc {
  std::string path;           ///< the raw file
  VolumeInfo info;            ///< grid and sample type
  uint64_t header_bytes = 0;  ///< bytes to skip before the first sample
  bool big_endian = false;    ///< byte order of multi-byte samples in the file
};

/// Reads a JSON sidecar:
/// `{"file": "data.raw", "dims": [x, y, z], "dtype": "uint8",
///   "spacing": [sx, sy, sz], "origin": [ox, oy, oz], "header_bytes": 0,
///   "byte_order": "little"}`.
/// "file" is relative to the sidecar's folder unless absolute; spacing
/// defaults to 1, origin to 0, header_bytes to 0, byte_order to "little".
/// Unknown fields are rejected so a misspelling is not silently ignored.
/// Throws InputError naming the sidecar and the field on any bad value.
/// Does not touch the raw file: see validateRawFile.
RawDesc readRawSidecar(const std::string& json_path);

/// Reads a sidecar like readRawSidecar, but "dtype" may be any file type
/// (uint8, int8, uint16, int16, uint32, int32, float32, float64; see
/// file_dtype.h for how each is stored). Does not touch the raw file.
DataDesc readRawSidecarData(const std::string& json_path);

/// Checks `d.info` with validateVolumeInfo, that `d.path` is a readable
/// regular file, and that it holds at least header_bytes + info.bytes()
/// bytes; throws InputError naming the raw file otherwise.
void validateRawFile(const RawDesc& d);

}  // namespace clvr
