// Type conversion, rescaling and the NaN/Inf rule between file and store samples.
#include "io/converting_reader.h"

#include <cfloat>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "util/error.h"

namespace clvr {

namespace {

constexpr uint64_t kChunkBytes = 4ull << 20;

template <typename T>
struct Tag {
  using type = T;
};

// Calls f(Tag<T>{}) with T the C++ type of file type t.
template <typename F>
void visitFileType(FileType t, F f) {
  switch (t) {
    case FileType::U8: return f(Tag<uint8_t>{});
    case FileType::I8: return f(Tag<int8_t>{});
    case FileType::U16: return f(Tag<uint16_t>{});
    case FileType::I16: return f(Tag<int16_t>{});
    case FileType::U32: return f(Tag<uint32_t>{});
    case FileType::I32: return f(Tag<int32_t>{});
    case FileType::F32: return f(Tag<float>{});
    case FileType::F64: return f(Tag<double>{});
  }
}

// A double as float, finite values beyond the float range clamped (a plain
// cast would make them Inf, and is undefined behaviour besides).
float toFloat(double v) {
  if (std::isfinite(v) && std::fabs(v) > double(FLT_MAX)) return v > 0 ? FLT_MAX : -FLT_MAX;
  return float(v);
}

}  // namespace

ConvertingReader::ConvertingReader(std::unique_ptr<SampleReader> src, const VolumeInfo& info, double slope,
                                   double inter, std::string name)
    : src_(std::move(src)), info_(info), slope_(slope), inter_(inter), scaled_(slope != 1.0 || inter != 0.0),
      name_(std::move(name)) {
  CLVR_CHECK(src_->dims() == info_.dims);
  CLVR_CHECK(info_.dtype == deviceTypeFor(src_->type(), scaled_), dtypeName(info_.dtype), " for ",
             fileTypeName(src_->type()));
}

std::string ConvertingReader::describe() const { return src_->describe(); }

NonFiniteReport ConvertingReader::nonFinite() const { return report_; }

void ConvertingReader::scanOnce() const {
  std::call_once(scan_once_, [this] {
    NonFiniteReport r;
    r.scanned = true;
    const int fb = fileTypeBytes(src_->type());
    const Box3 all{{0, 0, 0}, info_.dims};
    std::vector<std::byte> buf(size_t(std::min<uint64_t>(uint64_t(all.count()), kChunkBytes / uint64_t(fb))) *
                               size_t(fb));
    visitFileType(src_->type(), [&](auto tag) {
      using T = typename decltype(tag)::type;
      forEachChunk(all, kChunkBytes / uint64_t(fb), [&](const Box3& sub) {
        src_->readBox(sub, buf.data());
        const uint64_t n = uint64_t(sub.count());
        for (uint64_t i = 0; i < n; ++i) {
          T raw;
          std::memcpy(&raw, buf.data() + i * sizeof(T), sizeof(T));
          const float f = toFloat(scaled_ ? double(raw) * slope_ + inter_ : double(raw));
          if (std::isnan(f)) ++r.nan;
          else if (f == INFINITY) ++r.pos_inf;
          else if (f == -INFINITY) ++r.neg_inf;
          else if (!r.has_finite) r.has_finite = true, r.min_finite = r.max_finite = f;
          else r.min_finite = std::min(r.min_finite, f), r.max_finite = std::max(r.max_finite, f);
        }
      });
    });
    report_ = r;
  });
}

template <typename T>
void ConvertingReader::convertRun(const T* in, uint64_t n, std::byte* out) const {
  switch (info_.dtype) {
    case DType::U8:
    case DType::U16:
    case DType::I16:
      // Integer to integer only when lossless (deviceTypeFor): uint8, uint16, int16, int8 -> int16.
      if constexpr (std::is_integral_v<T> && sizeof(T) <= 2) {
        for (uint64_t i = 0; i < n; ++i) {
          if (info_.dtype == DType::U8) out[i] = std::byte(uint8_t(in[i]));
          else if (info_.dtype == DType::U16) { const uint16_t v = uint16_t(in[i]); std::memcpy(out + 2 * i, &v, 2); }
          else { const int16_t v = int16_t(in[i]); std::memcpy(out + 2 * i, &v, 2); }
        }
        return;
      }
      CLVR_CHECK(false, "no integer conversion from ", fileTypeName(src_->type()));
      return;
    case DType::F32:
      for (uint64_t i = 0; i < n; ++i) {
        float f = toFloat(scaled_ ? double(in[i]) * slope_ + inter_ : double(in[i]));
        if (!std::isfinite(f)) {
          scanOnce();
          f = !report_.has_finite ? 0.0f : f == INFINITY ? report_.max_finite : report_.min_finite;
        }
        std::memcpy(out + 4 * i, &f, 4);
      }
      return;
  }
}

void ConvertingReader::readBox(const Box3& box, std::byte* out) const {
  checkBoxInVolume(box, info_);
  const FileType ft = src_->type();
  if (!scaled_ && fileTypeOf(info_.dtype) == ft) {
    src_->readBox(box, out);  // the store's own type: read in place
    if (ft != FileType::F32) return;
    const uint64_t n = uint64_t(box.count());
    for (uint64_t i = 0; i < n; ++i) {
      float f;
      std::memcpy(&f, out + 4 * i, 4);
      if (std::isfinite(f)) continue;
      scanOnce();
      f = !report_.has_finite ? 0.0f : f == INFINITY ? report_.max_finite : report_.min_finite;
      std::memcpy(out + 4 * i, &f, 4);
    }
    return;
  }
  const uint64_t fb = uint64_t(fileTypeBytes(ft)), ob = uint64_t(dtypeBytes(info_.dtype));
  const uint64_t max_samples = kChunkBytes / fb;
  std::vector<std::byte> buf(size_t(std::min<uint64_t>(uint64_t(box.count()), max_samples) * fb));
  const uint64_t ex = uint64_t(box.extent(0)), ey = uint64_t(box.extent(1));
  visitFileType(ft, [&](auto tag) {
    using T = typename decltype(tag)::type;
    forEachChunk(box, max_samples, [&](const Box3& sub) {
      src_->readBox(sub, buf.data());
      const uint64_t sx = uint64_t(sub.extent(0));
      uint64_t at = 0;
      for (int64_t z = sub.lo[2]; z < sub.hi[2]; ++z)
        for (int64_t y = sub.lo[1]; y < sub.hi[1]; ++y, at += sx) {
          const uint64_t o = (uint64_t(z - box.lo[2]) * ey + uint64_t(y - box.lo[1])) * ex + uint64_t(sub.lo[0] - box.lo[0]);
          // at * fb is a multiple of sizeof(T) in new[]-aligned storage: aligned for T.
          const auto* row = reinterpret_cast<const T*>(buf.data() + at * fb);
          convertRun<T>(row, sx, out + o * ob);
        }
    });
  });
}

}  // namespace clvr
