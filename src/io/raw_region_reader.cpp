// Positioned, run-by-run reads of boxes from raw files.
#include "io/raw_region_reader.h"

#include <algorithm>
#include <utility>

#include "util/error.h"

namespace clvr {

static constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

void swapSampleBytes(std::byte* data, uint64_t count, int sample_bytes) {
  CLVR_CHECK(sample_bytes == 1 || sample_bytes == 2 || sample_bytes == 4, sample_bytes);
  if (sample_bytes == 1) return;
  for (uint64_t i = 0; i < count; ++i) {
    std::byte* p = data + i * uint64_t(sample_bytes);
    std::reverse(p, p + sample_bytes);
  }
}

RawRegionReader::RawRegionReader(RawDesc desc) : desc_(std::move(desc)) {
  validateRawFile(desc_);
  file_ = File::openRead(desc_.path);
}

std::string RawRegionReader::describe() const { return fmt("raw file '", desc_.path, "'"); }

void RawRegionReader::readRun(uint64_t sample_index, uint64_t samples, std::byte* out) const {
  const uint64_t s = uint64_t(dtypeBytes(desc_.info.dtype));
  const uint64_t offset = desc_.header_bytes + sample_index * s;
  const uint64_t got = file_.readAt(offset, out, samples * s);
  if (got != samples * s)
    throw InputError(fmt(desc_.path, ": file ended at byte ", offset + got, " while reading ", samples * s,
                         " bytes at offset ", offset, " (was it truncated after it was opened?)"));
}

void RawRegionReader::readBox(const Box3& box, std::byte* out) const {
  const VolumeInfo& v = desc_.info;
  checkBoxInVolume(box, v);
  const int s = dtypeBytes(v.dtype);
  const uint64_t nx = uint64_t(v.dims[0]), ny = uint64_t(v.dims[1]);
  const uint64_t ex = uint64_t(box.extent(0)), ey = uint64_t(box.extent(1)), ez = uint64_t(box.extent(2));
  const auto index = [&](int64_t x, int64_t y, int64_t z) { return (uint64_t(z) * ny + uint64_t(y)) * nx + uint64_t(x); };
  // Rows that span the volume's width are contiguous in the file, and so are
  // slabs that also span its height: fewer, larger reads.
  const bool full_x = ex == nx;
  const bool full_xy = full_x && ey == ny;
  if (full_xy) {
    readRun(index(0, 0, box.lo[2]), ex * ey * ez, out);
  } else if (full_x) {
    for (uint64_t z = 0; z < ez; ++z)
      readRun(index(0, box.lo[1], box.lo[2] + int64_t(z)), ex * ey, out + z * ex * ey * uint64_t(s));
  } else {
    std::byte* p = out;
    for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
      for (int64_t y = box.lo[1]; y < box.hi[1]; ++y, p += ex * uint64_t(s)) readRun(index(box.lo[0], y, z), ex, p);
  }
  if (desc_.big_endian != kHostBigEndian) swapSampleBytes(out, ex * ey * ez, s);
}

}  // namespace clvr
