// The device compiles the shared structs with the host's layout, the program
// cache builds a program once per context, and a process opens one context
// per device.
#include <gtest/gtest.h>

#include "cl/shared_types.h"
#include "util/error.h"
#include "support/test_device.h"

namespace clvr {
namespace {

TEST(SharedTypes, DeviceLayoutMatchesHost) {
  DeviceContext& dev = test::testDevice();
  cl::Kernel probe(dev.program("layout_probe", ""), "layout_probe");
  constexpr size_t n = sizeof(kHostLayout) / sizeof(kHostLayout[0]);
  cl::Buffer out(dev.context(), CL_MEM_WRITE_ONLY, n * sizeof(cl_uint));
  probe.setArg(0, out);
  dev.queue().enqueueNDRangeKernel(probe, cl::NullRange, cl::NDRange(1));
  std::vector<cl_uint> device(n);
  dev.queue().enqueueReadBuffer(out, CL_TRUE, 0, n * sizeof(cl_uint), device.data());
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(device[i], kHostLayout[i]) << "layout entry " << i;
}

TEST(ProgramCache, BuildsEachProgramOncePerContext) {
  DeviceContext& dev = test::testDevice();
  const int before = dev.sourceBuilds();
  cl::Program& a = dev.program("composite", "-DCLVR_CACHE_TEST=1");
  const int after_first = dev.sourceBuilds();
  cl::Program& b = dev.program("composite", "-DCLVR_CACHE_TEST=1");
  EXPECT_EQ(&a, &b);
  EXPECT_EQ(dev.sourceBuilds(), after_first);
  EXPECT_LE(after_first - before, 1);  // 0 when the on-disk cache already had it
}

TEST(SharedDevice, OneContextPerDeviceAndAFailedOpenKeepsNothing) {
  DeviceContext& a = sharedDevice(-1);
  EXPECT_EQ(&a, &sharedDevice(-1));
  // An index past the last device fails each time it is asked for, with the
  // same error, and leaves the good context as it was.
  for (int i = 0; i < 2; ++i) EXPECT_THROW(sharedDevice(1000), InputError);
  EXPECT_EQ(&a, &sharedDevice(-1));
}

}  // namespace
}  // namespace clvr
