// Calibration renders and timed copies for the cost model.
#include "render/opencl/cost_calibration.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <xxhash.h>

#include "cl/kernel_sources.h"
#include "partition/cost_history.h"
#include "render/opencl/cl_renderer.h"
#include "store/manifest.h"
#include "util/cache_dir.h"
#include "store/memory_source.h"
#include "store/store_source.h"
#include "util/error.h"

namespace clvr {
namespace {

/// The least weight a frame gets in the running mean of refinements.
constexpr double kMinRefitWeight = 0.1;
/// What `used` predicts for the blocks' per-ray, per-sample and per-skip work.
double variableSeconds(const CostModel& used, const std::vector<BlockTiming>& blocks) {
  double work = 0.0;
  for (const BlockTiming& b : blocks)
    work += b.spread * (b.rays * used.ray_s + b.samples * used.sample_s + b.skipped * used.skip_s + b.hits * used.hit_s);
  return work;
}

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

/// What a probe measured: kernel seconds (device events) and frame seconds,
/// each the best of 3 runs, samples and the blocks rendered.
struct ProbeRun {
  double kernel_s = 1e300, total_s = 1e300, samples = 0;
  int blocks = 0;
};

/// Renders probe `p` in bricks of `brick` samples, partitioned by `partition`.
ProbeRun runProbe(DeviceContext& dev, const RenderSettings& base, const Probe& p, int64_t brick = 64,
                  const std::string& partition = "semi") {
  VolumeInfo v;
  v.dims = {p.nx, p.ny, p.nz};
  v.dtype = DType::U8;
  std::vector<std::byte> data(size_t(v.voxelCount()), std::byte(p.value));
  for (int z = 0; z < p.spot; ++z)
    for (int y = 0; y < p.spot; ++y)
      for (int x = 0; x < p.spot; ++x) data[size_t((z * p.ny + y) * p.nx + x)] = std::byte(255);
  const MemorySource src(std::move(data), v, brick, 2);
  RenderSettings s = base;
  s.partition = partition;
  s.width = s.height = p.image;
  s.cost = CostModel{};  // fixed: no recursion into calibration
  s.mode = RenderMode::Composite;
  s.shading = false;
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
  ProbeRun r;
  for (int run = 0; run < 3; ++run) {
    RenderStats st;
    renderOpenCL(src, dev, s, &st);
    r.kernel_s = std::min(r.kernel_s, st.kernel_s);
    r.total_s = std::min(r.total_s, st.total_s);
    r.samples = double(st.samples);
    r.blocks = st.blocks_rendered;
  }
  return r;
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
  const ProbeRun thick = runProbe(dev, s, Probe{64, 64, 64, 100, 0, 64});
  const ProbeRun thin = runProbe(dev, s, Probe{64, 64, 4, 100, 0, 64});
  const ProbeRun skip = runProbe(dev, s, Probe{64, 64, 64, 0, 2, 64});
  const double rays = 64.0 * 64.0;
  c.sample_s = thick.samples > thin.samples
                   ? std::max(0.0, (thick.kernel_s - thin.kernel_s) / (thick.samples - thin.samples))
                   : 0.0;
  c.ray_s = std::max(0.0, (thin.kernel_s - c.sample_s * thin.samples) / rays);
  const double skipped = std::max(0.0, thick.samples - skip.samples);
  c.skip_s = skipped > 0 ? std::max(0.0, (skip.kernel_s - c.ray_s * rays - c.sample_s * skip.samples) / skipped) : 0.0;
  // What one more block costs a frame, end to end: the thick probe as 64
  // blocks against one. Launches alone (block_s above) leave out the host's
  // share -- staging, assembly set-up, residency, arguments, the read-ahead's
  // hand-over -- which on a CPU device competes with the kernels for the
  // same cores; the extra rays and ghost bytes of 64 blocks are a few
  // microseconds a block and are left in.
  const ProbeRun many = runProbe(dev, s, Probe{64, 64, 64, 100, 0, 64}, 16, "uniform:16");
  const ProbeRun one = runProbe(dev, s, Probe{64, 64, 64, 100, 0, 64}, 16, "uniform:64");
  if (many.blocks > one.blocks)
    c.block_s = std::max(c.block_s, (many.total_s - one.total_s) / double(many.blocks - one.blocks));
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

/// A model as the process keeps it: the terms, the frames that refined
/// them, the probes' cast terms and the history of measured blocks.
struct CachedModel {
  CostModel model;
  int refits = 0;
  CostModel probe;
  std::vector<CastSample> history;
  std::vector<FrameSample> frames;
  std::filesystem::path path;  ///< its disk cache file (cachedModelPath), empty for none
  std::chrono::steady_clock::time_point written;  ///< when last written
  bool unwritten = false;      ///< refined since
};

bool readCachedModel(const std::filesystem::path& path, CachedModel& m) {
  if (path.empty()) return false;
  std::ifstream in(path);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    m.model = costModelFromJson(j);
    m.refits = j.value("refits", 0);
    // Models cached before the history kept no probes: their terms stand in.
    m.probe = j.contains("probe") ? costModelFromJson(j.at("probe")) : m.model;
    m.history = castHistoryFromJson(j.value("history", nlohmann::json::array()));
    m.frames = frameHistoryFromJson(j.value("frames", nlohmann::json::array()));
    return true;
  } catch (const std::exception&) {
    return false;  // a damaged cache entry: measure again
  }
}

void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& j) {
  if (path.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + fmt(".tmp", ::getpid());
  {
    std::ofstream out(tmp);
    out << j.dump();
  }
  std::filesystem::rename(tmp, path, ec);  // atomic: a reader sees all of it or none
  if (ec) std::filesystem::remove(tmp, ec);
}

void writeCachedModel(const std::filesystem::path& path, const CachedModel& m) {
  nlohmann::json j = costModelJson(m.model);
  j["refits"] = m.refits;  // frames whose measured blocks refined the probes' figures
  j["probe"] = costModelJson(m.probe);
  j["history"] = castHistoryJson(m.history);
  j["frames"] = frameHistoryJson(m.frames);
  writeJsonAtomically(path, j);
}

}  // namespace

namespace {

/// The models in use in this process, by device and configuration, with how
/// many frames have refined each; and the disk speed of each store read.
struct Models {
  std::mutex mutex;
  std::map<std::string, CachedModel> by_key;
  std::map<std::string, double> disk_by_store;  ///< read_byte_s by bricks.bin path
  ~Models() {  // what the last second of frames refined, at the process's exit
    for (const auto& [key, e] : by_key)
      if (e.unwritten) writeCachedModel(e.path, e);
  }
};
Models& models() {
  static Models m;
  return m;
}

std::string modelKey(DeviceContext& dev, const RenderSettings& s, const BrickSource* src) {
  // Each mode (and shading) keeps its own model: they start from the same
  // probes (composite, unshaded), and their frames refine them apart. So do
  // data in memory and data read from files: read-ahead threads that wait on
  // the disk leave the kernels other cores than threads that copy memory, so
  // the same block costs differently, and one model refined by both kinds of
  // frame fitted neither.
  const bool memory = dynamic_cast<const MemorySource*>(src) != nullptr;
  return fmt(dev.limits().name, "|", dev.limits().platform, "|", int(s.storage), "|", int(s.filter), "|",
             int(s.classify), "|", int(s.kernel), "|", int(s.mode), "|", int(s.shading), "|",
             memory ? "memory" : "file");
}

std::string bricksPath(const BrickSource& src) {
  const auto* store = dynamic_cast<const StoreSource*>(&src);
  return store ? (std::filesystem::path(store->path()) / kBricksFile).string() : std::string();
}

}  // namespace

namespace {

/// The filesystem holding `path` (st_dev), as the disk speed's key; empty
/// when it cannot be stat'ed.
std::string filesystemKey(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return std::to_string(uint64_t(st.st_dev));
}

std::filesystem::path diskCachePath(const std::string& fs) {
  const std::filesystem::path root = cacheRoot();
  return root.empty() || fs.empty() ? std::filesystem::path() : root / "costs" / ("disk-" + fs + ".json");
}

}  // namespace

double sourceDiskByteSeconds(const BrickSource& src, double fallback) {
  const std::string path = bricksPath(src);
  if (path.empty()) return fallback;
  Models& m = models();
  std::lock_guard<std::mutex> lock(m.mutex);
  auto it = m.disk_by_store.find(path);
  if (it == m.disk_by_store.end()) {
    // Disk speed belongs to the filesystem: measured once per filesystem
    // (64 MiB of O_DIRECT reads, seconds on a slow disk) and kept on disk.
    const std::string fs = filesystemKey(path);
    double v = 0.0;
    const std::filesystem::path cached = diskCachePath(fs);
    if (!cached.empty()) {
      std::ifstream in(cached);
      try {
        if (in) v = nlohmann::json::parse(in).at("read_byte_s").get<double>();
      } catch (const std::exception&) {
        v = 0.0;  // damaged: measure again
      }
    }
    if (!(v > 0.0)) {
      v = measureDiskByteSeconds(path);
      if (v > 0.0 && !cached.empty()) writeJsonAtomically(cached, nlohmann::json{{"read_byte_s", v}});
    }
    it = m.disk_by_store.emplace(path, v).first;
  }
  return it->second > 0.0 ? it->second : fallback;
}

CostModel deviceCostModel(DeviceContext& dev, const RenderSettings& s, const BrickSource* src) {
  Models& m = models();
  const std::string key = modelKey(dev, s, src);
  std::lock_guard<std::mutex> lock(m.mutex);
  const auto it = m.by_key.find(key);
  if (it != m.by_key.end()) return it->second.model;
  const std::filesystem::path path = cachedModelPath(dev, s, key);
  CachedModel e;
  if (!readCachedModel(path, e)) {
    e.model = e.probe = measureComputeCosts(dev, s);
    writeCachedModel(path, e);
  }
  e.path = path;
  m.by_key[key] = e;
  return e.model;
}

bool fitDiskTerms(const std::vector<BlockTiming>& blocks, double cache_byte_s, double& per_read, double& per_byte) {
  // y_i = a r_i + k b_i over the blocks read mostly from disk, least squares
  // weighted 1 / y_i^2 (relative error), a >= 0 and k > 0. Not the squared
  // log error of the cast and frame terms (cost_history.h): a cold block's
  // read is mostly where it queued among the read-ahead's other reads
  // (0.02-1.3 ms for 47-314 KB), not its own cost times noise: fitted to
  // the log error, one run's first dense frames put read_op_s at 1 ms and
  // the blocks' reads 2-7x high in the median (in relative error it swung
  // from 0 to 0.56 ms between runs).
  double Srr = 0, Srb = 0, Sbb = 0, Sry = 0, Sby = 0;
  int n = 0;
  for (const BlockTiming& b : blocks) {
    const double y = b.io_s - double(b.bytes_cached) * cache_byte_s;
    if (!(b.bytes_read > 0 && b.bytes_read >= b.bytes_cached && b.disk_reads > 0.0 && y > 0.0)) continue;
    const double w = 1.0 / (y * y), r = b.disk_reads, x = double(b.bytes_read);
    Srr += w * r * r, Srb += w * r * x, Sbb += w * x * x, Sry += w * r * y, Sby += w * x * y;
    ++n;
  }
  const double det = Srr * Sbb - Srb * Srb;
  if (n < 3 || !(det > 1e-9 * Srr * Sbb)) return false;
  double a = (Sry * Sbb - Sby * Srb) / det, k = (Sby * Srr - Sry * Srb) / det;
  if (a < 0.0) a = 0.0, k = Sby / Sbb;  // the bytes alone
  if (k <= 0.0) return false;
  per_read = a, per_byte = k;
  return std::isfinite(a) && std::isfinite(k);
}

CostModel refinedCostModel(const CostModel& current, const CostModel& used, const std::vector<BlockTiming>& blocks,
                           double weight, double* disk_fit) {
  // What the frame measured against what `used` predicted, per group of
  // terms: the reads; the uploads. (The cast terms are fitted to the history
  // of blocks: castSamples, fitCastTerms.)
  // The disk's terms are timed by the blocks read mostly from disk: a
  // block of one brick on disk among many in the page cache is its cached
  // bytes' copy, and whatever that took beyond the page-cache term, shared
  // over a small share of one read, had set read_op_s to 35 ms.
  // The two kinds of block are summed apart: a warm frame's one block of
  // two reads among 20 blocks from the page cache had put their copies'
  // excess over cache_byte_s (8 ms) on those two reads, 4 ms each, and
  // moved read_op_s from 7 us to 418 us for the next twenty cold frames.
  double disk_io = 0, disk_cached = 0, read = 0, disk_reads = 0;  // blocks read mostly from disk
  double cache_io = 0, cached = 0;                                // blocks read from the page cache alone
  double up = 0, up_bytes = 0;
  bool any_disk = false;
  for (const BlockTiming& b : blocks) {
    any_disk |= b.bytes_read > 0;
    if (b.io_s > 0 && b.bytes_read + b.bytes_cached > 0 && b.bytes_read >= b.bytes_cached) {
      disk_io += b.io_s;
      disk_cached += double(b.bytes_cached);
      read += double(b.bytes_read);
      disk_reads += b.disk_reads;
    } else if (b.io_s > 0 && b.bytes_read == 0 && b.bytes_cached > 0) {
      cache_io += b.io_s;
      cached += double(b.bytes_cached);
    }
    if (b.upload_s > 0 && b.bytes_uploaded > 0) up += b.upload_s, up_bytes += double(b.bytes_uploaded);
  }
  CostModel c = current;
  const auto blend = [&](double& term, double fit) {
    if (std::isfinite(fit) && fit > 0.0) term = (1.0 - weight) * term + weight * fit;
  };
  // Frames with under 0.1 ms of a kind of work are too short to time it.
  if (!any_disk && cached > 0.0 && cache_io > 1e-4) blend(c.cache_byte_s, cache_io / cached);
  // From disk, where the frame counted its reads: blocks of different reads
  // and bytes fit both terms (fitDiskTerms: what the disk does under this
  // pattern, not O_DIRECT's long reads); else the bandwidth stays what
  // O_DIRECT measured on the store's filesystem and what the frame took
  // beyond it is each read's latency. Reads not counted: all of it is the
  // disk's seconds per byte.
  const double from_disk =
      read > 0.0 && disk_io > 1e-4 ? std::max(0.0, disk_io - disk_cached * c.cache_byte_s) : 0.0;
  double fit = 0.0;
  if (from_disk > 0.0 && disk_reads >= 1.0) {
    double per_read = 0.0;
    if (!fitDiskTerms(blocks, c.cache_byte_s, per_read, fit)) {
      // Blocks of one shape cannot tell latency from bandwidth: what they
      // took beyond the bandwidth is latency per read up to kMaxReadLatencyS,
      // and the rest the bandwidth's. Eight cold blocks of 128 MB, one read
      // each, had put 0.84 s on every read, and priced every smaller block's
      // reads by it.
      // Reads that took less than the bandwidth alone (their bricks hinted
      // to the disk ahead, their waits hidden behind other blocks' work)
      // show no latency, and their speed is the bandwidth: Marschner-Lobb's
      // 8 cold cubes read at 0.45x the O_DIRECT figure, which no frame
      // moved, and their blocks' median error was 37-39%.
      const double excess = from_disk - read * used.read_byte_s;
      if (excess <= 0.0) {
        per_read = 0.0;
        fit = from_disk / read;
      } else {
        per_read = std::min(excess / disk_reads, kMaxReadLatencyS);
        const double rest = excess - per_read * disk_reads;
        fit = rest > 0.0 ? used.read_byte_s + rest / read : 0.0;
      }
    }
    // Bounded also where it came from (a cache written before the bound).
    c.read_op_s = std::min((1.0 - weight) * c.read_op_s + weight * per_read, kMaxReadLatencyS);
  } else if (from_disk > 0.0 && disk_reads == 0.0) {
    fit = from_disk / read;
  }
  if (disk_fit) *disk_fit = fit;
  if (up_bytes > 0.0 && up > 1e-4) blend(c.upload_byte_s, up / up_bytes);
  return c;
}

double refitWeight(int refits, const CostModel& used, const std::vector<BlockTiming>& blocks) {
  const double schedule = refits == 0 ? 1.0 : std::max(kMinRefitWeight, 1.0 / double(refits + 1));
  return schedule * frameWeight(variableSeconds(used, blocks));
}

FrameSample frameSample(const std::vector<BlockTiming>& blocks, double frame_s, const ReadAhead& read_ahead,
                        double weight) {
  // The frame as pipelinedSeconds sees it, from what the blocks measured.
  std::vector<double> reads, casts, staged;
  FrameSample f;
  for (const BlockTiming& b : blocks) {
    staged.push_back(double(b.bytes_uploaded));
    reads.push_back(b.io_s);
    casts.push_back(b.kernel_s + b.composite_s + b.upload_s + b.host_s);
    f.serial += reads.back() + casts.back();
  }
  f.possible = f.serial - pipelineEnd(reads, casts, read_ahead.threads, nullptr, &staged, double(read_ahead.staging));
  f.seconds = frame_s;
  f.weight = weight;
  return f;
}

std::vector<CastSample> castSamples(const std::vector<BlockTiming>& blocks, double weight) {
  // The work as the threads spread it (BlockWork::spread): the terms are
  // fitted as the seconds of work evenly shared.
  std::vector<CastSample> rows;
  for (const BlockTiming& b : blocks)
    rows.push_back({b.spread * b.rays, b.spread * b.samples, b.spread * b.skipped,
                    b.kernel_s + b.composite_s + b.host_s, weight, b.spread * b.hits});
  return rows;
}

void refineDeviceCostModel(DeviceContext& dev, const RenderSettings& s, const CostModel& used,
                           const std::vector<BlockTiming>& blocks, const BrickSource* src, double frame_s,
                           bool chosen, const ReadAhead& read_ahead) {
  Models& m = models();
  const std::string key = modelKey(dev, s, src);
  std::lock_guard<std::mutex> lock(m.mutex);
  const auto it = m.by_key.find(key);
  if (it == m.by_key.end()) return;
  CachedModel& e = it->second;
  if (chosen) {
    // The probes' figures are idealised (one block, nothing else running):
    // the first frame replaces them; later frames make a running mean
    // (weight 1/(n+1) for frame n), down to a floor that still follows a
    // change of load. A heavier weight let single noisy frames swing the
    // model by tens of percent, so the same scene was partitioned
    // differently from one render to the next.
    const double w = refitWeight(e.refits, used, blocks);
    double disk_fit = 0.0;
    e.model = refinedCostModel(e.model, used, blocks, w, &disk_fit);
    if (src && disk_fit > 0.0) {
      const auto d = m.disk_by_store.find(bricksPath(*src));
      if (d != m.disk_by_store.end()) d->second = d->second > 0.0 ? (1.0 - w) * d->second + w * disk_fit : disk_fit;
    }
    ++e.refits;
  }
  // Every partition's blocks and frames are measurements of what a block of
  // that work, and a frame of those blocks, cost on this device; pooled (the
  // blocks with the probes) they fit the cast and the frame terms.
  // Small frames weigh in proportion to their work (frameWeight).
  const double weight = frameWeight(variableSeconds(used, blocks));
  appendCastSamples(e.history, castSamples(blocks, weight));
  std::vector<CastSample> rows = probeCastSamples(e.probe);
  rows.insert(rows.end(), e.history.begin(), e.history.end());
  fitCastTerms(rows, e.model);
  if (frame_s > 0.0 && !blocks.empty()) {
    appendFrameSample(e.frames, frameSample(blocks, frame_s, read_ahead, weight));
    fitFrameTerms(e.frames, e.model);
  }
  // Written at most once a second (and at exit): each write serialises the
  // histories (40-150 KB) under the models' lock, which a turntable of tens
  // of frames a second would pay every frame.
  const auto now = std::chrono::steady_clock::now();
  if (now - e.written >= std::chrono::seconds(1)) {  // the first refinement of the process writes
    writeCachedModel(e.path, e);
    e.written = now, e.unwritten = false;
  } else {
    e.unwritten = true;
  }
}

}  // namespace clvr
