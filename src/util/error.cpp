// Invariant failure reporting.
#include "util/error.h"

namespace clvr::detail {

void checkFailed(const char* expr, const char* file, int line, const std::string& msg) {
  throw std::logic_error(fmt("internal check failed: ", expr, " at ", file, ":", line,
                             msg.empty() ? "" : ": ", msg));
}

}  // namespace clvr::detail
