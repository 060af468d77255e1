// The choice rule, build defines and launch shape of the two ray casters.
#include "render/opencl/kernel_variant.h"

#include <algorithm>

#include "cl/device_context.h"
#include "util/error.h"

namespace clvr {
namespace {

const char* voxelType(DType t) {
  switch (t) {
    case DType::U8:
      return "uchar";
    case DType::U16:
      return "ushort";
    case DType::I16:
      return "short";
    case DType::F32:
      return "float";
  }
  return "float";
}

/// Pixels per CPU work-item along each axis: a 4x4 packet of 16 rays.
constexpr size_t kPacket = 4;
/// Packets per CPU work-group along each axis (PoCL runs a group's
/// work-items in one loop; groups spread over the cores).
constexpr size_t kCpuGroup = 2;

}  // namespace

KernelChoice parseKernelChoice(const std::string& text) {
  if (text == "auto") return KernelChoice::Auto;
  if (text == "cpu") return KernelChoice::Cpu;
  if (text == "gpu") return KernelChoice::Gpu;
  throw InputError(fmt("--kernel '", text, "': expected auto, cpu or gpu"));
}

const char* kernelVariantName(KernelVariant v) { return v == KernelVariant::Cpu ? "cpu" : "gpu"; }

KernelVariant chooseKernel(KernelChoice choice, const DeviceLimits& device, bool storage_is_image) {
  switch (choice) {
    case KernelChoice::Cpu:
      if (storage_is_image) throw InputError("--kernel cpu reads blocks from buffers: use --storage buffer or auto");
      return KernelVariant::Cpu;
    case KernelChoice::Gpu:
      return KernelVariant::Gpu;
    case KernelChoice::Auto:
      break;
  }
  return device.is_cpu && !storage_is_image ? KernelVariant::Cpu : KernelVariant::Gpu;
}

const char* kernelProgram(KernelVariant v) { return v == KernelVariant::Cpu ? "raycast_cpu" : "raycast"; }

const char* projectionProgram(KernelVariant v) { return v == KernelVariant::Cpu ? "project_cpu" : "project"; }

std::string kernelDefines(KernelVariant v, DType t, Storage storage, bool filter_linear, bool preintegrated,
                          int macro_shift) {
  std::string d = fmt("-DVOXEL_T=", voxelType(t), " -DMACRO_SHIFT=", macro_shift);
  if (preintegrated) d += " -DCLASSIFY_PREINTEGRATED";
  if (v == KernelVariant::Cpu) return d + (t == DType::F32 ? " -DVOXEL_IS_FLOAT" : "");
  d += storage == Storage::Image ? " -DSTORAGE_IMAGE" : " -DSTORAGE_BUFFER";
  if (filter_linear) d += " -DFILTER_LINEAR";
  return d;
}

size_t roundUpToMultiple(size_t v, size_t m) { return (v + m - 1) / m * m; }

cl::NDRange coveringRange(size_t w, size_t h, size_t local) {
  return cl::NDRange(roundUpToMultiple(std::max<size_t>(w, 1), local),
                     roundUpToMultiple(std::max<size_t>(h, 1), local));
}

uint64_t maxBlockVoxels(KernelVariant v) { return v == KernelVariant::Cpu ? (uint64_t(1) << 31) - 1 : ~uint64_t(0); }

KernelLaunch kernelLaunch(KernelVariant v, int w, int h, size_t local) {
  if (v == KernelVariant::Gpu)
    return {coveringRange(size_t(w), size_t(h), local), cl::NDRange(local, local)};
  const size_t pw = (size_t(w) + kPacket - 1) / kPacket, ph = (size_t(h) + kPacket - 1) / kPacket;
  return {coveringRange(pw, ph, kCpuGroup), cl::NDRange(kCpuGroup, kCpuGroup)};
}

CastSchedule castSchedule(KernelVariant v, const DeviceLimits& device) {
  if (v != KernelVariant::Cpu || !device.is_cpu) return {};
  return {int(device.compute_units), int(kPacket * kCpuGroup)};
}

}  // namespace clvr
