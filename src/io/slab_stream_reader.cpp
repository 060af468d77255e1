// The forward slice window.
#include "io/slab_stream_reader.h"

#include <algorithm>
#include <cstring>

namespace clvr {

void SlabStreamReader::advanceTo(int64_t lo, int64_t hi) const {
  const VolumeInfo& v = in_.info();
  const uint64_t slice = uint64_t(v.dims[0]) * uint64_t(v.dims[1]) * uint64_t(dtypeBytes(v.dtype));
  if (lo >= z1_) {  // nothing kept: start the window at lo
    window_.clear();
    z0_ = z1_ = lo;
  } else if (lo > z0_) {  // drop the slices below lo
    const uint64_t drop = uint64_t(lo - z0_) * slice;
    std::memmove(window_.data(), window_.data() + drop, window_.size() - drop);
    window_.resize(window_.size() - drop);
    z0_ = lo;
  }
  if (hi <= z1_) return;
  window_.resize(uint64_t(hi - z0_) * slice);
  const Box3 fresh{{0, 0, z1_}, {v.dims[0], v.dims[1], hi}};
  try {
    in_.readBox(fresh, window_.data() + uint64_t(z1_ - z0_) * slice);
  } catch (...) {
    window_.clear();
    z0_ = z1_ = 0;
    throw;
  }
  z1_ = hi;
}

void SlabStreamReader::readBox(const Box3& box, std::byte* out) const {
  const VolumeInfo& v = in_.info();
  checkBoxInVolume(box, v);
  std::lock_guard<std::mutex> lock(mu_);
  if (box.lo[2] < z0_) {
    in_.readBox(box, out);
    return;
  }
  advanceTo(box.lo[2], box.hi[2]);
  const uint64_t s = uint64_t(dtypeBytes(v.dtype));
  const uint64_t nx = uint64_t(v.dims[0]), ny = uint64_t(v.dims[1]);
  const uint64_t ex = uint64_t(box.extent(0)) * s;
  std::byte* p = out;
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
    for (int64_t y = box.lo[1]; y < box.hi[1]; ++y, p += ex)
      std::memcpy(p, window_.data() + ((uint64_t(z - z0_) * ny + uint64_t(y)) * nx + uint64_t(box.lo[0])) * s, ex);
}

}  // namespace clvr
