// File sample type names and the file-to-device type rule.
#include "io/file_dtype.h"

#include "util/error.h"

namespace clvr {

static constexpr FileType kAllFileTypes[] = {FileType::U8,  FileType::I8,  FileType::U16, FileType::I16,
                                             FileType::U32, FileType::I32, FileType::F32, FileType::F64};

int fileTypeBytes(FileType t) {
  switch (t) {
    case FileType::U8: case FileType::I8: return 1;
    case FileType::U16: case FileType::I16: return 2;
    case FileType::U32: case FileType::I32: case FileType::F32: return 4;
    case FileType::F64: return 8;
  }
  return 0;
}

const char* fileTypeName(FileType t) {
  switch (t) {
    case FileType::U8: return "uint8";
    case FileType::I8: return "int8";
    case FileType::U16: return "uint16";
    case FileType::I16: return "int16";
    case FileType::U32: return "uint32";
    case FileType::I32: return "int32";
    case FileType::F32: return "float32";
    case FileType::F64: return "float64";
  }
  return "?";
}

FileType parseFileType(const std::string& name, const std::string& what) {
  for (FileType t : kAllFileTypes)
    if (name == fileTypeName(t)) return t;
  throw InputError(fmt(what, ": unknown dtype '", name,
                       "' (expected uint8, int8, uint16, int16, uint32, int32, float32 or float64)"));
}

bool isFloatType(FileType t) { return t == FileType::F32 || t == FileType::F64; }

FileType fileTypeOf(DType t) {
  switch (t) {
    case DType::U8: return FileType::U8;
    case DType::U16: return FileType::U16;
    case DType::I16: return FileType::I16;
    case DType::F32: return FileType::F32;
  }
  return FileType::U8;
}

DType deviceTypeFor(FileType t, bool scaled) {
  if (scaled) return DType::F32;
  switch (t) {
    case FileType::U8: return DType::U8;
    case FileType::I8: return DType::I16;
    case FileType::U16: return DType::U16;
    case FileType::I16: return DType::I16;
    case FileType::U32: case FileType::I32: case FileType::F32: case FileType::F64: return DType::F32;
  }
  return DType::F32;
}

}  // namespace clvr
