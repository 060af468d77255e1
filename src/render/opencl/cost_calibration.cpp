// Calibration renders and timed copies for the cost model.
#include "render/opencl/cost_calibration.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <xxhash.h>

#include "cl/kernel_sources.h"
#include "render/opencl/cl_renderer.h"
#include "store/manifest.h"
#include "util/cache_dir.h"
#include "store/memory_source.h"
#include "store/store_source.h"
#include "util/error.h"

namespace clvr {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A calibration scene: an nx x ny x nz uint8 volume of `value`, with `spot`
/// voxels of 255 in one corner, viewed head-on down -z by a parallel camera
/// whose W x W image just covers the x-y face.
struct Probe {
  int64_t nx = 64, ny = 64, nz = 64;
  uint8_t value = 100;
  int spot = 0;
  int image = 64;
};

/// Kernel seconds (device events, best of `runs`) and samples of a probe.
void runProbe(DeviceContext& dev, const RenderSettings& base, const Probe& p, double& kernel_s, double& samples) {
  VolumeInfo v;
  v.dims = {p.nx, p.ny, p.nz};
  v.dtype = DType::U8;
  std::vector<std::byte> data(size_t(v.voxelCount()), std::byte(p.value));
  for (int z = 0; z < p.spot; ++z)
    for (int y = 0; y < p.spot; ++y)
      for (int x = 0; x < p.spot; ++x) data[size_t((z * p.ny + y) * p.nx + x)] = std::byte(255);
  const MemorySource src(std::move(data), v, 64, 2);
  RenderSettings s = base;
  s.width = s.height = p.image;
  s.cost = CostModel{};  // fixed: no recursion into calibration
  s.lod = 0;
  s.cull = true;
  s.ert = 1.0f;
  s.step = 0.5;
  s.device_mem = 0;
  s.host_mem = uint64_t(64) << 20;
  // Faint everywhere the value is (no ray terminates), so every sample in an
  // occupied cell classifies; value 0 alone is fully transparent.
  s.tf.points = {{0, 0, 0, 0, 0}, {1, 0.5, 0.5, 0.5, 1e-4}, {255, 1, 1, 1, 1e-3}};
  s.tf.unit_distance = 1.0;
  s.camera = CameraSpec{};
  const double cx = 0.5 * double(p.nx - 1), cy = 0.5 * double(p.ny - 1);
  s.camera.eye = glm::dvec3(cx, cy, double(p.nz) + 10.0);
  s.camera.center = glm::dvec3(cx, cy, 0.0);
  s.camera.up = glm::dvec3(0.0, 1.0, 0.0);
  s.camera.ortho_half_height = 0.5 * double(std::max(p.nx, p.ny) - 1);
  kernel_s = 1e300;
  for (int run = 0; run < 3; ++run) {
    RenderStats st;
    renderOpenCL(src, dev, s, &st);
    kernel_s = std::min(kernel_s, st.kernel_s);
    samples = double(st.samples);
  }
}

double uploadByteSeconds(DeviceContext& dev) {
  const size_t bytes = size_t(16) << 20;
  std::vector<std::byte> host(bytes, std::byte(1));
  cl::Buffer buf(dev.context(), CL_MEM_READ_ONLY, bytes);
  double best = 1e300;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    dev.queue().enqueueWriteBuffer(buf, CL_TRUE, 0, bytes, host.data());
    best = std::min(best, since(t0));
  }
  return best / double(bytes);
}

}  // namespace

CostModel measureComputeCosts(DeviceContext& dev, const RenderSettings& s) {
  CostModel c;
  c.block_s = dev.blockOverheadSeconds();
  // Thick and thin blocks over the same rays separate the per-sample from the
  // per-ray term; a block empty but for one corner cell gives the skip term.
  double t_thick = 0, n_thick = 0, t_thin = 0, n_thin = 0, t_skip = 0, n_skip = 0;
  runProbe(dev, s, Probe{64, 64, 64, 100, 0, 64}, t_thick, n_thick);
  runProbe(dev, s, Probe{64, 64, 4, 100, 0, 64}, t_thin, n_thin);
  runProbe(dev, s, Probe{64, 64, 64, 0, 2, 64}, t_skip, n_skip);
  const double rays = 64.0 * 64.0;
  c.sample_s = n_thick > n_thin ? std::max(0.0, (t_thick - t_thin) / (n_thick - n_thin)) : 0.0;
  c.ray_s = std::max(0.0, (t_thin - c.sample_s * n_thin) / rays);
  const double skipped = std::max(0.0, n_thick - n_skip);
  c.skip_s = skipped > 0 ? std::max(0.0, (t_skip - c.ray_s * rays - c.sample_s * n_skip) / skipped) : 0.0;
  c.upload_byte_s = uploadByteSeconds(dev);
  c.cache_byte_s = measureCacheByteSeconds();
  c.read_byte_s = c.cache_byte_s;  // until a store's disk is measured
  return c;
}

double measureCacheByteSeconds() {
  // A copy between two warm buffers stands for pread from the page cache
  // (the kernel's copy_to_user runs at memcpy speed; the syscall is amortised
  // over a brick).
  const size_t bytes = size_t(32) << 20;
  std::vector<std::byte> a(bytes, std::byte(1)), b(bytes, std::byte(2));
  double best = 1e300;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), bytes);
    best = std::min(best, since(t0));
  }
  volatile std::byte sink = b[bytes / 2];
  (void)sink;
  return best / double(bytes);
}

double measureDiskByteSeconds(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECT | O_CLOEXEC);
  if (fd < 0) return 0.0;
  const size_t chunk = size_t(4) << 20, total = size_t(64) << 20;
  void* buf = nullptr;
  if (::posix_memalign(&buf, 4096, chunk) != 0) {
    ::close(fd);
    return 0.0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  size_t got = 0;
  while (got < total) {
    const ssize_t n = ::pread(fd, buf, chunk, off_t(got));
    if (n <= 0) break;
    got += size_t(n);
    if (size_t(n) < chunk) break;
  }
  const double t = since(t0);
  std::free(buf);
  ::close(fd);
  // Too little to time (a tiny store): no figure.
  return got >= (size_t(1) << 20) ? t / double(got) : 0.0;
}

namespace {

/// The on-disk copy of a calibration: keyed by the device, the settings that
/// pick the kernel and the kernels' source, so a new clvr or driver measures
/// again. Empty when there is no cache root.
std::filesystem::path cachedModelPath(DeviceContext& dev, const RenderSettings& s, const std::string& key) {
  const std::filesystem::path root = cacheRoot();
  if (root.empty()) return {};
  std::string text = key;
  for (const char* k : {"raycast", "raycast_cpu", "composite"}) text += kernelSource(k);
  text += fmt("|", dev.device().getInfo<CL_DRIVER_VERSION>(), "|", int(s.kernel));
  return root / "costs" / (hashHex(XXH3_64bits(text.data(), text.size())) + ".json");
}

bool readCachedModel(const std::filesystem::path& path, CostModel& c) {
  if (path.empty()) return false;
  std::ifstream in(path);
  if (!in) return false;
  try {
    c = costModelFromJson(nlohmann::json::parse(in));
    return true;
  } catch (const std::exception&) {
    return false;  // a damaged cache entry: measure again
  }
}

void writeCachedModel(const std::filesystem::path& path, const CostModel& c) {
  if (path.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + fmt(".tmp", ::getpid());
  {
    std::ofstream out(tmp);
    out << costModelJson(c).dump();
  }
  std::filesystem::rename(tmp, path, ec);  // atomic: a reader sees all of it or none
  if (ec) std::filesystem::remove(tmp, ec);
}

}  // namespace

double sourceDiskByteSeconds(const BrickSource& src, double fallback) {
  const auto* store = dynamic_cast<const StoreSource*>(&src);
  if (!store) return fallback;
  static std::mutex mutex;
  static std::map<std::string, double> measured;  // by bricks.bin path
  const std::string path = (std::filesystem::path(store->path()) / kBricksFile).string();
  std::lock_guard<std::mutex> lock(mutex);
  auto it = measured.find(path);
  if (it == measured.end()) it = measured.emplace(path, measureDiskByteSeconds(path)).first;
  return it->second > 0.0 ? it->second : fallback;
}

CostModel deviceCostModel(DeviceContext& dev, const RenderSettings& s) {
  static std::mutex mutex;
  static std::map<std::string, CostModel> cache;
  const std::string key = fmt(dev.limits().name, "|", dev.limits().platform, "|", int(s.storage), "|", int(s.filter),
                              "|", int(s.classify), "|", int(s.kernel));
  std::lock_guard<std::mutex> lock(mutex);
  const auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const std::filesystem::path path = cachedModelPath(dev, s, key);
  CostModel c;
  if (!readCachedModel(path, c)) {
    c = measureComputeCosts(dev, s);
    writeCachedModel(path, c);
  }
  cache[key] = c;
  return c;
}

}  // namespace clvr
