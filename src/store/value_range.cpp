// Min/max of sample runs per dtype.
#include "store/value_range.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace clvr {

template <typename T>
static ValueRange rangeOf(const std::byte* data, uint64_t count) {
  ValueRange r;
  T lo{}, hi{};
  bool any = false;
  for (uint64_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, data + i * sizeof(T), sizeof(T));  // no alignment or aliasing assumptions
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(v)) continue;
    }
    if (!any) {
      lo = hi = v;
      any = true;
    } else {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (any) r = {true, float(lo), float(hi)};
  return r;
}

ValueRange computeRange(const std::byte* data, uint64_t count, DType t) {
  switch (t) {
    case DType::U8: return rangeOf<uint8_t>(data, count);
    case DType::U16: return rangeOf<uint16_t>(data, count);
    case DType::I16: return rangeOf<int16_t>(data, count);
    case DType::F32: return rangeOf<float>(data, count);
  }
  return {};
}

}  // namespace clvr
