// The cache root from the environment.
#include "util/cache_dir.h"

#include <cstdlib>

namespace clvr {

std::filesystem::path cacheRoot() {
  if (const char* x = std::getenv("CLVR_CACHE_DIR"); x && *x) return x;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "clvr";
  if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "clvr";
  return {};
}

}  // namespace clvr
