// The OpenCL device the tests run on (PoCL's CPU device in CI), opened once
// per test process because opening a context costs more than most tests.
#pragma once

#include "cl/device_context.h"

namespace clvr::test {

/// The default device; CLVR_TEST_DEVICE=N picks device N instead.
DeviceContext& testDevice();

}  // namespace clvr::test
