// Where clvr keeps what it can rebuild (compiled kernels, stores of inputs
// rendered directly): one root that every cache shares.
#pragma once

#include <filesystem>

namespace clvr {

/// $CLVR_CACHE_DIR if set, else $XDG_CACHE_HOME/clvr, else ~/.cache/clvr;
/// empty when none of those variables is set (then nothing is cached on disk).
std::filesystem::path cacheRoot();

}  // namespace clvr
