// Checks on brick size and ghost width.
#include "store/brick_params.h"

#include "util/error.h"

namespace clvr {

void validateBrickParams(int64_t brick_size, int ghost, const std::string& what) {
  if (brick_size < 1 || brick_size > kMaxBrickSize)
    throw InputError(fmt(what, ": brick size ", brick_size, " (expected an integer in [1, ", kMaxBrickSize, "])"));
  if (ghost < 0 || ghost > brick_size)
    throw InputError(fmt(what, ": ghost width ", ghost, " (expected an integer in [0, brick size ", brick_size, "])"));
}

}  // namespace clvr
