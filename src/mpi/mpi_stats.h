// The stats of a distributed render: each rank's figures per frame (its
// render's RenderStats, its render and compositing times, pixels sent and
// received), gathered on rank 0 into one object with the single-process
// keys summed over the ranks (bytes, samples, blocks; peaks are the largest,
// time_s.total the frame's wall time), "mpi" (ranks, scheme, load imbalance
// = max / mean of the ranks' render times, compositing time, pixels
// exchanged) and "ranks" (each rank's figures).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/volume_info.h"
#include "mpi/mpi_exchange.h"
#include "render/render_stats.h"
#include "store/input_source.h"

namespace clvr {

/// One rank's figures for one frame, as JSON (what rank 0 gathers).
nlohmann::json rankFrameJson(int rank, const std::string& device, const Box3& region, const RenderStats& st,
                             double render_s, const ExchangeStats& ex, double frame_s);
/// One frame's object from every rank's rankFrameJson (index = rank).
nlohmann::json combineRanks(const std::vector<nlohmann::json>& ranks, const std::string& scheme);
/// A sequence's object from its frames' objects (sums, peaks, "frames").
nlohmann::json combineFrames(const std::vector<nlohmann::json>& frames);

/// Collects a rank's frames and gathers them on rank 0.
class RankRun {
 public:
  RankRun(int rank, int size, std::string scheme, std::string device, const Box3& region)
      : rank_(rank), size_(size), scheme_(std::move(scheme)), device_(std::move(device)), region_(region) {}
  void addFrame(const RenderStats& st, double render_s, const ExchangeStats& ex, double frame_s);
  /// Collective: the run's stats as JSON text on rank 0, "" elsewhere.
  std::string gather(bool sequence, InputMode mode, uint64_t bytes_decoded) const;

 private:
  int rank_, size_;
  std::string scheme_, device_;
  Box3 region_;
  std::vector<nlohmann::json> frames_;
};

}  // namespace clvr
