// Sub-box copies between dense x-fastest arrays.
#include "io/box_copy.h"

#include <cstring>
#include <vector>

#include "util/error.h"

namespace clvr {

static bool contains(const Box3& outer, const Box3& inner) {
  for (int a = 0; a < 3; ++a)
    if (inner.lo[a] < outer.lo[a] || inner.hi[a] > outer.hi[a]) return false;
  return true;
}

void copyBox(const std::byte* src, const Box3& src_box, std::byte* dst, const Box3& dst_box, const Box3& region,
             int sample_bytes) {
  if (region.empty()) return;
  CLVR_CHECK(contains(src_box, region) && contains(dst_box, region));
  const uint64_t s = uint64_t(sample_bytes);
  const uint64_t sx = uint64_t(src_box.extent(0)), sy = uint64_t(src_box.extent(1));
  const uint64_t dx = uint64_t(dst_box.extent(0)), dy = uint64_t(dst_box.extent(1));
  const auto srcAt = [&](int64_t x, int64_t y, int64_t z) {
    return src + ((uint64_t(z - src_box.lo[2]) * sy + uint64_t(y - src_box.lo[1])) * sx + uint64_t(x - src_box.lo[0])) * s;
  };
  const auto dstAt = [&](int64_t x, int64_t y, int64_t z) {
    return dst + ((uint64_t(z - dst_box.lo[2]) * dy + uint64_t(y - dst_box.lo[1])) * dx + uint64_t(x - dst_box.lo[0])) * s;
  };
  const uint64_t run = uint64_t(region.extent(0)) * s;
  const bool full_rows = region.extent(0) == src_box.extent(0) && region.extent(0) == dst_box.extent(0);
  if (full_rows && region.extent(1) == src_box.extent(1) && region.extent(1) == dst_box.extent(1)) {
    std::memcpy(dstAt(region.lo[0], region.lo[1], region.lo[2]), srcAt(region.lo[0], region.lo[1], region.lo[2]),
                run * uint64_t(region.extent(1)) * uint64_t(region.extent(2)));
    return;
  }
  for (int64_t z = region.lo[2]; z < region.hi[2]; ++z) {
    if (full_rows) {
      std::memcpy(dstAt(region.lo[0], region.lo[1], z), srcAt(region.lo[0], region.lo[1], z),
                  run * uint64_t(region.extent(1)));
      continue;
    }
    for (int64_t y = region.lo[1]; y < region.hi[1]; ++y)
      std::memcpy(dstAt(region.lo[0], y, z), srcAt(region.lo[0], y, z), run);
  }
}

void fillBox(std::byte* dst, const Box3& dst_box, const Box3& region, const std::byte* value, int sample_bytes) {
  if (region.empty()) return;
  CLVR_CHECK(contains(dst_box, region));
  const uint64_t s = uint64_t(sample_bytes);
  const uint64_t dx = uint64_t(dst_box.extent(0)), dy = uint64_t(dst_box.extent(1));
  // One x-run of the value, then a memcpy of it per row.
  std::vector<std::byte> run(uint64_t(region.extent(0)) * s);
  for (uint64_t i = 0; i < run.size(); i += s) std::memcpy(run.data() + i, value, s);
  for (int64_t z = region.lo[2]; z < region.hi[2]; ++z)
    for (int64_t y = region.lo[1]; y < region.hi[1]; ++y)
      std::memcpy(dst + ((uint64_t(z - dst_box.lo[2]) * dy + uint64_t(y - dst_box.lo[1])) * dx +
                         uint64_t(region.lo[0] - dst_box.lo[0])) * s,
                  run.data(), run.size());
}

}  // namespace clvr
