// Frame rendering over the BSP, block by block, on one in-order queue: while
// the device casts block k, the host assembles block k+1 from the brick cache
// (the blocking upload of k+1 then waits for k).
#include "render/cl_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <list>
#include <memory>
#include <map>

#include "cache/block_assembly.h"
#include "cache/brick_cache.h"
#include "cache/page_residency.h"
#include "cl/cl_error.h"
#include "cl/residency.h"
#include "cl/shared_types.h"
#include "partition/alternatives.h"
#include "partition/empty_space.h"
#include "render/cost_calibration.h"
#include "render/macro_cells.h"
#include "render/preintegration.h"
#include "util/error.h"

namespace clvr {
namespace {

constexpr int kCounters = 1024;  // sample counters, spread to keep each far from 2^32

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

const char* voxelType(DType t) {
  switch (t) {
    case DType::U8: return "uchar";
    case DType::U16: return "ushort";
    case DType::I16: return "short";
    case DType::F32: return "float";
  }
  return "float";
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

double eventSeconds(const cl::Event& e) {
  return double(e.getProfilingInfo<CL_PROFILING_COMMAND_END>() - e.getProfilingInfo<CL_PROFILING_COMMAND_START>()) *
         1e-9;
}

size_t roundUp(size_t v, size_t m) { return (v + m - 1) / m * m; }

}  // namespace

uint64_t fixedDeviceBytes(const BrickSource& src, const RenderSettings& s) {
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  // frame + block image, table, sample counters, one contribution flag per
  // possible leaf (at most one per brick), the occlusion flag.
  const uint64_t table = s.classify == Classify::Preintegrated
                             ? uint64_t(s.preint_table_size) * uint64_t(s.preint_table_size)
                             : uint64_t(s.tf_table_size);
  return 2 * pixels * 16 + table * 16 + kCounters * 4 + uint64_t(src.brickCount()) * 4 + 4;
}

uint64_t macroCellCount(const Box3& core) {
  uint64_t n = 1;
  for (int a = 0; a < 3; ++a) n *= uint64_t((core.extent(a) + kMacroCell - 1) / kMacroCell);
  return n;
}

uint64_t minimumDeviceMemory(const BrickSource& src, const RenderSettings& s) {
  uint64_t largest = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    const BrickInfo& b = src.brick(i);
    largest = std::max(largest, b.bytes + macroCellCount(b.core));
  }
  return fixedDeviceBytes(src, s) + largest;
}

RenderPlan planRender(const BrickSource& src, DeviceContext& dev, const RenderSettings& s, const TfTable& table) {
  const DeviceLimits& lim = dev.limits();
  const VolumeInfo& v = src.info();
  RenderPlan plan;
  checkPartitionName(s.partition);
  plan.device_mem = s.device_mem ? s.device_mem : lim.global_mem / 2;
  switch (s.storage) {
    case StorageChoice::Auto: plan.storage = autoStorage(lim); break;
    case StorageChoice::Image:
      if (!lim.images) throw InputError(fmt("--storage image: device '", lim.name, "' has no image support"));
      plan.storage = Storage::Image;
      break;
    case StorageChoice::Buffer: plan.storage = Storage::Buffer; break;
  }
  plan.fixed_bytes = fixedDeviceBytes(src, s);
  const uint64_t minimum = minimumDeviceMemory(src, s);
  if (plan.device_mem < minimum)
    throw BudgetError(fmt("--device-mem ", plan.device_mem, " bytes is too small: a ", s.width, "x", s.height,
                          " frame needs ", plan.fixed_bytes, " bytes and the largest single brick with ghosts ",
                          minimum - plan.fixed_bytes, "; use at least ", minimum));
  const uint64_t block_budget = plan.device_mem - plan.fixed_bytes;

  const std::vector<uint8_t> empty =
      s.cull ? transparentBricks(src, table) : std::vector<uint8_t>(size_t(src.brickCount()), 0);

  PartitionLimits pl;
  pl.max_block_bytes = std::min(block_budget, lim.max_alloc);
  // The cost model: fixed by the caller, the block term alone (tests: the
  // view-independent model of blocks and bytes), or measured on the device
  // with the view's work per brick.
  const bool blocks_only = !s.cost && s.block_cost_s > 0.0;
  pl.cost = s.cost ? *s.cost : blocks_only ? CostModel{s.block_cost_s} : deviceCostModel(dev, s);
  std::unique_ptr<ViewWork> view;
  if (!blocks_only) {
    view = std::make_unique<ViewWork>(src, resolveCamera(s.camera, v, s.width, s.height), s.stepFor(v.spacing),
                                      brickOccupancy(src, empty), brickBytesOnDisk(src));
    pl.view = view.get();
  }
  plan.cost = pl.cost;
  Index3 axis_max;
  for (int a = 0; a < 3; ++a)
    axis_max[a] = plan.storage == Storage::Image ? int64_t(lim.image3d_max[a]) : (int64_t(1) << 31) - 1;
  pl.max_block_dims = axis_max;
  // Image slots take the per-axis maximum of the blocks' shapes. If that
  // shape passes the budget, cap every axis at the cube that fits and, if
  // still needed, ask for smaller blocks until it fits.
  const int64_t bpv = dtypeBytes(v.dtype);
  for (int attempt = 0;; ++attempt) {
    // Attempt 0 limits bytes only; 1 also caps every axis at the cube that
    // fits; 2 and later ask for blocks a quarter smaller each time.
    if (attempt >= 2) pl.max_block_bytes = pl.max_block_bytes / 4 * 3;
    if (attempt >= 1) {
      const int64_t cube = int64_t(std::cbrt(double(pl.max_block_bytes / uint64_t(bpv))) + 1e-9);
      for (int a = 0; a < 3; ++a) pl.max_block_dims[a] = std::min(axis_max[a], cube);
    }
    if (s.partition == "semi")
      plan.tree = buildBsp(src, pl, empty);  // throws once a single brick no longer fits
    else if (s.partition == "octree")
      plan.tree = buildOctree(src, pl, empty);
    else
      plan.tree = buildUniform(src, std::stoll(s.partition.substr(8)), empty);
    predictLeaves(plan.tree, src, pl);
    SlotShape shape;
    uint64_t cells = 1;
    for (const BspLeaf& leaf : plan.tree.leaves) {
      if (leaf.empty) continue;
      for (int a = 0; a < 3; ++a) shape.dims[a] = std::max(shape.dims[a], leaf.data.extent(a));
      shape.voxels = std::max(shape.voxels, uint64_t(leaf.data.count()));
      cells = std::max(cells, macroCellCount(leaf.core));
    }
    for (int a = 0; a < 3; ++a) shape.dims[a] = std::max<int64_t>(shape.dims[a], 1);
    shape.voxels = std::max<uint64_t>(shape.voxels, 1);
    const uint64_t bytes = slotBytes(plan.storage, v.dtype, shape);
    if (bytes + cells <= block_budget && bytes <= lim.max_alloc) {
      plan.slot = shape;
      plan.macro_bytes = cells;
      int rendered = 0;
      for (const BspLeaf& leaf : plan.tree.leaves) rendered += leaf.empty ? 0 : 1;
      plan.slots = int(std::max<uint64_t>(
          1, std::min<uint64_t>(uint64_t(std::max(rendered, 1)), (block_budget - cells) / bytes)));
      return plan;
    }
    if (s.partition.rfind("uniform:", 0) == 0)
      throw BudgetError(fmt("--partition ", s.partition, ": blocks of ", bytes, " bytes do not fit --device-mem ",
                            plan.device_mem));
  }
}

ImageRGBA renderOpenCL(const BrickSource& src, DeviceContext& dev, const RenderSettings& s, RenderStats* stats) {
  return renderOpenCL(std::vector<const BrickSource*>{&src}, dev, s, stats);
}

int chooseLevel(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& spacing,
                int levels, const RenderSettings& s) {
  if (s.lod >= 0) return std::min(s.lod, levels - 1);
  const double voxel = std::max({spacing.x, spacing.y, spacing.z});
  // World size of one pixel at the block's nearest point (perspective), or
  // everywhere (parallel projection).
  double pixel = 2.0 * cam.ortho_half_height / cam.height;
  if (!cam.ortho()) {
    const glm::dvec3 gap = glm::max(glm::max(lo - cam.eye, cam.eye - hi), glm::dvec3(0.0));
    pixel = glm::length(gap) * 2.0 * cam.tan_half_fov / cam.height;
  }
  int l = 0;
  while (l + 1 < levels && voxel * double(int64_t(2) << l) <= s.lod_pixels * pixel) ++l;
  return l;
}

ImageRGBA renderOpenCL(const std::vector<const BrickSource*>& levels, DeviceContext& dev, const RenderSettings& s,
                       RenderStats* stats) {
  CLVR_CHECK(!levels.empty());
  const BrickSource& src = *levels[0];
  const auto t_start = std::chrono::steady_clock::now();
  const VolumeInfo& v = src.info();
  const ResolvedCamera rc = resolveCamera(s.camera, v, s.width, s.height);
  const ClvrCamera cam = toDevice(rc, v);
  const double step = s.stepFor(v.spacing);
  const TfTable table = classificationTable(s, step);

  const auto t_plan = std::chrono::steady_clock::now();
  const RenderPlan plan = planRender(src, dev, s, table);
  const double partition_s = seconds(t_plan);

  DeviceMemoryLedger ledger(plan.device_mem);
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  const size_t leaves = plan.tree.leaves.size();
  LedgerBuffer frame(dev, ledger, CL_MEM_READ_WRITE, pixels * 16, "the frame");
  LedgerBuffer block_image(dev, ledger, CL_MEM_READ_WRITE, pixels * 16, "the block image");
  LedgerBuffer tf(dev, ledger, CL_MEM_READ_ONLY, table.entries.size() * 16, "the transfer-function table");
  LedgerBuffer counters(dev, ledger, CL_MEM_READ_WRITE, kCounters * 4, "the sample counters");
  LedgerBuffer contributed(dev, ledger, CL_MEM_READ_WRITE, uint64_t(src.brickCount()) * 4, "the contribution flags");
  LedgerBuffer visible(dev, ledger, CL_MEM_READ_WRITE, 4, "the occlusion flag");
  LedgerBuffer macro(dev, ledger, CL_MEM_READ_ONLY, plan.macro_bytes, "the macro-cell occupancy");
  cl::CommandQueue& q = dev.queue();
  q.enqueueFillBuffer(frame.get(), cl_float(0.0f), 0, pixels * 16);
  q.enqueueFillBuffer(counters.get(), cl_uint(0), 0, kCounters * 4);
  q.enqueueFillBuffer(contributed.get(), cl_uint(0), 0, leaves * 4);
  q.enqueueWriteBuffer(tf.get(), CL_FALSE, 0, table.entries.size() * 16, table.entries.data());

  ResidencyManager residency(dev, ledger, plan.storage, v.dtype, plan.slot, plan.slots);
  const bool linear = plan.storage == Storage::Image && s.filter == Filter::Hardware;
  const std::string defines = fmt("-DVOXEL_T=", voxelType(v.dtype),
                                  plan.storage == Storage::Image ? " -DSTORAGE_IMAGE" : " -DSTORAGE_BUFFER",
                                  linear ? " -DFILTER_LINEAR" : "",
                                  table.preintegrated ? " -DCLASSIFY_PREINTEGRATED" : "", " -DMACRO_SHIFT=", kMacroShift);
  cl::Kernel raycast(dev.program("raycast", defines), "raycast_block");
  cl::Kernel composite(dev.program("composite", ""), "composite_under");
  cl::Kernel occlusion(dev.program("composite", ""), "footprint_visible");

  // One brick cache per pyramid level in use, sharing --host-mem.
  std::vector<std::unique_ptr<BrickCache>> caches;
  const int nlevels = s.lod == 0 ? 1 : int(levels.size());
  for (int l = 0; l < nlevels; ++l) {
    const BrickSource& ls = *levels[size_t(l)];
    uint64_t largest_brick = 0;
    for (int64_t i = 0; i < ls.brickCount(); ++i) largest_brick = std::max(largest_brick, ls.brick(i).bytes);
    const uint64_t share = s.host_mem / uint64_t(nlevels);
    if (share < largest_brick)
      throw BudgetError(fmt("--host-mem ", s.host_mem, " bytes is too small: the largest brick with ghosts needs ",
                            largest_brick, " bytes", nlevels > 1 ? fmt(" in each of ", nlevels, " levels") : ""));
    caches.push_back(std::make_unique<BrickCache>(ls, share));
  }
  std::vector<std::byte> staging;
  // Macro-cell ranges do not depend on the transfer function: kept per block
  // for as long as the block is resident, turned into occupancy per frame.
  std::map<int, MacroRanges> ranges;
  std::list<std::vector<uint8_t>> occupancy;  // alive until the queue has read them

  const glm::dvec3 eye_voxel = (rc.eye - v.origin) / v.spacing;
  const glm::dvec3 dir_voxel = rc.forward / v.spacing;
  const std::vector<int> order = rc.ortho() ? plan.tree.frontToBackParallel(dir_voxel) : plan.tree.frontToBack(eye_voxel);

  const size_t local = dev.limits().max_work_group >= 64 ? 8 : 1;
  std::vector<cl::Event> kernel_events, composite_events;
  RenderStats st;
  st.blocks_total = int(leaves);
  for (const int id : order) {
    const BspLeaf& leaf = plan.tree.leaves[size_t(id)];
    st.block_sizes.push_back({leaf.data.extent(0), leaf.data.extent(1), leaf.data.extent(2)});
    if (leaf.empty) {
      st.blocks_culled["empty"]++;
      continue;
    }
    // The owned region in voxel coordinates; the upper-face blocks own the face.
    ClvrBlock blk{};
    float own_lo[3], own_hi[3];
    int closed[3];
    for (int a = 0; a < 3; ++a) {
      own_lo[a] = float(leaf.core.lo[a]);
      closed[a] = leaf.core.hi[a] == v.dims[a];
      own_hi[a] = float(closed[a] ? v.dims[a] - 1 : leaf.core.hi[a]);
    }
    const glm::dvec3 wlo = v.origin + glm::dvec3(own_lo[0], own_lo[1], own_lo[2]) * v.spacing;
    const glm::dvec3 whi = v.origin + glm::dvec3(own_hi[0], own_hi[1], own_hi[2]) * v.spacing;
    const Footprint fp = s.cull ? blockFootprint(rc, wlo, whi) : Footprint{0, 0, s.width, s.height};
    if (fp.w == 0) {
      st.blocks_culled["frustum"]++;
      continue;
    }
    const cl_int4 footprint{{fp.x0, fp.y0, fp.w, fp.h}};
    const cl::NDRange global(roundUp(size_t(fp.w), local), roundUp(size_t(fp.h), local));
    // Occlusion: blocks come front to back, so a footprint the frame already
    // covers at the termination opacity hides this block; decided before its
    // read. (1.0 is reached exactly by a saturating transfer function.)
    if (s.cull && st.blocks_rendered > 0) {
      q.enqueueFillBuffer(visible.get(), cl_uint(0), 0, 4);
      occlusion.setArg(0, footprint);
      occlusion.setArg(1, cl_int(s.width));
      occlusion.setArg(2, cl_float(s.ert));
      occlusion.setArg(3, frame.get());
      occlusion.setArg(4, visible.get());
      q.enqueueNDRangeKernel(occlusion, cl::NullRange, global, cl::NDRange(local, local));
      cl_uint any = 0;
      q.enqueueReadBuffer(visible.get(), CL_TRUE, 0, 4, &any);
      if (!any) {
        st.blocks_culled["occluded"]++;
        continue;
      }
    }
    // Level of detail: the coarsest level whose voxel projects to at most
    // --lod-pixels pixels; a level whose data would not fit the slot falls
    // back to a finer one. Level l's voxel coordinates are level 0's / 2^l
    // exactly (a power of two), so ownership stays exact across levels.
    int level = chooseLevel(rc, wlo, whi, v.spacing, nlevels, s);
    Box3 data, bases;
    for (;; --level) {
      const BrickSource& ls = *levels[size_t(level)];
      const float scale = float(int64_t(1) << level);
      for (int a = 0; a < 3; ++a) {
        bases.lo[a] = int64_t(std::floor(own_lo[a] / scale));
        bases.hi[a] = std::min(ls.info().dims[a], int64_t(std::floor(own_hi[a] / scale)) + 1);
      }
      data = growClamped(bases, ls.ghost(), ls.info().dims);
      bool fits = level == 0;
      if (plan.storage == Storage::Image)
        fits = fits || (data.extent(0) <= plan.slot.dims[0] && data.extent(1) <= plan.slot.dims[1] &&
                        data.extent(2) <= plan.slot.dims[2]);
      else
        fits = fits || uint64_t(data.count()) <= plan.slot.voxels;
      fits = fits && macroCellCount(bases) <= plan.macro_bytes;
      if (level == 0) data = leaf.data, bases = leaf.core, fits = true;
      if (fits) break;
    }
    const BrickSource& lsrc = *levels[size_t(level)];
    const VolumeInfo& lv = lsrc.info();
    const float scale = float(int64_t(1) << level);
    for (int a = 0; a < 3; ++a) {
      own_lo[a] /= scale;
      own_hi[a] /= scale;
    }
    st.blocks_by_lod[level]++;
    const Index3 dims{data.extent(0), data.extent(1), data.extent(2)};
    const int key = id * 32 + level;
    bool uploaded = false;
    cl::Memory* acquired = nullptr;
    BlockTiming timing;
    timing.leaf = id;
    timing.predicted_s = leaf.predicted_s;
    timing.rays = leaf.work.rays, timing.samples = leaf.work.samples, timing.skipped = leaf.work.skipped;
    timing.bytes = leaf.bytes;
    const double io_before = caches[size_t(level)]->ioSeconds(), upload_before = residency.uploadSeconds();
    try {
      acquired = &residency.acquire(key, dims, [&] {
        staging.resize(size_t(data.count()) * size_t(dtypeBytes(v.dtype)));
        if (level == 0)
          assembleBlockFromBricks(*caches[0], src, leaf.bricks, data, staging.data());
        else
          assembleBlock(*caches[size_t(level)], lsrc, data, staging.data());
        ranges[key] = macroRanges(staging.data(), data, bases, v.dtype);
        return staging.data();
      }, &uploaded);
    } catch (const CorruptDataError& e) {
      if (!s.skip_corrupt) throw;
      st.blocks_culled["corrupt"]++;
      st.warnings.push_back(fmt("skipped block ", id, ": ", e.what()));
      continue;
    }
    cl::Memory& mem = *acquired;
    timing.io_s = caches[size_t(level)]->ioSeconds() - io_before;
    timing.upload_s = residency.uploadSeconds() - upload_before;
    const MacroRanges& mr = ranges.at(key);
    occupancy.push_back(s.cull ? macroOccupancy(mr, table) : std::vector<uint8_t>(mr.lo.size(), 1));
    q.enqueueWriteBuffer(macro.get(), CL_FALSE, 0, occupancy.back().size(), occupancy.back().data());

    blk.own_lo = {own_lo[0], own_lo[1], own_lo[2], 0.0f};
    blk.own_hi = {own_hi[0], own_hi[1], own_hi[2], 0.0f};
    blk.own_closed = {closed[0], closed[1], closed[2], 0};
    blk.data_lo = {int(data.lo[0]), int(data.lo[1]), int(data.lo[2]), 0};
    blk.data_dims = {int(dims[0]), int(dims[1]), int(dims[2]), 0};
    blk.slot_dims = {int(plan.slot.dims[0]), int(plan.slot.dims[1]), int(plan.slot.dims[2]), 0};
    blk.footprint = {fp.x0, fp.y0, fp.w, fp.h};
    blk.macro_dims = {int(mr.cells[0]), int(mr.cells[1]), int(mr.cells[2]), kMacroCell};
    blk.step = float(step);
    blk.value_scale = plan.storage == Storage::Image ? imageValueScale(v.dtype) : 1.0f;
    blk.tf_lo = table.lo;
    blk.tf_scale = table.scale;
    blk.tf_size = table.size;
    blk.counter_mask = kCounters - 1;
    blk.ert = s.ert;
    blk.leaf = id;
    const ClvrCamera block_cam = level == 0 ? cam : toDevice(rc, lv);

    raycast.setArg(0, block_cam);
    raycast.setArg(1, blk);
    raycast.setArg(2, mem);
    raycast.setArg(3, tf.get());
    raycast.setArg(4, frame.get());
    raycast.setArg(5, macro.get());
    raycast.setArg(6, block_image.get());
    raycast.setArg(7, counters.get());
    raycast.setArg(8, contributed.get());
    kernel_events.emplace_back();
    q.enqueueNDRangeKernel(raycast, cl::NullRange, global, cl::NDRange(local, local), nullptr, &kernel_events.back());

    composite.setArg(0, footprint);
    composite.setArg(1, cl_int(s.width));
    composite.setArg(2, block_image.get());
    composite.setArg(3, frame.get());
    composite_events.emplace_back();
    q.enqueueNDRangeKernel(composite, cl::NullRange, global, cl::NDRange(local, local), nullptr,
                           &composite_events.back());
    st.blocks_rendered++;
    st.block_times.push_back(timing);
  }

  ImageRGBA img(s.width, s.height);
  q.enqueueReadBuffer(frame.get(), CL_TRUE, 0, pixels * 16, img.rgba.data());
  std::vector<cl_uint> counts(kCounters);
  q.enqueueReadBuffer(counters.get(), CL_TRUE, 0, kCounters * 4, counts.data());
  std::vector<cl_uint> contrib(leaves);
  q.enqueueReadBuffer(contributed.get(), CL_TRUE, 0, leaves * 4, contrib.data());
  for (size_t i = 0; i < leaves; ++i)
    if (contrib[i]) {
      st.blocks_contributing++;
      st.bytes_contributing += plan.tree.leaves[i].bytes;
    }

  if (stats) {
    for (const cl_uint c : counts) st.samples += c;
    for (size_t i = 0; i < kernel_events.size(); ++i) {
      BlockTiming& b = st.block_times[i];
      b.kernel_s = eventSeconds(kernel_events[i]);
      b.measured_s = b.kernel_s + eventSeconds(composite_events[i]) + b.io_s + b.upload_s;
      st.kernel_s += b.kernel_s;
      st.composite_s += eventSeconds(composite_events[i]);
      st.predicted_s += b.predicted_s;
    }
    const CostModel& c = plan.cost;
    st.cost_model = {{"block_s", c.block_s},         {"ray_s", c.ray_s},
                     {"sample_s", c.sample_s},       {"skip_s", c.skip_s},
                     {"read_byte_s", c.read_byte_s}, {"cache_byte_s", c.cache_byte_s},
                     {"upload_byte_s", c.upload_byte_s}};
    st.partition_s = partition_s;
    for (const auto& c : caches) {
      st.io_s += c->ioSeconds();
      st.bytes_read += c->bytesRead();
      st.host_mem_peak += c->peakBytes();
    }
    st.upload_s = residency.uploadSeconds();
    st.device_mem_peak = ledger.peak();
    st.device_mem_limit = ledger.limit();
    st.device = dev.limits().name;
    st.storage = storageName(plan.storage);
    st.slots = residency.slotCount();
    st.total_s = seconds(t_start);
    *stats = st;
  }
  return img;
}

}  // namespace clvr
