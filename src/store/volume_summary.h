// `clvr info`: what a store or any input file holds -- grid, type, placement,
// bricks, pyramid levels, value range, histogram and bytes on disk -- from
// headers and manifests alone, or (scan) from one sequential pass over an
// input's samples.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/open_volume.h"
#include "io/volume_info.h"
#include "store/value_histogram.h"

namespace clvr {

/// Everything `clvr info` shows.
struct VolumeSummary {
  std::string path;
  std::string kind;          ///< "store" or the reader's description ("NIfTI-1 file 'x.nii.gz'")
  VolumeInfo info;
  int store_version = 0;     ///< stores only
  int64_t brick_size = 0;    ///< stores only
  int ghost = 0;             ///< stores only
  int64_t bricks = 0;        ///< stores only
  int64_t empty_bricks = 0;  ///< stores only: bricks with no value (all NaN)
  std::vector<Index3> level_dims;  ///< stores: level 0 and each pyramid level
  std::optional<std::array<double, 2>> range;  ///< value range, when known
  std::optional<ValueHistogram> histogram;     ///< when scanned, or stored in the store
  bool histogram_stored = false;               ///< histogram is the store's histogram.json, not a scan
  uint64_t bytes_on_disk = 0;
  nlohmann::json toJson() const;
  /// Human-readable lines, one fact each.
  std::string toText() const;
};

/// Summarizes the store or input at `path`. For an input that is not a store
/// the value range and histogram are known only with `scan` (one pass over
/// the samples, `bins` bins); a store's range comes from its bricks' ranges
/// and, without `scan`, its histogram from histogram.json when it has one.
VolumeSummary summarizeVolume(const std::string& path, const RawFlags& raw, bool scan, int bins = kHistogramBins);

}  // namespace clvr
