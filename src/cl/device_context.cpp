// Device selection, limits and the program cache (in process, keyed by
// kernel and options; on disk, keyed by device, driver, source and options,
// because a PoCL build costs about 0.85 s and a cached binary loads at once).
#include "cl/device_context.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>
#include <xxhash.h>

#include "cl/cl_error.h"
#include "cl/kernel_sources.h"
#include "util/cache_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

std::vector<cl::Device> allDevices() {
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    platforms.clear();  // the ICD loader reports "no platform" as an error
  }
  std::vector<cl::Device> devices;
  for (auto& p : platforms) {
    std::vector<cl::Device> d;
    try {
      p.getDevices(CL_DEVICE_TYPE_ALL, &d);
    } catch (const cl::Error&) {
      continue;
    }
    devices.insert(devices.end(), d.begin(), d.end());
  }
  return devices;
}

DeviceLimits readLimits(const cl::Device& d) {
  DeviceLimits l;
  l.name = d.getInfo<CL_DEVICE_NAME>();
  l.platform = cl::Platform(d.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_NAME>();
  l.is_cpu = (d.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0;
  l.images = d.getInfo<CL_DEVICE_IMAGE_SUPPORT>() == CL_TRUE;
  l.global_mem = d.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
  l.max_alloc = d.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>();
  if (l.images) {
    l.image3d_max[0] = d.getInfo<CL_DEVICE_IMAGE3D_MAX_WIDTH>();
    l.image3d_max[1] = d.getInfo<CL_DEVICE_IMAGE3D_MAX_HEIGHT>();
    l.image3d_max[2] = d.getInfo<CL_DEVICE_IMAGE3D_MAX_DEPTH>();
  }
  l.max_work_group = d.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>();
  l.compute_units = std::max<cl_uint>(1, d.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
  l.correctly_rounded_sqrt =
      (d.getInfo<CL_DEVICE_SINGLE_FP_CONFIG>() & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) != 0;
  return l;
}

}  // namespace

std::vector<std::string> listDevices() {
  std::vector<std::string> lines;
  int i = 0;
  for (const auto& d : allDevices()) {
    const DeviceLimits l = readLimits(d);
    lines.push_back(fmt(i++, ": ", l.name, " (", l.platform, ", ", l.is_cpu ? "CPU" : "GPU/accelerator", ", ",
                        l.global_mem >> 20, " MiB, images ", l.images ? "yes" : "no", ")"));
  }
  return lines;
}

DeviceContext::DeviceContext(int index) {
  const std::vector<cl::Device> devices = allDevices();
  if (devices.empty())
    throw InputError(
        "no OpenCL device found: install an OpenCL driver (e.g. 'apt-get install pocl-opencl-icd' for the CPU)");
  if (index >= int(devices.size()))
    throw InputError(fmt("--device ", index, ": only ", devices.size(), " OpenCL device(s) (see 'clvr devices')"));
  if (index < 0) {
    index = 0;
    for (size_t i = 0; i < devices.size(); ++i)
      if (devices[i].getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU) {
        index = int(i);
        break;
      }
  }
  device_ = devices[size_t(index)];
  limits_ = readLimits(device_);
  context_ = cl::Context(device_);
  queue_ = cl::CommandQueue(context_, device_, CL_QUEUE_PROFILING_ENABLE);
}

cl::Program& DeviceContext::program(const std::string& name, const std::string& defines) {
  const std::string options = defines + " -cl-std=CL1.2" +
                              (limits_.correctly_rounded_sqrt ? " -cl-fp32-correctly-rounded-divide-sqrt" : "");
  const std::string key = name + "|" + options;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = programs_.find(key); it != programs_.end()) return it->second;

  const std::string source = kernelSource(name.c_str());
  const std::string identity = limits_.platform + "|" + limits_.name + "|" + device_.getInfo<CL_DRIVER_VERSION>() +
                               "|" + options + "|" + source;
  std::ostringstream hex;
  hex << std::hex << XXH3_64bits(identity.data(), identity.size());
  const std::filesystem::path dir = cacheRoot();
  const std::filesystem::path file = dir.empty() ? std::filesystem::path() : dir / (name + "-" + hex.str() + ".bin");

  // A cached binary that fails to load or build is ignored and rebuilt.
  if (!file.empty() && std::filesystem::exists(file)) {
    std::ifstream in(file, std::ios::binary);
    std::vector<unsigned char> bin((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      cl::Program p(context_, {device_}, cl::Program::Binaries{bin});
      p.build({device_}, options.c_str());
      return programs_.emplace(key, std::move(p)).first->second;
    } catch (const cl::Error&) {
    }
  }

  cl::Program p(context_, source);
  try {
    p.build({device_}, options.c_str());
  } catch (const cl::Error&) {
    throw KernelBuildError(fmt("building kernel ", name, ".cl for ", limits_.name, " with '", options,
                               "' failed:\n", p.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_)));
  }
  ++source_builds_;
  if (!file.empty()) {
    try {
      std::filesystem::create_directories(dir);
      const auto bins = p.getInfo<CL_PROGRAM_BINARIES>();
      if (!bins.empty() && !bins[0].empty()) {
        const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
        std::ofstream(tmp, std::ios::binary).write(reinterpret_cast<const char*>(bins[0].data()),
                                                   std::streamsize(bins[0].size()));
        std::filesystem::rename(tmp, file);
      }
    } catch (const std::exception&) {
      // The cache is an optimisation: an unwritable cache directory is not an error.
    }
  }
  return programs_.emplace(key, std::move(p)).first->second;
}

double DeviceContext::blockOverheadSeconds() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (block_overhead_s_ >= 0.0) return block_overhead_s_;
  }
  cl::Kernel k(program("composite", ""), "composite_under");
  cl::Buffer a(context_, CL_MEM_READ_WRITE, 64 * 16), b(context_, CL_MEM_READ_WRITE, 64 * 16);
  std::vector<float> host(64 * 4, 0.0f);
  k.setArg(0, cl_int4{{0, 0, 8, 8}});
  k.setArg(1, cl_int(8));
  k.setArg(2, a);
  k.setArg(3, b);
  std::vector<double> runs;
  for (int i = 0; i < 6; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    queue_.enqueueWriteBuffer(a, CL_TRUE, 0, host.size() * 4, host.data());
    queue_.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(8, 8));
    queue_.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(8, 8));
    queue_.finish();
    if (i > 0) runs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(runs.begin(), runs.end());
  const std::lock_guard<std::mutex> lock(mutex_);
  block_overhead_s_ = runs[runs.size() / 2];
  return block_overhead_s_;
}

DeviceContext& sharedDevice(int index) {
  static std::mutex mutex;
  // Never destroyed: an OpenCL context released from a static destructor can
  // outlive the ICD loader's own teardown.
  static auto* const devices = new std::map<int, std::unique_ptr<DeviceContext>>();
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<DeviceContext>& dev = (*devices)[index];
  if (!dev) {
    try {
      dev = std::make_unique<DeviceContext>(index);
    } catch (...) {
      devices->erase(index);
      throw;
    }
  }
  return *dev;
}

}  // namespace clvr
