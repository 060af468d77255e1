// The value range of a run of samples, which the renderer uses to skip bricks
// the transfer function makes empty.
#pragma once

#include <cstddef>
#include <cstdint>

#include "io/volume_info.h"

namespace clvr {

/// Minimum and maximum of some samples, in the data's own units.
struct ValueRange {
  bool valid = false;  ///< false when no sample had a value (none, or all NaN)
  float min = 0.0f;
  float max = 0.0f;
};

/// The range of `count` native-endian samples of type `t` at `data`.
/// float32 NaNs are skipped: a NaN sample has no value to classify, and
/// letting it poison the range would keep every such brick from being culled.
/// Integer samples convert to float exactly (all are below 2^24).
ValueRange computeRange(const std::byte* data, uint64_t count, DType t);

}  // namespace clvr
