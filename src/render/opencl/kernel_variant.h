// The two ray casters (kernels/raycast.cl for GPUs, kernels/raycast_cpu.cl
// for CPU devices): which one a render uses, how it is built and launched.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "cl/opencl.h"
#include "cl/residency.h"
#include "io/volume_info.h"
#include "partition/cost_model.h"

namespace clvr {

struct DeviceLimits;

/// --kernel: the ray caster asked for.
enum class KernelChoice { Auto, Cpu, Gpu };
/// The ray caster a render uses. Both take the same samples and give the
/// same images (tests/render/kernel_variants_cl_test.cpp).
enum class KernelVariant { Cpu, Gpu };

/// Parses --kernel auto|cpu|gpu; anything else is an InputError.
KernelChoice parseKernelChoice(const std::string& text);
/// "cpu" or "gpu" (the stats' "kernel").
const char* kernelVariantName(KernelVariant v);

/// The rule: --kernel cpu|gpu is obeyed; auto takes the CPU variant on a CPU
/// device (CL_DEVICE_TYPE_CPU) unless --storage image is asked for, else the
/// GPU variant. The CPU variant reads buffers only: --kernel cpu with
/// --storage image is an InputError. `storage_is_image`: --storage image.
KernelVariant chooseKernel(KernelChoice choice, const DeviceLimits& device, bool storage_is_image);

/// The embedded program of a variant ("raycast" or "raycast_cpu").
const char* kernelProgram(KernelVariant v);
/// The embedded projection program of a variant ("project" or "project_cpu",
/// render/opencl/projection_pass.h); same defines as kernelProgram's plus
/// -DPROJECT_MODE, same launch shape.
const char* projectionProgram(KernelVariant v);
/// Build defines for a variant and the render's data type, storage, filter
/// and classification.
std::string kernelDefines(KernelVariant v, DType t, Storage storage, bool filter_linear, bool preintegrated,
                          int macro_shift);
/// The largest block (voxels) a variant indexes: the CPU variant uses 32-bit
/// voxel indices.
uint64_t maxBlockVoxels(KernelVariant v);

/// `v` rounded up to a multiple of `m`: an NDRange's global size over `v`
/// work-items in groups of `m`.
size_t roundUpToMultiple(size_t v, size_t m);
/// The global NDRange over w x h work-items in groups of local x local: one
/// group at least (OpenCL 1.2 rejects an empty range, and a launch over an
/// empty footprint is how a kernel is built before a frame; see renderer.cpp).
cl::NDRange coveringRange(size_t w, size_t h, size_t local);

/// NDRange of a raycast launch over a footprint of w x h pixels.
struct KernelLaunch {
  cl::NDRange global, local;
};
/// The GPU variant runs one work-item per pixel in `local` x `local` groups;
/// the CPU variant one per packet of 4x4 pixels (kernels/raycast_cpu.cl).
KernelLaunch kernelLaunch(KernelVariant v, int w, int h, size_t local);

/// How `device` deals a variant's work-groups to its threads, for the cost
/// model: the CPU variant's groups (2x2 packets, 8x8 pixels) to a CPU
/// device's compute units by PoCL's rule (CastSchedule); not modelled for
/// the GPU variant.
CastSchedule castSchedule(KernelVariant v, const DeviceLimits& device);

}  // namespace clvr
