// clvr::devices, clvr::version and the flag names each call reads.
#include "api/api_errors.h"
#include "api/input_flags.h"
#include "cl/device_context.h"

#ifndef CLVR_VERSION
#define CLVR_VERSION "0.0.0"
#endif

namespace clvr {

std::vector<std::string> devices() {
  return translateErrors([] { return listDevices(); });
}

std::string version() { return CLVR_VERSION; }

std::vector<std::string> renderFlagNames() { return renderFlagList(); }

std::vector<std::string> inputFlagNames() { return inputFlagList(); }

std::vector<std::string> convertFlagNames() {
  std::vector<std::string> names = convertOnlyFlagList();
  names.insert(names.end(), inputFlagList().begin(), inputFlagList().end());
  return names;
}

}  // namespace clvr
