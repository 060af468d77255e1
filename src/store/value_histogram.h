// The value histogram of a volume: equal bins over [min, max] of its
// samples (float32 NaNs left out), counted by `clvr info --scan`, stored in
// a store at convert time as `histogram.json`, and read by `--window auto`.
//
// histogram.json (optional: a store without it, as older clvr wrote, opens
// and renders as before; readers of format version 2 ignore the file):
//   {"lo": min, "hi": max, "bins": [n0, n1, ...], "hash": "<16 hex digits>"}
// "hash" is XXH3-64 over lo and hi (IEEE doubles) and the bins (uint64),
// all little-endian; `clvr verify` checks it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/volume_info.h"
#include "store/brick_source.h"

namespace clvr {

constexpr const char* kHistogramFile = "histogram.json";
/// Bins of a stored histogram (and `clvr info --scan`'s default).
constexpr int kHistogramBins = 256;

/// A value histogram over [lo, hi] in equal bins, with percentiles read from it.
struct ValueHistogram {
  double lo = 0.0, hi = 0.0;
  std::vector<uint64_t> bins;
  /// The value below which `p` (0..1) of the counted samples lie, to bin resolution.
  double percentile(double p) const;
  uint64_t total() const;
  /// Bin of the finite value x in [lo, hi]: the one formula every count uses,
  /// so a stored histogram equals a scan's bin for bin.
  size_t binOf(double x) const {
    const double scale = hi > lo ? double(bins.size()) / (hi - lo) : 0.0;
    const double at = (x - lo) * scale;
    return std::min(bins.size() - 1, size_t(at > 0.0 ? at : 0.0));
  }
  /// Counts the samples of `core` from `data`, which holds the box
  /// `data_box` (containing `core`) of `dtype` samples, x fastest.
  void addBox(const std::byte* data, const Box3& data_box, const Box3& core, DType dtype);
};

/// Exact counts of each value of an integer volume (uint8, uint16, int16),
/// so its histogram needs one pass: its range is known only at the end.
class IntegerValueCounts {
 public:
  explicit IntegerValueCounts(DType dtype);
  void addBox(const std::byte* data, const Box3& data_box, const Box3& core);
  /// `bins` bins over [min, max] of the values counted; nullopt if none.
  std::optional<ValueHistogram> histogram(int bins) const;

 private:
  DType dtype_;
  int64_t offset_;  ///< counts_[v + offset_] counts value v
  std::vector<uint64_t> counts_;
};

/// The histogram of a brick source from its bricks' cores (integers: one
/// pass; float32: the range, then the bins); nullopt when no sample is
/// finite or the range is infinite. What --window auto uses when a volume
/// has no stored histogram.
std::optional<ValueHistogram> scanSourceHistogram(const BrickSource& src, int bins = kHistogramBins);

/// Writes `h` as `dir`/histogram.json (created new, fsynced); returns its bytes.
uint64_t writeHistogramFile(const ValueHistogram& h, const std::string& dir);
/// The histogram stored in the store `dir`, or nullopt when it has none.
/// Throws InputError naming the file when it is malformed or its hash does
/// not match its contents.
std::optional<ValueHistogram> readHistogramFile(const std::string& dir);

}  // namespace clvr
