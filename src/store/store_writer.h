// Writing a complete store, level 0 and its pyramid, so that it appears at
// its path whole or not at all: what `clvr convert` does and what the store
// cache (store_cache.h) does for inputs rendered directly.
#pragma once

#include <string>

#include "io/region_reader.h"
#include "store/volume_divider.h"

namespace clvr {

/// What writeStore did.
struct StoreWriteReport {
  ConvertReport level0;  ///< the divider's pass over the input
  int levels = 0;        ///< pyramid levels built
};

/// Converts `in` into the store `out` (which must not exist) with `levels`
/// pyramid levels (0: auto, -1: none, see buildPyramid). Level 0 and the
/// pyramid are built under `out.partial-<pid>` and renamed together, so `out`
/// appears complete or not at all; on any error the partial directory is
/// removed and the error rethrown.
StoreWriteReport writeStore(const RegionReader& in, const std::string& out, const ConvertOptions& opt, int levels);

}  // namespace clvr
