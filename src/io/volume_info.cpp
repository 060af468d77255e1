// DType names and box arithmetic.
#include "io/volume_info.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace clvr {

int dtypeBytes(DType t) {
  switch (t) {
    case DType::U8: return 1;
    case DType::U16: return 2;
    case DType::I16: return 2;
    case DType::F32: return 4;
  }
  return 0;
}

const char* dtypeName(DType t) {
  switch (t) {
    case DType::U8: return "uint8";
    case DType::U16: return "uint16";
    case DType::I16: return "int16";
    case DType::F32: return "float32";
  }
  return "?";
}

DType parseDType(const std::string& name, const std::string& what) {
  for (DType t : {DType::U8, DType::U16, DType::I16, DType::F32})
    if (name == dtypeName(t)) return t;
  throw InputError(fmt(what, ": unknown dtype '", name, "' (expected uint8, uint16, int16 or float32)"));
}

Box3 intersect(const Box3& a, const Box3& b) {
  Box3 r;
  for (int i = 0; i < 3; ++i) {
    r.lo[i] = std::max(a.lo[i], b.lo[i]);
    r.hi[i] = std::max(r.lo[i], std::min(a.hi[i], b.hi[i]));
  }
  return r;
}

Box3 growClamped(const Box3& b, int64_t g, const Index3& dims) {
  Box3 r;
  for (int i = 0; i < 3; ++i) {
    r.lo[i] = std::max<int64_t>(0, b.lo[i] - g);
    r.hi[i] = std::min<int64_t>(dims[i], b.hi[i] + g);
  }
  return r;
}

void validateVolumeInfo(const VolumeInfo& v, const std::string& what) {
  const char* axis = "xyz";
  for (int i = 0; i < 3; ++i) {
    if (v.dims[i] <= 0)
      throw InputError(fmt(what, ": dims.", axis[i], " = ", v.dims[i], " (expected a positive size)"));
    if (v.dims[i] > (int64_t(1) << 24))
      throw InputError(fmt(what, ": dims.", axis[i], " = ", v.dims[i], " exceeds the limit of 16777216 samples per axis"));
    if (!(v.spacing[i] > 0.0) || !std::isfinite(v.spacing[i]))
      throw InputError(fmt(what, ": spacing.", axis[i], " = ", v.spacing[i], " (expected a positive finite number)"));
    if (!std::isfinite(v.origin[i]))
      throw InputError(fmt(what, ": origin.", axis[i], " is not finite"));
  }
  // dims are each < 2^24, so the product fits in int64 before the byte check.
  const double bytes = double(v.dims[0]) * double(v.dims[1]) * double(v.dims[2]) * dtypeBytes(v.dtype);
  if (bytes > double(int64_t(1) << 50))
    throw InputError(fmt(what, ": ", v.dims[0], "x", v.dims[1], "x", v.dims[2], " ", dtypeName(v.dtype),
                         " is ", bytes / double(1ull << 40), " TiB, above the 1 PiB limit"));
}

}  // namespace clvr
