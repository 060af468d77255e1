// The frame as named stages over a renderer that lives across frames:
// plan (once, in the constructor), cull, fetch (on the read-ahead threads),
// upload, cast, composite, finish. One in-order queue carries every command;
// the host never waits for the device inside a frame except for the answer
// to an occlusion test, and that wait happens on a read-ahead thread.
#include "render/opencl/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>

#include "cache/block_assembly.h"
#include "cache/brick_cache.h"
#include "cl/residency.h"
#include "cl/shared_types.h"
#include "render/opencl/cost_calibration.h"
#include "render/opencl/macro_cells.h"
#include "render/opencl/projection_pass.h"
#include "render/scene/projection.h"
#include "render/scene/preintegration.h"
#include "render/opencl/prefetcher.h"
#include "render/scene/shading.h"
#include "util/error.h"

namespace clvr {
namespace {

constexpr int kCounters = kSampleCounters;

/// The counters buffer's words: the frame's kCounters, then each possible
/// leaf's own CLVR_LEAF_COUNTERS (at most one leaf per brick).
uint64_t counterWords(uint64_t leaves) { return uint64_t(kCounters) + leaves * CLVR_LEAF_COUNTERS; }

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double eventSeconds(const cl::Event& e) {
  return double(e.getProfilingInfo<CL_PROFILING_COMMAND_END>() - e.getProfilingInfo<CL_PROFILING_COMMAND_START>()) *
         1e-9;
}

/// read_imagef returns normalized values for integer images; this brings them
/// back to data units (CL_SNORM_INT16 maps -32768 to -1 as -32767 does).
float imageValueScale(DType t) {
  switch (t) {
    case DType::U8: return 255.0f;
    case DType::U16: return 65535.0f;
    case DType::I16: return 32767.0f;
    case DType::F32: return 1.0f;
  }
  return 1.0f;
}

bool overlaps(const Footprint& a, const Footprint& b) {
  return a.x0 < b.x0 + b.w && b.x0 < a.x0 + a.w && a.y0 < b.y0 + b.h && b.y0 < a.y0 + a.h;
}

/// A block of one frame as culling decided it.
struct BlockTask {
  int leaf = 0, level = 0, key = 0;  ///< key: the residency key, leaf and level
  Box3 data, bases;                  ///< stored box and trilinear bases, at `level`
  float own_lo[3], own_hi[3];        ///< owned region, voxel coordinates of `level`
  int closed[3];                     ///< whether the block owns its upper face per axis
  Footprint fp;
  bool fetch = false;  ///< not resident at its turn: read it
  float bound = 0.0f;  ///< projection modes: the block's value bound (projectionBound)
  int gate = -1;       ///< the task after which its occlusion test runs (-1: none)
};

/// A block's macro-cells: ranges from its data, and what the kernels read
/// per cell to skip it (macroCellBytes each): the occupancy under the table
/// (composite), under the iso value (iso), or the bounds of mip and minip
/// (projectionCellBounds). Empty where no cell is skipped (blk.macro_full).
struct BlockCells {
  MacroRanges ranges;
  std::vector<uint8_t> skip;
};

}  // namespace

struct Renderer::Impl {
  /// One frame's state between its stages.
  struct Frame {
    ResolvedCamera rc;
    ClvrCamera cam{};
    std::vector<BlockTask> tasks;
    std::vector<std::vector<size_t>> tests_after;  ///< per task: the tasks whose occlusion test follows it
    std::vector<cl_uint> visible;                  ///< host copies of the occlusion answers
    std::vector<cl::Event> kernels, composites, uploads;
    /// Per rendered block: the model's prediction and the indices of its
    /// kernel, composite and (if uploaded this frame, else -1) upload events.
    struct Timed {
      BlockTiming t;
      BlockWork work;  ///< what t.predicted_s priced (no bytes when resident)
      size_t kernel = 0, composite = 0;
      long upload = -1;
    };
    std::vector<Timed> timed;
    std::vector<BlockWork> work;  ///< per leaf, the model's work for this frame's view (RenderPlan::leaf_work)
    bool priced = false;          ///< `work` is this frame's: its blocks may refine the model
    int read_threads = 1;         ///< the read-ahead's threads (Impl::readThreads)
    RenderStats st;
    std::chrono::steady_clock::time_point start;
    std::vector<std::atomic<int64_t>> hinted_ns;  ///< per task: when its bricks were hinted, ns from start (-1: never)
    uint64_t read0 = 0, uploaded0 = 0;
    double io0 = 0.0;
  };

  std::vector<const BrickSource*> levels;
  DeviceContext& dev;
  RenderSettings s;
  const BrickSource& src;
  double step;
  TfTable table;
  RenderPlan plan;
  double plan_s = 0.0;
  int nlevels = 1;
  /// Iso mode with levels: per level l, the bricks that hold no hit when
  /// drawn from it (isoExcludedBricks), made at l's first use.
  std::vector<std::vector<uint8_t>> iso_excluded;
  DeviceMemoryLedger ledger;
  LedgerBuffer frame, block_image, tf, counters, contributed, visible, macro;
  std::unique_ptr<ResidencyManager> residency;
  cl::Kernel raycast, composite, occlusion, fill;
  std::unique_ptr<ProjectionPass> projection;  ///< the projection modes' kernels (null in other modes)
  std::vector<std::unique_ptr<BrickCache>> caches;
  std::unique_ptr<StagingPool> staging;
  std::vector<uint8_t> saturating;  ///< per leaf: may turn a ray opaque (ert) on its own
  std::map<int, std::shared_ptr<const BlockCells>> cells;  ///< per residency key, kept across frames
  bool first = true;
  /// What the first frame's stats warn of: a --lod past the source's levels
  /// (or auto with none).
  std::string lod_warning;
  double price_s = 0.0;       ///< what pricing the last priced frame's view took
  double last_frame_s = 0.0;  ///< the last frame's wall time

  Impl(std::vector<const BrickSource*> lv, DeviceContext& d, const RenderSettings& settings);
  void allocateDevice();
  void openCaches();
  void findSaturating();
  /// Whether `w` is the whole frame (a window within it, as render checks).
  bool wholeFrame(const FrameWindow& w) const;
  Frame beginFrame(const CameraSpec& camera, bool stats, const FrameWindow& window);
  void cull(Frame& f);
  bool placeBlock(const Frame& f, const BspLeaf& leaf, int id, BlockTask& t) const;
  void gateOcclusion(Frame& f);
  /// The bytes block t's data box takes when staged (in the read-ahead's arena).
  uint64_t stagedBytes(const BlockTask& t) const {
    return uint64_t(t.data.count()) * uint64_t(dtypeBytes(src.info().dtype));
  }
  /// The read-ahead frame f runs and the model prices: its threads, its arena.
  ReadAhead readAhead(const Frame& f) const { return {f.read_threads, staging->capacity()}; }
  /// The threads for frame f's blocks (readAheadThreads of their work).
  int readThreads(const Frame& f) const;
  /// The model's work for block t in frame f (its view's, else the plan's),
  /// without bytes unless it is `read` (a resident block reads nothing).
  BlockWork frameWork(const Frame& f, const BlockTask& t, bool read) const {
    BlockWork w = f.work.empty() ? plan.tree.leaves[size_t(t.leaf)].work : f.work[size_t(t.leaf)];
    if (!read) w.bytes_read = w.bytes_cached = w.bytes_uploaded = 0, w.disk_reads = 0.0;
    return w;
  }
  void fetchBlock(const BlockTask& t, std::byte* out, Staged& staged) const;
  /// Asks the source to start reading block t's bricks (BrickSource::willNeed).
  void hintBlock(const BlockTask& t) const;
  std::shared_ptr<const BlockCells> blockCells(const std::byte* data, const BlockTask& t) const;
  cl::Memory& uploadBlock(Frame& f, const BlockTask& t, Staged& b, cl::Event* done);
  /// Creates the ray-casting kernel (loading its program) and builds the
  /// cast kernels (warmUpCast) if this renderer has not yet; false if it had.
  bool prepareCast();
  /// Launch the kernels once each over an empty footprint, so that the
  /// device builds them now (see the constructor): the compositing kernels,
  /// and the cast's (ray caster or projection).
  void warmUpCompositing();
  void warmUpCast();
  /// Sets the ray caster's arguments for block `blk` in `voxels`, drawn
  /// from the level whose info is `level`.
  void setCastArgs(const ClvrCamera& cam, const ClvrBlock& blk, const cl::Memory& voxels, const VolumeInfo& level);
  /// The 2D work-groups' edge: 8 where the device takes groups of 64.
  size_t groupEdge() const { return dev.limits().max_work_group >= 64 ? 8 : 1; }
  bool cast_ready = false;
  void castBlock(Frame& f, const BlockTask& t, cl::Memory& mem, const BlockCells& bc);
  /// Records the cost model's prediction and the events of a block just cast.
  void timeBlock(Frame& f, const BlockTask& t, const Staged& b, bool uploaded) const;
  void compositeBlock(Frame& f, const BlockTask& t);
  void testOcclusion(Frame& f, size_t k, Prefetcher& pf);
  /// The frame's camera in the voxel coordinates of the level block `t` is drawn from.
  ClvrCamera blockCamera(const Frame& f, const BlockTask& t) const;
  ImageRGBA finishFrame(Frame& f, RenderStats* stats, const FrameWindow& window);
};

Renderer::Impl::Impl(std::vector<const BrickSource*> lv, DeviceContext& d, const RenderSettings& settings)
    : levels(std::move(lv)),
      dev(d),
      s(settings),
      src(*levels.at(0)),
      step(s.stepFor(src.info().spacing)),
      table(classificationTable(s, step)),
      ledger(0) {
  checkIsoStep(s, src.info().spacing);
  checkGhostsForGradient(s, s.lod == 0 ? std::vector<const BrickSource*>{&src} : levels);
  const auto t0 = std::chrono::steady_clock::now();
  nlevels = s.lod == 0 ? 1 : int(levels.size());
  if (s.lod >= int(levels.size()) || (s.lod < 0 && levels.size() == 1))
    lod_warning = fmt("--lod ", s.lod < 0 ? std::string("auto") : std::to_string(s.lod), ": ", src.describe(),
                      levels.size() == 1 ? std::string(" has no pyramid levels (clvr convert --levels makes them)")
                                         : fmt(" has pyramid levels 1 to ", levels.size() - 1),
                      "; blocks are drawn from level ", levels.size() - 1);
  plan = planRender(src, dev, s, table, coarsestLevel(s, nlevels));
  plan_s = seconds(t0);
  ledger = DeviceMemoryLedger(plan.device_mem);
  allocateDevice();
  openCaches();
  findSaturating();
  composite = cl::Kernel(dev.program("composite", ""), "composite_under");
  occlusion = cl::Kernel(dev.program("occlusion", ""), "footprint_visible");
  fill = cl::Kernel(dev.program("composite", ""), "fill_window");
  if (isProjection(s.mode)) {
    checkProjectionSettings(s);  // (the flag parser already has: this is for the C++ API)
    const bool linear = plan.storage == Storage::Image && s.filter == Filter::Hardware;
    const std::string defines = kernelDefines(plan.kernel, src.info().dtype, plan.storage, linear, false, kMacroShift);
    projection = std::make_unique<ProjectionPass>(dev, s.mode, plan.kernel, defines);
  }
  // PoCL builds a kernel's work-group function at its first launch with each
  // local size, on its device thread (0.6-1.1 s for the ray caster with an
  // empty kernel cache, 25 ms for the compositing kernels): a frame that
  // launched one first counted the build in its wall time, which the cost
  // model's frame terms learn from (one such frame fitted frame_s at 0.46 s,
  // and every later frame of that mode was predicted 0.4 s too long). Each
  // kernel is launched once over an empty footprint before a frame is timed.
  warmUpCompositing();
}

void Renderer::Impl::warmUpCompositing() {
  const size_t local = groupEdge();
  const cl_int4 none{{0, 0, 0, 0}};
  const cl::NDRange group = coveringRange(0, 0, local), shape(local, local);
  composite.setArg(0, none);
  composite.setArg(1, cl_int(s.width));
  composite.setArg(2, block_image.get());
  composite.setArg(3, frame.get());
  const cl_float4 origin{{0.0f, 0.0f, 0.0f, 0.0f}};
  occlusion.setArg(0, ClvrCamera{});
  occlusion.setArg(1, origin);
  occlusion.setArg(2, origin);
  occlusion.setArg(3, cl_float(1.0f));
  occlusion.setArg(4, none);
  occlusion.setArg(5, cl_float(1.0f));
  occlusion.setArg(6, frame.get());
  occlusion.setArg(7, visible.get());
  occlusion.setArg(8, cl_int(0));
  fill.setArg(0, none);
  fill.setArg(1, cl_int(s.width));
  fill.setArg(2, cl_float4{{0.0f, 0.0f, 0.0f, 0.0f}});
  fill.setArg(3, frame.get());
  cl::CommandQueue& q = dev.queue();
  for (cl::Kernel* k : {&composite, &occlusion, &fill}) q.enqueueNDRangeKernel(*k, cl::NullRange, group, shape);
  q.finish();
}

void Renderer::Impl::setCastArgs(const ClvrCamera& cam, const ClvrBlock& blk, const cl::Memory& voxels,
                                 const VolumeInfo& level) {
  raycast.setArg(0, cam);
  raycast.setArg(1, blk);
  raycast.setArg(2, voxels);
  raycast.setArg(3, tf.get());
  raycast.setArg(4, frame.get());
  raycast.setArg(5, macro.get());
  raycast.setArg(6, block_image.get());
  raycast.setArg(7, counters.get());
  raycast.setArg(8, contributed.get());
  raycast.setArg(9, shadeParams(s, level));
}

void Renderer::Impl::warmUpCast() {
  // Every work-item of an empty footprint returns before it reads a voxel.
  const ClvrCamera cam{};
  const ClvrBlock blk{};
  cl::Memory voxels = oneVoxelBlockMemory(dev, plan.storage, src.info().dtype);
  if (projection) {
    const float origin[3] = {0.0f, 0.0f, 0.0f};
    projection->cast(cam, blk, voxels, 0.0f, frame.get(), macro.get(), block_image.get(), counters.get(),
                     contributed.get(), nullptr);
    projection->merge(Footprint{}, s.width, block_image.get(), frame.get(), nullptr);
    projection->testNeeded(cam, origin, origin, float(step), Footprint{}, 0.0f, frame.get(), visible.get(), 0);
  } else {
    setCastArgs(cam, blk, voxels, src.info());
    const KernelLaunch launch = kernelLaunch(plan.kernel, 0, 0, groupEdge());
    dev.queue().enqueueNDRangeKernel(raycast, cl::NullRange, launch.global, launch.local);
  }
  dev.queue().finish();
}

void Renderer::Impl::allocateDevice() {
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  frame = LedgerBuffer(dev, ledger, CL_MEM_READ_WRITE, pixels * 16, "the frame");
  block_image = LedgerBuffer(dev, ledger, CL_MEM_READ_WRITE, pixels * 16, "the block image");
  tf = LedgerBuffer(dev, ledger, CL_MEM_READ_ONLY, table.entries.size() * 16, "the transfer-function table");
  counters = LedgerBuffer(dev, ledger, CL_MEM_READ_WRITE, counterWords(uint64_t(src.brickCount())) * 4,
                          "the sample counters");
  // Contribution flags and occlusion answers, one per possible leaf (at most
  // one per brick; fixedDeviceBytes counts both).
  contributed = LedgerBuffer(dev, ledger, CL_MEM_READ_WRITE, uint64_t(src.brickCount()) * 4, "the contribution flags");
  visible = LedgerBuffer(dev, ledger, CL_MEM_READ_WRITE, uint64_t(src.brickCount()) * 4, "the occlusion answers");
  macro = LedgerBuffer(dev, ledger, CL_MEM_READ_ONLY, plan.macro_bytes, "the macro-cells");
  // The table stays on the device for every frame (the settings hold).
  dev.queue().enqueueWriteBuffer(tf.get(), CL_TRUE, 0, table.entries.size() * 16, table.entries.data());
  residency = std::make_unique<ResidencyManager>(dev, ledger, plan.storage, src.info().dtype, plan.slot, plan.slots);
}

void Renderer::Impl::openCaches() {
  // --host-mem holds the staging arena (the read-ahead) and one brick
  // cache per pyramid level in use.
  const uint64_t each = std::max<uint64_t>(1, slotBytes(plan.storage, src.info().dtype, plan.slot));
  const uint64_t capacity = stagingBytes(s.host_mem, each);
  uint64_t largest = 0;
  for (int l = 0; l < nlevels; ++l)
    for (int64_t i = 0; i < levels[size_t(l)]->brickCount(); ++i)
      largest = std::max(largest, levels[size_t(l)]->brick(i).bytes);
  const uint64_t need = capacity + largest * uint64_t(nlevels);
  if (s.host_mem < need)
    throw BudgetError(fmt("--host-mem ", s.host_mem, " bytes is too small: staging room for the largest block (",
                          each, " bytes) and the largest brick with ghosts (", largest, " bytes",
                          nlevels > 1 ? fmt(" in each of ", nlevels, " levels") : "", ") need ", need));
  staging = std::make_unique<StagingPool>(size_t(capacity));
  const uint64_t share = (s.host_mem - capacity) / uint64_t(nlevels);
  for (int l = 0; l < nlevels; ++l) caches.push_back(std::make_unique<BrickCache>(*levels[size_t(l)], share));
}

void Renderer::Impl::findSaturating() {
  // A block can hide what lies behind it only if a ray through it can reach
  // the termination opacity: 1 - (1 - a_max)^n >= ert for its most opaque
  // table entry a_max and n samples along its diagonal (with a margin for the
  // float accumulation). Blocks behind wait for such a block's answer.
  const VolumeInfo& v = src.info();
  saturating.assign(plan.tree.leaves.size(), 0);
  for (size_t i = 0; i < plan.tree.leaves.size(); ++i) {
    const BspLeaf& leaf = plan.tree.leaves[i];
    if (leaf.empty) continue;
    float vlo = INFINITY, vhi = -INFINITY;
    bool ranged = true;
    for (int64_t z = leaf.bricks.lo[2]; z < leaf.bricks.hi[2]; ++z)
      for (int64_t y = leaf.bricks.lo[1]; y < leaf.bricks.hi[1]; ++y)
        for (int64_t x = leaf.bricks.lo[0]; x < leaf.bricks.hi[0]; ++x) {
          const BrickInfo& b = src.brick(src.brickIndex({x, y, z}));
          ranged = ranged && b.has_range;
          vlo = std::min(vlo, b.vmin);
          vhi = std::max(vhi, b.vmax);
        }
    // An isosurface hit is opaque: any block may hide what lies behind it.
    if (!ranged || table.preintegrated || !(vlo <= vhi) || s.mode == RenderMode::Iso) {
      saturating[i] = 1;
      continue;
    }
    const double last = double(table.size - 1);
    const int i0 = int(std::clamp(std::floor((double(vlo) - table.lo) * table.scale), 0.0, last));
    const int i1 = int(std::clamp(std::ceil((double(vhi) - table.lo) * table.scale), 0.0, last));
    double a_max = 0.0;
    for (int e = i0; e <= i1; ++e) a_max = std::max(a_max, double(table.entries[size_t(e)].w));
    const glm::dvec3 ext(leaf.data.extent(0), leaf.data.extent(1), leaf.data.extent(2));
    const double n = glm::length(ext * v.spacing) / step + 2.0;
    const double transmitted = std::pow(1.0 - std::min(a_max, 1.0), n);
    saturating[i] = transmitted < 1e-4 || 1.0 - transmitted >= double(s.terminationOpacity()) - 1e-4;
  }
}

bool Renderer::Impl::wholeFrame(const FrameWindow& w) const { return w.w == s.width && w.h == s.height; }

Renderer::Impl::Frame Renderer::Impl::beginFrame(const CameraSpec& camera, bool stats, const FrameWindow& window) {
  Frame f;
  f.start = std::chrono::steady_clock::now();
  if (first && !lod_warning.empty()) f.st.warnings.push_back(lod_warning);
  const VolumeInfo& v = src.info();
  f.rc = resolveCamera(camera, v, s.width, s.height);
  f.cam = toDevice(f.rc, v);
  // Pricing the frame's own view is O(bricks) (~0.5 us a brick here, where
  // a GPU may cast a brick in a few): a later frame does it while that
  // costs under 5% of a frame, or when its stats are asked for. A frame not
  // priced so keeps the first view's figures and refines nothing.
  if (plan.leaf_work && (first || stats || price_s <= 0.05 * last_frame_s)) {
    const auto t0 = std::chrono::steady_clock::now();
    f.work = plan.leaf_work(f.rc);
    f.priced = true;
    price_s = seconds(t0);
  }
  for (const auto& c : caches) f.read0 += c->bytesRead(), f.io0 += c->ioSeconds();
  f.uploaded0 = residency->bytesUploaded();
  cl::CommandQueue& q = dev.queue();
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  const size_t leaves = plan.tree.leaves.size();
  if (wholeFrame(window)) {
    if (projection)
      projection->clear(frame.get(), pixels);
    else
      q.enqueueFillBuffer(frame.get(), cl_float(0.0f), 0, pixels * 16);
  } else if (window.w > 0 && window.h > 0) {
    // Only the window is read back, and every block's footprint lies in it.
    fill.setArg(0, cl_int4{{window.x0, window.y0, window.w, window.h}});
    fill.setArg(1, cl_int(s.width));
    fill.setArg(2, projection ? projection->emptyPixel() : cl_float4{{0.0f, 0.0f, 0.0f, 0.0f}});
    fill.setArg(3, frame.get());
    q.enqueueNDRangeKernel(fill, cl::NullRange, coveringRange(size_t(window.w), size_t(window.h), groupEdge()),
                           cl::NDRange(groupEdge(), groupEdge()));
  }
  q.enqueueFillBuffer(counters.get(), cl_uint(0), 0, counterWords(leaves) * 4);
  q.enqueueFillBuffer(contributed.get(), cl_uint(0), 0, leaves * 4);
  q.enqueueFillBuffer(visible.get(), cl_uint(0), 0, leaves * 4);
  f.st.blocks_total = int(leaves);
  return f;
}

void Renderer::Impl::cull(Frame& f) {
  const VolumeInfo& v = src.info();
  for (const int id : castOrder(plan.tree, f.rc, v)) {
    const BspLeaf& leaf = plan.tree.leaves[size_t(id)];
    f.st.block_sizes.push_back({leaf.data.extent(0), leaf.data.extent(1), leaf.data.extent(2)});
    BlockTask t;
    if (leaf.empty) {
      f.st.blocks_culled[s.mode == RenderMode::Iso ? "iso_range" : "empty"]++;
    } else if (!placeBlock(f, leaf, id, t)) {
      f.st.blocks_culled["frustum"]++;
    } else {
      f.tasks.push_back(t);
    }
  }
  if (s.mode == RenderMode::Iso && s.cull && nlevels > 1) {
    // The bricks the partition culled allow for the coarsest level a block
    // may be drawn from; a block drawn from a finer one is culled unread
    // when that level's rule excludes every brick of it (under --lod auto,
    // where the coarsest level reaches past most bricks, this is most of
    // iso mode's culling).
    // (At the coarsest level itself it culls nothing more: a leaf whose
    // bricks the partition all culled is empty.)
    const int coarsest = coarsestLevel(s, nlevels);
    iso_excluded.resize(size_t(nlevels));
    const auto excluded = [&](const BlockTask& t) {
      if (t.level >= coarsest) return false;
      std::vector<uint8_t>& flags = iso_excluded[size_t(t.level)];
      if (flags.empty()) flags = isoExcludedBricks(src, s.iso, t.level);
      const Box3& b = plan.tree.leaves[size_t(t.leaf)].bricks;
      for (int64_t z = b.lo[2]; z < b.hi[2]; ++z)
        for (int64_t y = b.lo[1]; y < b.hi[1]; ++y)
          for (int64_t x = b.lo[0]; x < b.hi[0]; ++x)
            if (!flags[size_t(src.brickIndex({x, y, z}))]) return false;
      return true;
    };
    const auto n = std::count_if(f.tasks.begin(), f.tasks.end(), excluded);
    if (n) f.st.blocks_culled["iso_range"] += int(n);
    f.tasks.erase(std::remove_if(f.tasks.begin(), f.tasks.end(), excluded), f.tasks.end());
  }
  if (projection) {
    // Projections merge in any order: mip casts the blocks by descending
    // bound (minip ascending), so the frame settles early and the value test
    // culls later blocks before they are read (front to back among equals).
    for (BlockTask& t : f.tasks)
      t.bound = s.cull ? projectionBound(s.mode, *levels[size_t(t.level)], t.bases) : projectionNoBound(s.mode);
    // A block whose bricks are all NaN takes no sample: never read.
    const auto all_nan = [](const BlockTask& t) { return std::isnan(t.bound); };
    f.st.blocks_culled["nan"] += int(std::count_if(f.tasks.begin(), f.tasks.end(), all_nan));
    f.tasks.erase(std::remove_if(f.tasks.begin(), f.tasks.end(), all_nan), f.tasks.end());
    if (!f.st.blocks_culled["nan"]) f.st.blocks_culled.erase("nan");
    if (s.cull && projection->culls())
      std::stable_sort(f.tasks.begin(), f.tasks.end(),
                       [&](const BlockTask& a, const BlockTask& b) { return projection->before(a.bound, b.bound); });
  }
  // Which blocks will be resident at their turn: those need no read.
  std::vector<int> keys;
  for (const BlockTask& t : f.tasks) keys.push_back(t.key);
  const std::vector<bool> hit = residency->residentAtUse(keys);
  for (size_t i = 0; i < f.tasks.size(); ++i) f.tasks[i].fetch = !hit[i];
  gateOcclusion(f);
}

bool Renderer::Impl::placeBlock(const Frame& f, const BspLeaf& leaf, int id, BlockTask& t) const {
  const VolumeInfo& v = src.info();
  // The owned region in voxel coordinates; the upper-face blocks own the face.
  for (int a = 0; a < 3; ++a) {
    t.own_lo[a] = float(leaf.core.lo[a]);
    t.closed[a] = leaf.core.hi[a] == v.dims[a];
    t.own_hi[a] = float(t.closed[a] ? v.dims[a] - 1 : leaf.core.hi[a]);
  }
  const glm::dvec3 wlo = v.origin + glm::dvec3(t.own_lo[0], t.own_lo[1], t.own_lo[2]) * v.spacing;
  const glm::dvec3 whi = v.origin + glm::dvec3(t.own_hi[0], t.own_hi[1], t.own_hi[2]) * v.spacing;
  t.fp = s.cull ? blockFootprint(f.rc, wlo, whi) : Footprint{0, 0, s.width, s.height};
  if (t.fp.w == 0) return false;
  // Level of detail: the coarsest level whose voxel projects to at most
  // --lod-pixels pixels; a level whose data would not fit the slot falls
  // back to a finer one. Level l's voxel coordinates are level 0's / 2^l
  // exactly (a power of two), so ownership stays exact across levels.
  int level = chooseLevel(f.rc, wlo, whi, v.spacing, nlevels, s);
  for (;; --level) {
    const BrickSource& ls = *levels[size_t(level)];
    const float scale = float(int64_t(1) << level);
    for (int a = 0; a < 3; ++a) {
      t.bases.lo[a] = int64_t(std::floor(t.own_lo[a] / scale));
      t.bases.hi[a] = std::min(ls.info().dims[a], int64_t(std::floor(t.own_hi[a] / scale)) + 1);
    }
    t.data = growClamped(t.bases, ls.ghost(), ls.info().dims);
    bool fits = plan.storage == Storage::Image
                    ? t.data.extent(0) <= plan.slot.dims[0] && t.data.extent(1) <= plan.slot.dims[1] &&
                          t.data.extent(2) <= plan.slot.dims[2]
                    : uint64_t(t.data.count()) <= plan.slot.voxels;
    fits = fits && macroCellCount(t.bases) * uint64_t(macroCellBytes(s.mode, v.dtype)) <= plan.macro_bytes;
    if (level == 0) t.data = leaf.data, t.bases = leaf.core, fits = true;
    if (fits) break;
  }
  const float scale = float(int64_t(1) << level);
  for (int a = 0; a < 3; ++a) {
    t.own_lo[a] /= scale;
    t.own_hi[a] /= scale;
  }
  t.leaf = id;
  t.level = level;
  t.key = id * 32 + level;
  return true;
}

void Renderer::Impl::gateOcclusion(Frame& f) {
  // Occlusion is decided before a block is read, but without stopping the
  // queue: a block that must be read waits (on a read-ahead thread) for the
  // device's answer after the last block in front of it that overlaps its
  // footprint and can saturate rays; blocks nothing in front can hide are
  // read ahead at once. A resident block is not tested: casting it costs one
  // launch whose rays all return at once when it is hidden. In composite
  // and iso mode, neither is a block the cost model expects rays to reach
  // (at least kHiddenReach of the light, or of the rays, arrives at one of
  // its bricks): waiting serialises its read behind the blocks in front,
  // and a large block's read then leaves the device idle, for a test that
  // would only say "visible".
  const size_t n = f.tasks.size();
  f.tests_after.assign(n, {});
  f.visible.assign(n, 0);
  if (!s.cull || (projection && !projection->culls())) return;
  for (size_t k = 0; k < n; ++k) {
    BlockTask& t = f.tasks[k];
    if (!t.fetch) continue;
    // Rays are expected to reach it (by this frame's view where the model has one).
    const bool expected_visible =
        !projection && (s.mode == RenderMode::Composite || s.mode == RenderMode::Iso) &&
        (f.work.empty() ? plan.tree.leaves[size_t(t.leaf)].reach >= kHiddenReach : !f.work[size_t(t.leaf)].gated);
    // A projection's test waits for every earlier block that can raise
    // (lower) the frame over the footprint: the last one that overlaps it.
    for (size_t j = k; j-- > 0;) {
      if ((projection || saturating[size_t(f.tasks[j].leaf)]) && overlaps(f.tasks[j].fp, t.fp)) {
        if (expected_visible) {
          f.st.blocks_ungated++;
          break;
        }
        t.gate = int(j);
        f.tests_after[j].push_back(k);
        break;
      }
    }
  }
}

std::shared_ptr<const BlockCells> Renderer::Impl::blockCells(const std::byte* data, const BlockTask& t) const {
  // The one place macro-cells are made: ranges from the block's data, and
  // what skips them under the settings (which hold for the renderer's life).
  auto bc = std::make_shared<BlockCells>();
  bc->ranges = blockMacroRanges(*levels[size_t(t.level)], data, t.data, t.bases);
  if (!s.cull) return bc;
  if (projection) {
    bc->skip = projectionCellBounds(bc->ranges, s.mode, src.info().dtype);
  } else {
    bc->skip = s.mode == RenderMode::Iso ? isoOccupancy(bc->ranges, s.iso) : macroOccupancy(bc->ranges, table);
    if (std::all_of(bc->skip.begin(), bc->skip.end(), [](uint8_t c) { return c != 0; })) bc->skip.clear();
  }
  return bc;
}

void Renderer::Impl::fetchBlock(const BlockTask& t, std::byte* out, Staged& staged) const {
  CLVR_CHECK(stagedBytes(t) <= staging->capacity());
  const auto t0 = std::chrono::steady_clock::now();
  staged.bricks_filled +=
      t.level == 0 ? assembleBlockFromBricks(*caches[0], src, plan.tree.leaves[size_t(t.leaf)].bricks, t.data, out)
                   : assembleBlock(*caches[size_t(t.level)], *levels[size_t(t.level)], t.data, out);
  const auto t1 = std::chrono::steady_clock::now();
  staged.cells = blockCells(out, t);
  staged.assemble_s += std::chrono::duration<double>(t1 - t0).count();
  staged.assembled_from = t0, staged.assembled_to = t1;
  staged.cells_s += seconds(t1);
}

void Renderer::Impl::hintBlock(const BlockTask& t) const {
  if (t.level == 0) src.willNeed(plan.tree.leaves[size_t(t.leaf)].bricks);
}

cl::Memory& Renderer::Impl::uploadBlock(Frame& f, const BlockTask& t, Staged& b, cl::Event* done) {
  if (cl::Memory* m = residency->find(t.key)) return *m;  // resident (a read ahead that was not needed)
  std::vector<std::byte> now;
  if (!b.data) {  // predicted resident but evicted after all: read it here
    now.resize(size_t(stagedBytes(t)));
    hintBlock(t);
    fetchBlock(t, now.data(), b);
    b.data = now.data();
  }
  const Index3 dims{t.data.extent(0), t.data.extent(1), t.data.extent(2)};
  cl::Memory& m = residency->upload(t.key, dims, b.data, done);
  cells[t.key] = std::static_pointer_cast<const BlockCells>(b.cells);
  f.uploads.push_back(*done);
  if (!now.empty()) done->wait();
  return m;
}

int Renderer::Impl::readThreads(const Frame& f) const {
  // The blocks this frame casts, priced as timeBlock prices them.
  std::vector<BlockWork> works;
  for (const BlockTask& t : f.tasks) works.push_back(frameWork(f, t, t.fetch));
  return readAheadThreads(dev.limits().is_cpu, plan.cost, works);
}

void Renderer::Impl::timeBlock(Frame& f, const BlockTask& t, const Staged& b, bool uploaded) const {
  // The model's prediction for this frame: a block already resident reads
  // and uploads nothing.
  const BspLeaf& leaf = plan.tree.leaves[size_t(t.leaf)];
  const BlockWork w = frameWork(f, t, uploaded);
  Frame::Timed timed;
  timed.t.leaf = t.leaf;
  timed.t.predicted_s = predictSeconds(plan.cost, w);
  timed.t.rays = w.rays, timed.t.samples = w.samples, timed.t.skipped = w.skipped, timed.t.hits = w.hits;
  timed.t.spread = w.spread;
  timed.t.bytes_read = w.bytes_read, timed.t.bytes_cached = w.bytes_cached, timed.t.bytes_uploaded = w.bytes_uploaded;
  timed.t.disk_reads = w.disk_reads;
  timed.work = w;
  timed.t.bytes = leaf.bytes;
  timed.t.io_s = uploaded ? b.assemble_s : 0.0;
  if (uploaded) {
    timed.t.read_from_s = std::chrono::duration<double>(b.assembled_from - f.start).count();
    timed.t.read_to_s = std::chrono::duration<double>(b.assembled_to - f.start).count();
    const size_t k = size_t(&t - f.tasks.data());
    const int64_t hinted = k < f.hinted_ns.size() ? f.hinted_ns[k].load() : -1;
    timed.t.hinted_at_s = hinted >= 0 ? 1e-9 * double(hinted) : timed.t.read_from_s;
  }
  timed.kernel = f.kernels.size() - 1;
  timed.composite = f.composites.size() - 1;
  timed.upload = uploaded ? long(f.uploads.size()) - 1 : -1;
  f.timed.push_back(timed);
}

bool Renderer::Impl::prepareCast() {
  if (cast_ready) return false;
  if (!projection) {
    const bool linear = plan.storage == Storage::Image && s.filter == Filter::Hardware;
    const std::string defines =
        kernelDefines(plan.kernel, src.info().dtype, plan.storage, linear, table.preintegrated, kMacroShift) +
        shadingDefines(s);
    raycast = cl::Kernel(dev.program(kernelProgram(plan.kernel), defines), "raycast_block");
  }
  warmUpCast();
  cast_ready = true;
  return true;
}

void Renderer::Impl::castBlock(Frame& f, const BlockTask& t, cl::Memory& mem, const BlockCells& bc) {
  const VolumeInfo& v = src.info();
  cl::CommandQueue& q = dev.queue();
  if (!bc.skip.empty()) q.enqueueWriteBuffer(macro.get(), CL_FALSE, 0, bc.skip.size(), bc.skip.data());
  ClvrBlock blk{};
  blk.own_lo = {t.own_lo[0], t.own_lo[1], t.own_lo[2], 0.0f};
  blk.own_hi = {t.own_hi[0], t.own_hi[1], t.own_hi[2], 0.0f};
  blk.own_closed = {t.closed[0], t.closed[1], t.closed[2], 0};
  blk.data_lo = {int(t.data.lo[0]), int(t.data.lo[1]), int(t.data.lo[2]), 0};
  blk.data_dims = {int(t.data.extent(0)), int(t.data.extent(1)), int(t.data.extent(2)), 0};
  blk.slot_dims = {int(plan.slot.dims[0]), int(plan.slot.dims[1]), int(plan.slot.dims[2]), 0};
  blk.footprint = {t.fp.x0, t.fp.y0, t.fp.w, t.fp.h};
  blk.macro_dims = {int(bc.ranges.cells[0]), int(bc.ranges.cells[1]), int(bc.ranges.cells[2]), kMacroCell};
  blk.step = float(step);
  blk.value_scale = plan.storage == Storage::Image ? imageValueScale(v.dtype) : 1.0f;
  blk.tf_lo = table.lo;
  blk.tf_scale = table.scale;
  blk.tf_size = table.size;
  blk.counter_mask = kCounters - 1;
  blk.counter_base = kCounters + t.leaf * CLVR_LEAF_COUNTERS;
  blk.ert = s.terminationOpacity();
  blk.leaf = t.leaf;
  blk.macro_full = bc.skip.empty();
  const ClvrCamera block_cam = blockCamera(f, t);
  if (projection) {
    f.kernels.emplace_back();
    projection->cast(block_cam, blk, mem, t.bound, frame.get(), macro.get(), block_image.get(), counters.get(),
                     contributed.get(), &f.kernels.back());
    return;
  }
  setCastArgs(block_cam, blk, mem, levels[size_t(t.level)]->info());
  const KernelLaunch launch = kernelLaunch(plan.kernel, t.fp.w, t.fp.h, groupEdge());
  f.kernels.emplace_back();
  q.enqueueNDRangeKernel(raycast, cl::NullRange, launch.global, launch.local, nullptr, &f.kernels.back());
}

void Renderer::Impl::compositeBlock(Frame& f, const BlockTask& t) {
  if (projection) {
    f.composites.emplace_back();
    projection->merge(t.fp, s.width, block_image.get(), frame.get(), &f.composites.back());
    return;
  }
  const size_t local = groupEdge();
  composite.setArg(0, cl_int4{{t.fp.x0, t.fp.y0, t.fp.w, t.fp.h}});
  composite.setArg(1, cl_int(s.width));
  composite.setArg(2, block_image.get());
  composite.setArg(3, frame.get());
  f.composites.emplace_back();
  dev.queue().enqueueNDRangeKernel(composite, cl::NullRange,
                                   coveringRange(size_t(t.fp.w), size_t(t.fp.h), local),
                                   cl::NDRange(local, local), nullptr, &f.composites.back());
}

ClvrCamera Renderer::Impl::blockCamera(const Frame& f, const BlockTask& t) const {
  return t.level == 0 ? f.cam : toDevice(f.rc, levels[size_t(t.level)]->info());
}

void Renderer::Impl::testOcclusion(Frame& f, size_t k, Prefetcher& pf) {
  // Blocks come front to back, so a footprint the frame already covers at
  // the termination opacity hides block k. (1.0 is reached exactly by a
  // saturating transfer function.) The answer is read without blocking.
  const BlockTask& t = f.tasks[k];
  cl::CommandQueue& q = dev.queue();
  const ClvrCamera block_cam = blockCamera(f, t);
  if (projection) {
    // The projection's value test: is any pixel whose ray meets the block
    // not yet settled against the block's bound?
    projection->testNeeded(block_cam, t.own_lo, t.own_hi, float(step), t.fp, t.bound, frame.get(), visible.get(),
                           int(k));
  } else {
    // Only the pixels whose rays reach the block's box can reveal it.
    const size_t local = groupEdge();
    occlusion.setArg(0, block_cam);
    occlusion.setArg(1, cl_float4{{t.own_lo[0], t.own_lo[1], t.own_lo[2], 0.0f}});
    occlusion.setArg(2, cl_float4{{t.own_hi[0], t.own_hi[1], t.own_hi[2], 0.0f}});
    occlusion.setArg(3, cl_float(step));
    occlusion.setArg(4, cl_int4{{t.fp.x0, t.fp.y0, t.fp.w, t.fp.h}});
    occlusion.setArg(5, cl_float(s.terminationOpacity()));
    occlusion.setArg(6, frame.get());
    occlusion.setArg(7, visible.get());
    occlusion.setArg(8, cl_int(k));
    q.enqueueNDRangeKernel(occlusion, cl::NullRange,
                           coveringRange(size_t(t.fp.w), size_t(t.fp.h), local),
                           cl::NDRange(local, local));
  }
  cl::Event answer;
  q.enqueueReadBuffer(visible.get(), CL_FALSE, k * 4, 4, &f.visible[k], nullptr, &answer);
  pf.openGate(k, answer, &f.visible[k]);
}

ImageRGBA Renderer::Impl::finishFrame(Frame& f, RenderStats* stats, const FrameWindow& window) {
  cl::CommandQueue& q = dev.queue();
  const size_t leaves = plan.tree.leaves.size();
  ImageRGBA img(window.w, window.h);
  // Under MPI (a region) the frame stays accumulators (v, n): rank 0 resolves
  // them after compositing (mpi/mpi_render.cpp).
  if (projection && !s.region)
    projection->resolve(frame.get(), uint64_t(s.width) * uint64_t(s.height), tf.get(), table);
  if (wholeFrame(window)) {
    q.enqueueReadBuffer(frame.get(), CL_TRUE, 0, uint64_t(s.width) * uint64_t(s.height) * 16, img.rgba.data());
  } else if (window.w > 0 && window.h > 0) {
    const size_t pixel = 16;
    q.enqueueReadBufferRect(frame.get(), CL_TRUE, {size_t(window.x0) * pixel, size_t(window.y0), 0}, {0, 0, 0},
                            {size_t(window.w) * pixel, size_t(window.h), 1}, size_t(s.width) * pixel, 0,
                            size_t(window.w) * pixel, 0, img.rgba.data());
  }
  std::vector<cl_uint> counts(kCounters), leaf_counts(leaves * CLVR_LEAF_COUNTERS), contrib(leaves);
  q.enqueueReadBuffer(counters.get(), CL_TRUE, 0, counts.size() * 4, counts.data());
  q.enqueueReadBuffer(counters.get(), CL_TRUE, counts.size() * 4, leaf_counts.size() * 4, leaf_counts.data());
  q.enqueueReadBuffer(contributed.get(), CL_TRUE, 0, leaves * 4, contrib.data());
  RenderStats& st = f.st;
  for (size_t i = 0; i < leaves; ++i)
    if (contrib[i]) {
      st.blocks_contributing++;
      st.bytes_contributing += plan.tree.leaves[i].bytes;
    }
  // Every frame's measured blocks refine the device's cost model (a few
  // profiling queries per block), so later plans are chosen by what blocks
  // really cost here, not by the calibration probes alone.
  for (auto& b : f.timed) {
    b.t.kernel_s = eventSeconds(f.kernels[b.kernel]);
    b.t.composite_s = eventSeconds(f.composites[b.composite]);
    b.t.upload_s = b.upload >= 0 ? eventSeconds(f.uploads[size_t(b.upload)]) : 0.0;
    b.t.measured_s = b.t.kernel_s + b.t.composite_s + b.t.io_s + b.t.upload_s + b.t.host_s;
    b.t.samples_taken = 0;
    for (int c = 0; c < CLVR_LEAF_COUNTERS; ++c)
      b.t.samples_taken += leaf_counts[size_t(b.t.leaf) * CLVR_LEAF_COUNTERS + size_t(c)];
    st.predicted_s += b.t.predicted_s;
    st.block_times.push_back(b.t);
  }
  std::vector<BlockWork> works;
  for (const auto& b : f.timed) works.push_back(b.work);
  st.frame_predicted_s = pipelinedSeconds(plan.cost, works, readAhead(f));
  st.read_threads = f.read_threads;
  // A partition forced for comparison (--partition octree, uniform:E) adds
  // its blocks and its frame to the histories the cast and frame terms are
  // fitted to, but moves no byte term: those running means would tune the
  // model for the next render's choice by the partition rendered last (out
  // of core, semi after uniform 128^3 blocks was planned with their
  // per-block figures and chose 3 blocks one run, 42 the next). A frame
  // whose view was not priced would feed the histories stale work.
  if (!s.cost && !(s.block_cost_s > 0.0) && f.priced)
    refineDeviceCostModel(dev, s, plan.cost, st.block_times, &src, seconds(f.start) - f.st.setup_s,
                          s.partition == "semi", readAhead(f));
  if (stats) {
    for (const cl_uint c : counts) st.samples += c;
    st.cost_model = costModelJson(plan.cost);
    for (const auto& e : f.kernels) st.kernel_s += eventSeconds(e);
    for (const auto& e : f.composites) st.composite_s += eventSeconds(e);
    for (const auto& e : f.uploads) st.upload_s += eventSeconds(e);
    for (const auto& c : caches) {
      st.io_s += c->ioSeconds();
      st.bytes_read += c->bytesRead();
      st.host_mem_peak += c->peakBytes();
    }
    st.io_s -= f.io0;
    st.bytes_read -= f.read0;
    st.host_mem_peak += staging->allocatedBytes();
    st.bytes_uploaded = residency->bytesUploaded() - f.uploaded0;
    st.partition_s = first ? plan_s : 0.0;
    st.device_mem_peak = ledger.peak();
    st.device_mem_limit = ledger.limit();
    st.device = dev.limits().name;
    st.storage = storageName(plan.storage);
    st.kernel = kernelVariantName(plan.kernel);
    st.slots = residency->slotCount();
    st.total_s = seconds(f.start) + st.partition_s;
    *stats = st;
  }
  first = false;
  last_frame_s = seconds(f.start);
  return img;
}

Renderer::Renderer(std::vector<const BrickSource*> levels, DeviceContext& dev, const RenderSettings& settings)
    : impl_(std::make_unique<Impl>(std::move(levels), dev, settings)) {}

Renderer::~Renderer() {
  try {
    impl_->dev.queue().finish();  // nothing on the queue may outlive the buffers
  } catch (...) {
  }
}

const RenderPlan& Renderer::plan() const { return impl_->plan; }

ImageRGBA Renderer::render(const CameraSpec& camera, RenderStats* stats) {
  return render(camera, stats, FrameWindow{0, 0, impl_->s.width, impl_->s.height});
}

ImageRGBA Renderer::render(const CameraSpec& camera, RenderStats* stats, const FrameWindow& window) {
  Impl& r = *impl_;
  CLVR_CHECK(window.x0 >= 0 && window.y0 >= 0 && window.w >= 0 && window.h >= 0 &&
             window.x0 + window.w <= r.s.width && window.y0 + window.h <= r.s.height);
  Impl::Frame f = r.beginFrame(camera, stats != nullptr, window);
  r.cull(f);
  f.read_threads = r.readThreads(f);
  Prefetcher::Plan pp;
  pp.count = f.tasks.size();
  pp.fetch = [&f](size_t i) { return f.tasks[i].fetch; };
  pp.gated = [&f](size_t i) { return f.tasks[i].gate >= 0; };
  pp.bytes = [&r, &f](size_t i) { return r.stagedBytes(f.tasks[i]); };
  // Each block's bricks are hinted to the source once, before its read; the
  // next block's too when it will surely be read (no occlusion test to wait
  // for), so they reach the page cache while this one is assembled.
  // When each block was hinted (ns from the frame's start; -1: not yet),
  // for its stats: a read hinted early finds part of its bricks in the page cache.
  f.hinted_ns = std::vector<std::atomic<int64_t>>(f.tasks.size());
  for (std::atomic<int64_t>& h : f.hinted_ns) h.store(-1);
  const auto hintOnce = [&r, &f](size_t k) {
    int64_t none = -1;
    const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - f.start);
    if (f.hinted_ns[k].compare_exchange_strong(none, int64_t(now.count()))) r.hintBlock(f.tasks[k]);
  };
  pp.work = [&r, &f, &hintOnce](size_t i, std::byte* out, Staged& staged) {
    hintOnce(i);
    if (i + 1 < f.tasks.size() && f.tasks[i + 1].fetch && f.tasks[i + 1].gate < 0) hintOnce(i + 1);
    r.fetchBlock(f.tasks[i], out, staged);
  };
  Prefetcher pf(std::move(pp), *r.staging, f.read_threads);
  cl::CommandQueue& q = r.dev.queue();
  for (size_t i = 0; i < f.tasks.size(); ++i) {
    if (r.s.progress) r.s.progress(i, f.tasks.size());
    const BlockTask& t = f.tasks[i];
    const auto wait = std::chrono::steady_clock::now();
    Staged& b = pf.take(i);
    f.st.fetch_wait_s += seconds(wait);
    f.st.assemble_s += b.assemble_s;
    f.st.cells_s += b.cells_s;
    f.st.bricks_filled += b.bricks_filled;
    cl::Event upload;
    if (b.occluded) {
      f.st.blocks_culled[r.projection ? r.projection->culledReason() : "occluded"]++;
    } else {
      try {
        if (b.error) std::rethrow_exception(b.error);
        const size_t uploads_before = f.uploads.size();
        // The program is loaded (from the binary cache, or built: 10-25 ms)
        // once per renderer, at its first block: outside the block's time,
        // which refines the cost model by what every block costs. Counted
        // in, it made each CLI render (one frame a process) price its first
        // block at 20x and moved the model's per-sample terms up by half.
        const auto setup0 = std::chrono::steady_clock::now();
        if (r.prepareCast()) f.st.setup_s += seconds(setup0);
        const auto host0 = std::chrono::steady_clock::now();
        cl::Memory& mem = r.uploadBlock(f, t, b, &upload);
        r.castBlock(f, t, mem, *r.cells.at(t.key));
        r.compositeBlock(f, t);
        r.timeBlock(f, t, b, f.uploads.size() > uploads_before);
        f.timed.back().t.host_s = seconds(host0);
        f.st.blocks_by_lod[t.level]++;
        f.st.blocks_rendered++;
      } catch (const CorruptDataError& e) {
        if (!r.s.skip_corrupt) throw;
        f.st.blocks_culled["corrupt"]++;
        f.st.warnings.push_back(fmt("skipped block ", t.leaf, ": ", e.what()));
      }
    }
    pf.release(i, upload);
    for (const size_t k : f.tests_after[i]) r.testOcclusion(f, k, pf);
    q.flush();  // let the device start on what is queued while the host goes on
  }
  ImageRGBA img = r.finishFrame(f, stats, window);
  if (r.s.progress) r.s.progress(f.tasks.size(), f.tasks.size());
  return img;
}

}  // namespace clvr
