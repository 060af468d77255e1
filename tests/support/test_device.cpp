// The test device: the process's shared context (CLVR_TEST_DEVICE or the
// default), so tests and the API renders they make share its programs.
#include "support/test_device.h"

#include <cstdlib>

namespace clvr::test {

DeviceContext& testDevice() {
  const char* env = std::getenv("CLVR_TEST_DEVICE");
  return sharedDevice(env ? std::atoi(env) : -1);
}

}  // namespace clvr::test
