// Sample types as input files store them (wider than the device types), and
// the one documented rule that maps each to the type a store keeps.
#pragma once

#include <cstdint>
#include <string>

#include "io/volume_info.h"

namespace clvr {

/// Sample types an input file may hold. The store and the device keep only
/// DType (uint8, uint16, int16, float32); deviceTypeFor maps the others.
enum class FileType : uint8_t { U8, I8, U16, I16, U32, I32, F32, F64 };

/// Bytes of one sample of `t` in the file (1, 2, 4 or 8).
int fileTypeBytes(FileType t);
/// "uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64".
const char* fileTypeName(FileType t);
/// Parses a file type name; throws InputError naming `what` and the allowed values.
FileType parseFileType(const std::string& name, const std::string& what);
/// True for float32 and float64.
bool isFloatType(FileType t);
/// The file type that is exactly `t`.
FileType fileTypeOf(DType t);

/// The store/device type for samples of file type `t`, the rule documented in
/// README.md ("Value handling"):
///  - uint8, uint16, int16, float32 are kept as they are (no conversion);
///  - int8 -> int16 (lossless);
///  - uint32, int32 -> float32: exact for |v| <= 2^24 (every 8-, 16- and
///    24-bit value), rounded to the nearest float above (relative error
///    < 6e-8); one rule for the whole volume, so no pre-pass over the data;
///  - float64 -> float32, rounded to nearest; finite values beyond the float
///    range clamp to +-FLT_MAX;
///  - any type with a linear rescaling (`scaled`: NIfTI scl_slope/scl_inter)
///    -> float32 holding slope * v + inter.
DType deviceTypeFor(FileType t, bool scaled);

}  // namespace clvr
