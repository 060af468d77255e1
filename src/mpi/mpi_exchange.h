// Running a compositing schedule (composite_schedule.h) over MPI
// point-to-point messages: per round every rank posts its receives, sends
// the overlapping parts of its pixels, waits, and merges the parts front to
// back; then rank 0 gathers the final bands into the frame.
#pragma once

#include <cstdint>
#include <vector>

#include "mpi/composite_schedule.h"
#include "mpi/tile_merge.h"
#include "render/image.h"

namespace clvr {

/// What one rank moved in one round (the gather to rank 0 is the last).
struct RoundTraffic {
  int messages = 0;  ///< sent
  int64_t pixels_sent = 0, pixels_received = 0;
};

struct ExchangeStats {
  double seconds = 0.0;  ///< rounds and gather, on this rank
  int64_t pixels_sent = 0, pixels_received = 0;  ///< rounds and gather
  int messages_sent = 0;
  std::vector<RoundTraffic> rounds;  ///< per round, then the gather
};

/// Composites every rank's `mine` (over schedule.initial[rank]) by `rule`;
/// returns the frame on rank 0 and an empty image elsewhere.
ImageRGBA exchangeAndMerge(const CompositeSchedule& schedule, Tile mine, MergeRule rule, int width, int height,
                           ExchangeStats* stats);

}  // namespace clvr
