// What a clvr::Volume holds: its brick sources, level 0 first.
#pragma once

#include <memory>
#include <vector>

#include "clvr/clvr.h"
#include "store/brick_source.h"

namespace clvr {

struct Volume::Impl {
  std::vector<std::unique_ptr<BrickSource>> levels;  ///< level 0, then a store's pyramid levels
  bool demo = false;                                 ///< the default transfer function is "demo"
  const void* view = nullptr;                        ///< the samples of a memory view
};

}  // namespace clvr
