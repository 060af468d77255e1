// Frame rendering over the BSP, block by block, on one in-order queue: while
// the device casts block k, the host assembles block k+1 from the brick cache
// (the blocking upload of k+1 then waits for k).
#include "render/cl_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cache/block_assembly.h"
#include "cache/brick_cache.h"
#include "cl/cl_error.h"
#include "cl/residency.h"
#include "cl/shared_types.h"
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

Footprint blockFootprint(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi) {
  const int W = cam.width, H = cam.height;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  const double half_h = cam.ortho() ? cam.ortho_half_height : cam.tan_half_fov;
  const double half_w = half_h * cam.aspect();
  const double scale = std::max(glm::length(hi - lo), 1e-30);
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
    const glm::dvec3 v = p - cam.eye;
    double u = glm::dot(v, cam.right), w = glm::dot(v, cam.up);
    if (!cam.ortho()) {
      const double z = glm::dot(v, cam.forward);
      if (z <= 1e-6 * scale) return Footprint{0, 0, W, H};  // corner at or behind the eye
      u /= z;
      w /= z;
    }
    // Invert u = ((px+0.5)/W*2-1)*half_w and v = (1-(py+0.5)/H*2)*half_h.
    const double px = (u / half_w + 1.0) * 0.5 * W - 0.5;
    const double py = (1.0 - w / half_h) * 0.5 * H - 0.5;
    xmin = std::min(xmin, px);
    xmax = std::max(xmax, px);
    ymin = std::min(ymin, py);
    ymax = std::max(ymax, py);
  }
  const double x0 = std::max(0.0, std::floor(xmin) - 1.0), x1 = std::min(double(W - 1), std::ceil(xmax) + 1.0);
  const double y0 = std::max(0.0, std::floor(ymin) - 1.0), y1 = std::min(double(H - 1), std::ceil(ymax) + 1.0);
  if (x0 > x1 || y0 > y1) return Footprint{};
  return Footprint{int(x0), int(y0), int(x1 - x0) + 1, int(y1 - y0) + 1};
}

RenderPlan planRender(const BrickSource& src, DeviceContext& dev, const RenderSettings& s, const TfTable& table) {
  const DeviceLimits& lim = dev.limits();
  const VolumeInfo& v = src.info();
  RenderPlan plan;
  plan.device_mem = s.device_mem ? s.device_mem : lim.global_mem / 2;
  switch (s.storage) {
    case StorageChoice::Auto: plan.storage = autoStorage(lim); break;
    case StorageChoice::Image:
      if (!lim.images) throw InputError(fmt("--storage image: device '", lim.name, "' has no image support"));
      plan.storage = Storage::Image;
      break;
    case StorageChoice::Buffer: plan.storage = Storage::Buffer; break;
  }
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  plan.fixed_bytes = 2 * pixels * 16 + table.entries.size() * 16 + kCounters * 4;

  uint64_t smallest_block = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) smallest_block = std::max(smallest_block, src.brick(i).bytes);
  if (plan.device_mem < plan.fixed_bytes + smallest_block)
    throw BudgetError(fmt("--device-mem ", plan.device_mem, " bytes is too small: a ", s.width, "x", s.height,
                          " frame needs ", plan.fixed_bytes, " bytes and the largest single brick with ghosts ",
                          smallest_block, "; use at least ", plan.fixed_bytes + smallest_block));
  const uint64_t block_budget = plan.device_mem - plan.fixed_bytes;

  std::vector<uint8_t> empty(size_t(src.brickCount()), 0);
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    const BrickInfo& b = src.brick(i);
    empty[size_t(i)] = b.has_range && table.transparentOver(b.vmin, b.vmax);
  }

  PartitionLimits pl;
  pl.max_block_bytes = std::min(block_budget, lim.max_alloc);
  for (int a = 0; a < 3; ++a)
    pl.max_block_dims[a] = plan.storage == Storage::Image ? int64_t(lim.image3d_max[a]) : (int64_t(1) << 31) - 1;
  // Image slots take the per-axis maximum of the blocks' shapes. If that
  // shape passes the budget, cap every axis at the cube that fits and, if
  // still needed, ask for smaller blocks until it fits.
  const int64_t bpv = dtypeBytes(v.dtype);
  for (int attempt = 0;; ++attempt) {
    if (attempt > 0) {
      const int64_t cube = int64_t(std::cbrt(double(pl.max_block_bytes / uint64_t(bpv))) + 1e-9);
      for (int a = 0; a < 3; ++a) pl.max_block_dims[a] = std::min<int64_t>(int64_t(lim.image3d_max[a]), cube);
    }
    plan.tree = buildBsp(src, pl, empty);  // throws once a single brick no longer fits
    SlotShape shape;
    for (const BspLeaf& leaf : plan.tree.leaves) {
      if (leaf.empty) continue;
      for (int a = 0; a < 3; ++a) shape.dims[a] = std::max(shape.dims[a], leaf.data.extent(a));
      shape.voxels = std::max(shape.voxels, uint64_t(leaf.data.count()));
    }
    for (int a = 0; a < 3; ++a) shape.dims[a] = std::max<int64_t>(shape.dims[a], 1);
    shape.voxels = std::max<uint64_t>(shape.voxels, 1);
    const uint64_t bytes = slotBytes(plan.storage, v.dtype, shape);
    if (bytes <= block_budget && bytes <= lim.max_alloc) {
      plan.slot = shape;
      int rendered = 0;
      for (const BspLeaf& leaf : plan.tree.leaves) rendered += leaf.empty ? 0 : 1;
      plan.slots = int(std::max<uint64_t>(1, std::min<uint64_t>(uint64_t(std::max(rendered, 1)), block_budget / bytes)));
      return plan;
    }
    if (attempt > 0) pl.max_block_bytes = pl.max_block_bytes / 4 * 3;
  }
}

ImageRGBA renderOpenCL(const BrickSource& src, DeviceContext& dev, const RenderSettings& s, RenderStats* stats) {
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
  LedgerBuffer frame(dev, ledger, CL_MEM_READ_WRITE, pixels * 16, "the frame");
  LedgerBuffer block_image(dev, ledger, CL_MEM_READ_WRITE, pixels * 16, "the block image");
  LedgerBuffer tf(dev, ledger, CL_MEM_READ_ONLY, table.entries.size() * 16, "the transfer-function table");
  LedgerBuffer counters(dev, ledger, CL_MEM_READ_WRITE, kCounters * 4, "the sample counters");
  cl::CommandQueue& q = dev.queue();
  q.enqueueFillBuffer(frame.get(), cl_float(0.0f), 0, pixels * 16);
  q.enqueueFillBuffer(counters.get(), cl_uint(0), 0, kCounters * 4);
  q.enqueueWriteBuffer(tf.get(), CL_FALSE, 0, table.entries.size() * 16, table.entries.data());

  ResidencyManager residency(dev, ledger, plan.storage, v.dtype, plan.slot, plan.slots);
  const bool linear = plan.storage == Storage::Image && s.filter == Filter::Hardware;
  const std::string defines = fmt("-DVOXEL_T=", voxelType(v.dtype),
                                  plan.storage == Storage::Image ? " -DSTORAGE_IMAGE" : " -DSTORAGE_BUFFER",
                                  linear ? " -DFILTER_LINEAR" : "",
                                  table.preintegrated ? " -DCLASSIFY_PREINTEGRATED" : "");
  cl::Kernel raycast(dev.program("raycast", defines), "raycast_block");
  cl::Kernel composite(dev.program("composite", ""), "composite_under");

  uint64_t largest_brick = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) largest_brick = std::max(largest_brick, src.brick(i).bytes);
  if (s.host_mem < largest_brick)
    throw BudgetError(fmt("--host-mem ", s.host_mem, " bytes is too small: the largest brick with ghosts needs ",
                          largest_brick, " bytes"));
  BrickCache cache(src, s.host_mem);
  std::vector<std::byte> staging;

  const glm::dvec3 eye_voxel = (rc.eye - v.origin) / v.spacing;
  const glm::dvec3 dir_voxel = rc.forward / v.spacing;
  const std::vector<int> order = rc.ortho() ? plan.tree.frontToBackParallel(dir_voxel) : plan.tree.frontToBack(eye_voxel);

  const size_t local = dev.limits().max_work_group >= 64 ? 8 : 1;
  std::vector<cl::Event> kernel_events, composite_events;
  RenderStats st;
  st.blocks_total = int(plan.tree.leaves.size());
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
    const Footprint fp = blockFootprint(rc, wlo, whi);
    if (fp.w == 0) {
      st.blocks_culled["frustum"]++;
      continue;
    }
    const Index3 dims{leaf.data.extent(0), leaf.data.extent(1), leaf.data.extent(2)};
    bool uploaded = false;
    cl::Memory& mem = residency.acquire(id, dims, [&] {
      staging.resize(leaf.bytes);
      assembleBlock(cache, src, leaf.data, staging.data());
      return staging.data();
    }, &uploaded);

    blk.own_lo = {own_lo[0], own_lo[1], own_lo[2], 0.0f};
    blk.own_hi = {own_hi[0], own_hi[1], own_hi[2], 0.0f};
    blk.own_closed = {closed[0], closed[1], closed[2], 0};
    blk.data_lo = {int(leaf.data.lo[0]), int(leaf.data.lo[1]), int(leaf.data.lo[2]), 0};
    blk.data_dims = {int(dims[0]), int(dims[1]), int(dims[2]), 0};
    blk.slot_dims = {int(plan.slot.dims[0]), int(plan.slot.dims[1]), int(plan.slot.dims[2]), 0};
    blk.footprint = {fp.x0, fp.y0, fp.w, fp.h};
    blk.step = float(step);
    blk.value_scale = plan.storage == Storage::Image ? imageValueScale(v.dtype) : 1.0f;
    blk.tf_lo = table.lo;
    blk.tf_scale = table.scale;
    blk.tf_size = table.size;
    blk.counter_mask = kCounters - 1;
    blk.ert = s.ert;

    raycast.setArg(0, cam);
    raycast.setArg(1, blk);
    raycast.setArg(2, mem);
    raycast.setArg(3, tf.get());
    raycast.setArg(4, frame.get());
    raycast.setArg(5, block_image.get());
    raycast.setArg(6, counters.get());
    const cl::NDRange global(roundUp(size_t(fp.w), local), roundUp(size_t(fp.h), local));
    kernel_events.emplace_back();
    q.enqueueNDRangeKernel(raycast, cl::NullRange, global, cl::NDRange(local, local), nullptr, &kernel_events.back());

    composite.setArg(0, cl_int4{{fp.x0, fp.y0, fp.w, fp.h}});
    composite.setArg(1, cl_int(s.width));
    composite.setArg(2, block_image.get());
    composite.setArg(3, frame.get());
    composite_events.emplace_back();
    q.enqueueNDRangeKernel(composite, cl::NullRange, global, cl::NDRange(local, local), nullptr,
                           &composite_events.back());
    st.blocks_rendered++;
  }

  ImageRGBA img(s.width, s.height);
  q.enqueueReadBuffer(frame.get(), CL_TRUE, 0, pixels * 16, img.rgba.data());
  std::vector<cl_uint> counts(kCounters);
  q.enqueueReadBuffer(counters.get(), CL_TRUE, 0, kCounters * 4, counts.data());

  if (stats) {
    for (const cl_uint c : counts) st.samples += c;
    for (const auto& e : kernel_events) st.kernel_s += eventSeconds(e);
    for (const auto& e : composite_events) st.composite_s += eventSeconds(e);
    st.partition_s = partition_s;
    st.io_s = cache.ioSeconds();
    st.upload_s = residency.uploadSeconds();
    st.bytes_read = cache.bytesRead();
    st.host_mem_peak = cache.peakBytes();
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
