// The one place where input samples become store samples: a RegionReader
// over any SampleReader that converts the file's type to the device type
// (deviceTypeFor), applies a linear rescaling, and replaces NaN and Inf by
// the documented rule, so every format reader gets the same value handling.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "io/region_reader.h"
#include "io/sample_reader.h"

namespace clvr {

/// What the NaN/Inf rule found and replaced, over the whole volume.
struct NonFiniteReport {
  bool scanned = false;   ///< false: no non-finite sample was met, so no pre-pass ran
  uint64_t nan = 0, pos_inf = 0, neg_inf = 0;
  bool has_finite = false;
  float min_finite = 0.0f, max_finite = 0.0f;  ///< the replacement values
};

/// Converts samples read through a SampleReader to `info.dtype`.
///
/// NaN/Inf rule (float data, or values made by rescaling): NaN becomes the
/// volume's smallest finite value, +Inf its largest, -Inf its smallest (0 if
/// the volume has no finite value). Replacements therefore lie inside the
/// data's own range: trilinear interpolation next to them stays finite, value
/// ranges and transfer-function presets are not stretched, and the renderer
/// never sees a NaN. The volume's finite range needs one pass over the data;
/// it runs (once, streaming, 4 MiB at a time) only when the first non-finite
/// sample is met, so clean files pay nothing. Finite float64 values beyond
/// the float range clamp to +-FLT_MAX.
///
/// Memory: reads in chunks of at most 4 MiB of file samples, so a box read
/// costs the output buffer plus 4 MiB whatever the file type's width; a file
/// whose type is the device type and needs no rescaling is read straight
/// into the output.
class ConvertingReader : public RegionReader {
 public:
  /// `info` is the grid with the device dtype; `name` is used in messages.
  ConvertingReader(std::unique_ptr<SampleReader> src, const VolumeInfo& info, double slope, double inter,
                   std::string name);

  const VolumeInfo& info() const override { return info_; }
  void readBox(const Box3& box, std::byte* out) const override;
  std::string describe() const override;
  const SampleReader* sampleReader() const override { return src_.get(); }
  /// The file's sample type.
  FileType fileType() const { return src_->type(); }
  /// Non-finite samples found so far (complete once a pass has run).
  NonFiniteReport nonFinite() const;

 private:
  void scanOnce() const;
  template <typename T>
  void convertRun(const T* in, uint64_t n, std::byte* out) const;

  std::unique_ptr<SampleReader> src_;
  VolumeInfo info_;
  double slope_, inter_;
  bool scaled_;
  std::string name_;
  mutable std::once_flag scan_once_;
  mutable NonFiniteReport report_;
};

/// Calls f(sub_box) for boxes covering `box` in x-fastest order, each at most
/// `max_samples` samples (at least one row piece), so a box can be processed
/// through a bounded buffer.
template <typename F>
void forEachChunk(const Box3& box, uint64_t max_samples, F f) {
  const int64_t ex = box.extent(0), ey = box.extent(1);
  if (uint64_t(ex) > max_samples) {  // split rows
    for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
      for (int64_t y = box.lo[1]; y < box.hi[1]; ++y)
        for (int64_t x = box.lo[0]; x < box.hi[0]; x += int64_t(max_samples))
          f(Box3{{x, y, z}, {std::min(box.hi[0], x + int64_t(max_samples)), y + 1, z + 1}});
    return;
  }
  const int64_t rows = std::max<int64_t>(1, int64_t(max_samples / uint64_t(ex)));
  if (rows < ey) {  // split slices into groups of rows
    for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
      for (int64_t y = box.lo[1]; y < box.hi[1]; y += rows)
        f(Box3{{box.lo[0], y, z}, {box.hi[0], std::min(box.hi[1], y + rows), z + 1}});
    return;
  }
  const int64_t slices = std::max<int64_t>(1, int64_t(max_samples / uint64_t(ex * ey)));
  for (int64_t z = box.lo[2]; z < box.hi[2]; z += slices)
    f(Box3{{box.lo[0], box.lo[1], z}, {box.hi[0], box.hi[1], std::min(box.hi[2], z + slices)}});
}

}  // namespace clvr
