// Level 0 plus pyramid under a partial name, then one rename.
#include "store/store_writer.h"

#include <unistd.h>

#include <filesystem>

#include "store/pyramid.h"

namespace clvr {

static std::string partialStorePath(const std::string& out) { return out + ".partial-" + std::to_string(::getpid()); }

StoreWriteReport writeStore(const RegionReader& in, const std::string& out, const ConvertOptions& opt, int levels) {
  const std::string partial = partialStorePath(out);
  StoreWriteReport r;
  try {
    r.level0 = convertToStore(in, partial, opt);
    r.levels = levels < 0 ? 0 : buildPyramid(partial, levels, opt);
    std::filesystem::rename(partial, out);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(partial, ec);
    throw;
  }
  return r;
}

}  // namespace clvr
