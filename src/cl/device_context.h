// The device stage's entry: picks an OpenCL device, holds its context and
// queue, reads the limits the partition must respect, and builds the embedded
// kernels through a per-device program cache.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cl/opencl.h"

namespace clvr {

/// What the partition and residency manager need to know about a device.
struct DeviceLimits {
  std::string name;
  std::string platform;
  bool is_cpu = false;
  bool images = false;
  uint64_t global_mem = 0;
  uint64_t max_alloc = 0;
  size_t image3d_max[3] = {0, 0, 0};
  size_t max_work_group = 1;
  unsigned compute_units = 1;  ///< CL_DEVICE_MAX_COMPUTE_UNITS (PoCL's CPU device: its threads)
  bool correctly_rounded_sqrt = false;
};

/// One line per OpenCL device: "0: NAME (PLATFORM, CPU|GPU, N MiB)".
std::vector<std::string> listDevices();

/// An OpenCL device with its context, an in-order profiling queue and its
/// built programs. program() and blockOverheadSeconds() may be called from
/// several threads (renders through the API share one context per device).
class DeviceContext {
 public:
  /// Opens device `index` of listDevices(); -1 picks the default (the first
  /// GPU, else the first device). Throws InputError when there is none.
  explicit DeviceContext(int index = -1);

  const DeviceLimits& limits() const { return limits_; }
  cl::Context& context() { return context_; }
  cl::Device& device() { return device_; }
  cl::CommandQueue& queue() { return queue_; }

  /// The program of embedded kernel `name` built with `options` (defines),
  /// from the in-process cache, the on-disk binary cache or a fresh build.
  cl::Program& program(const std::string& name, const std::string& options);
  /// Seconds one block costs beyond its bytes: a small upload, two kernel
  /// launches and a wait, measured once on this device (median of 5); the
  /// partition's cost model weighs blocks by it.
  double blockOverheadSeconds();
  /// How many programs were compiled from source by this context (tests).
  int sourceBuilds() const { return source_builds_; }

 private:
  cl::Device device_;
  cl::Context context_;
  cl::CommandQueue queue_;
  DeviceLimits limits_;
  std::mutex mutex_;  // guards programs_, source_builds_ and block_overhead_s_
  std::map<std::string, cl::Program> programs_;
  int source_builds_ = 0;
  double block_overhead_s_ = -1.0;
};

/// The process's context for device `index` (-1: the default), opened on
/// first use and kept until exit, so that each render through the API reuses
/// the programs and the block overhead the ones before it built and measured
/// instead of opening a context and loading every program again (a PoCL
/// context with the ray caster's program costs ~0.2 s). Throws as the
/// constructor does, and then opens nothing.
DeviceContext& sharedDevice(int index);

}  // namespace clvr
