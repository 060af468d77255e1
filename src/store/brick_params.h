// The brick size and ghost width every brick source and the volume divider
// accept, checked in one place.
#pragma once

#include <cstdint>
#include <string>

namespace clvr {

/// Largest brick edge accepted: the per-axis dims limit of validateVolumeInfo.
constexpr int64_t kMaxBrickSize = int64_t(1) << 24;

/// Throws InputError naming `what` unless 1 <= brick_size <= kMaxBrickSize
/// and 0 <= ghost <= brick_size (a wider ghost would copy whole neighbours).
void validateBrickParams(int64_t brick_size, int ghost, const std::string& what);

}  // namespace clvr
