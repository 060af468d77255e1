// The ray-caster choice rule, its --kernel parsing and the launch shapes.
#include "render/opencl/kernel_variant.h"

#include <gtest/gtest.h>

#include "cl/device_context.h"
#include "util/error.h"

namespace clvr {
namespace {

DeviceLimits device(bool cpu) {
  DeviceLimits d;
  d.is_cpu = cpu;
  d.images = true;
  return d;
}

TEST(KernelVariant, AutoPicksTheCpuVariantOnCpuDevicesUnlessImagesAreAskedFor) {
  EXPECT_EQ(chooseKernel(KernelChoice::Auto, device(true), false), KernelVariant::Cpu);
  EXPECT_EQ(chooseKernel(KernelChoice::Auto, device(true), true), KernelVariant::Gpu);
  EXPECT_EQ(chooseKernel(KernelChoice::Auto, device(false), false), KernelVariant::Gpu);
  EXPECT_EQ(chooseKernel(KernelChoice::Auto, device(false), true), KernelVariant::Gpu);
}

TEST(KernelVariant, AnExplicitChoiceIsObeyed) {
  EXPECT_EQ(chooseKernel(KernelChoice::Gpu, device(true), false), KernelVariant::Gpu);
  EXPECT_EQ(chooseKernel(KernelChoice::Cpu, device(false), false), KernelVariant::Cpu);
  EXPECT_THROW(chooseKernel(KernelChoice::Cpu, device(true), true), InputError);
}

TEST(KernelVariant, ParsesTheThreeNamesAndRejectsOthers) {
  EXPECT_EQ(parseKernelChoice("auto"), KernelChoice::Auto);
  EXPECT_EQ(parseKernelChoice("cpu"), KernelChoice::Cpu);
  EXPECT_EQ(parseKernelChoice("gpu"), KernelChoice::Gpu);
  try {
    parseKernelChoice("GPU");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--kernel 'GPU': expected auto, cpu or gpu");
  }
  EXPECT_STREQ(kernelVariantName(KernelVariant::Cpu), "cpu");
  EXPECT_STREQ(kernelVariantName(KernelVariant::Gpu), "gpu");
}

TEST(KernelVariant, CpuLaunchCoversTheFootprintInPacketsOfFourByFour) {
  // 37x6 pixels: 10x2 packets, rounded up to work-groups of 2x2 packets.
  const KernelLaunch c = kernelLaunch(KernelVariant::Cpu, 37, 6, 8);
  EXPECT_EQ(c.global[0], 10u);
  EXPECT_EQ(c.global[1], 2u);
  EXPECT_EQ(c.local[0], 2u);
  const KernelLaunch g = kernelLaunch(KernelVariant::Gpu, 37, 6, 8);
  EXPECT_EQ(g.global[0], 40u);
  EXPECT_EQ(g.global[1], 8u);
  EXPECT_EQ(g.local[0], 8u);
}

TEST(KernelVariant, AnEmptyFootprintIsLaunchedAsOneGroup) {
  // The renderer builds its kernels by launching them over no pixels before
  // a frame is timed; OpenCL 1.2 rejects a global range of 0.
  const KernelLaunch c = kernelLaunch(KernelVariant::Cpu, 0, 0, 8);
  EXPECT_EQ(c.global[0], c.local[0]);
  EXPECT_EQ(c.global[1], c.local[1]);
  const KernelLaunch g = kernelLaunch(KernelVariant::Gpu, 0, 0, 8);
  EXPECT_EQ(g.global[0], 8u);
  EXPECT_EQ(g.global[1], 8u);
  EXPECT_EQ(coveringRange(0, 5, 4)[0], 4u);
  EXPECT_EQ(coveringRange(0, 5, 4)[1], 8u);
}

TEST(KernelVariant, DefinesSelectTheStorageOnlyForTheGpuVariant) {
  const std::string cpu = kernelDefines(KernelVariant::Cpu, DType::F32, Storage::Buffer, false, true, 3);
  EXPECT_NE(cpu.find("-DVOXEL_T=float"), std::string::npos);
  EXPECT_NE(cpu.find("-DVOXEL_IS_FLOAT"), std::string::npos);
  EXPECT_NE(cpu.find("-DCLASSIFY_PREINTEGRATED"), std::string::npos);
  EXPECT_EQ(cpu.find("STORAGE"), std::string::npos);
  const std::string gpu = kernelDefines(KernelVariant::Gpu, DType::U8, Storage::Image, true, false, 3);
  EXPECT_NE(gpu.find("-DSTORAGE_IMAGE"), std::string::npos);
  EXPECT_NE(gpu.find("-DFILTER_LINEAR"), std::string::npos);
  EXPECT_NE(gpu.find("-DMACRO_SHIFT=3"), std::string::npos);
}

}  // namespace
}  // namespace clvr
