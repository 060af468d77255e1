// What a clvr::Volume holds: its brick sources (level 0 first) and how the
// input policy (store/input_source.h) made them.
#pragma once

#include <memory>
#include <vector>

#include "clvr/clvr.h"
#include "store/input_source.h"

namespace clvr {

struct Volume::Impl {
  InputSource input;           ///< levels, mode, memory held, notes
  bool demo = false;           ///< the default transfer function is "demo"
  const void* view = nullptr;  ///< the samples of a memory view
};

}  // namespace clvr
