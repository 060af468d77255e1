// Lazily opened shared test device.
#include "support/test_device.h"

#include <cstdlib>
#include <memory>

namespace clvr::test {

DeviceContext& testDevice() {
  static std::unique_ptr<DeviceContext> dev = [] {
    const char* env = std::getenv("CLVR_TEST_DEVICE");
    return std::make_unique<DeviceContext>(env ? std::atoi(env) : -1);
  }();
  return *dev;
}

}  // namespace clvr::test
