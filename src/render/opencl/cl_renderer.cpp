// Planning a render (partition and slot pool for the device and budgets),
// footprints and level choice; one frame through a Renderer.
#include "render/opencl/cl_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <memory>

#include "cache/page_residency.h"
#include "cl/cl_error.h"
#include "cl/shared_types.h"
#include "cl/residency.h"
#include "partition/alternatives.h"
#include "partition/empty_space.h"
#include "render/opencl/cost_calibration.h"
#include "render/opencl/macro_cells.h"
#include "render/opencl/renderer.h"
#include "render/scene/projection.h"
#include "render/scene/shading.h"
#include "util/error.h"

namespace clvr {
uint64_t fixedDeviceBytes(const BrickSource& src, const RenderSettings& s) {
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  // frame + block image, table, sample counters, one contribution flag, one
  // occlusion answer and CLVR_LEAF_COUNTERS sample counters per possible
  // leaf (at most one per brick).
  const uint64_t table = s.classify == Classify::Preintegrated
                             ? uint64_t(s.preint_table_size) * uint64_t(s.preint_table_size)
                             : uint64_t(s.tf_table_size);
  return 2 * pixels * 16 + table * 16 + kSampleCounters * 4 + uint64_t(src.brickCount()) * (8 + CLVR_LEAF_COUNTERS * 4);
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
    largest = std::max(largest, b.bytes + kBufferSlotPadding +
                                     macroCellCount(b.core) * uint64_t(macroCellBytes(s.mode, src.info().dtype)));
  }
  return fixedDeviceBytes(src, s) + largest;
}

BrickCulling cullBricks(const BrickSource& src, const RenderSettings& s, const TfTable& table, int coarsest_level) {
  BrickCulling c;
  // Bricks culled unread: those the transfer function makes transparent, or
  // in iso mode those whose range excludes the iso value (a transparent
  // table says nothing about an isosurface), with the ranges of the bricks
  // round each that a coarser level's tent filter reaches into it. The
  // projection modes count every sample, transparent or not: no brick is
  // empty by the transfer function there.
  c.empty.assign(size_t(src.brickCount()), 0);
  if (s.cull && s.mode == RenderMode::Iso)
    c.empty = isoExcludedBricks(src, s.iso, coarsest_level);
  else if (s.cull && !isProjection(s.mode))
    c.empty = transparentBricks(src, table);
  // Projections may take any sample (which cells a ray skips depends on
  // the extremes it meets); iso rays take the cells that may hold the
  // value; without culling every sample is taken.
  c.occupied = isProjection(s.mode) || !s.cull ? std::vector<float>(size_t(src.brickCount()), 1.0f)
               : s.mode == RenderMode::Iso   ? brickIsoOccupancy(src, c.empty, s.iso)
                                             : brickOccupancy(src, c.empty, table);
  // A brick whose every macro-cell the transfer function makes transparent
  // takes no sample: the kernel skips those cells by the same ranges and
  // rule (macroOccupancy), so it is culled unread like a transparent one.
  // Its range may still meet the table's opaque values: it spans the
  // brick's ghosts, and the two low ghost layers (and the second high one)
  // are corners of no sample it owns, so empty bricks beside an object
  // failed the range test (on Colin27, 1 cold block in 8 took no sample).
  // Not under pre-integration, whose segments span the values between two
  // cells, nor where a coarser level's tent filter mixes the cells'
  // neighbours in.
  if (s.cull && s.mode == RenderMode::Composite && !table.preintegrated && coarsest_level == 0)
    for (size_t i = 0; i < c.empty.size(); ++i)
      if (c.occupied[i] == 0.0f) c.empty[i] = 1;
  return c;
}

int coarsestLevel(const RenderSettings& s, int levels) {
  return s.lod == 0 ? 0 : s.lod > 0 ? std::min(s.lod, levels - 1) : levels - 1;
}

RenderPlan planRender(const BrickSource& src, DeviceContext& dev, const RenderSettings& s, const TfTable& table,
                      int coarsest_level) {
  const DeviceLimits& lim = dev.limits();
  const VolumeInfo& v = src.info();
  RenderPlan plan;
  checkPartitionName(s.partition);
  plan.device_mem = s.device_mem ? s.device_mem : lim.global_mem / 2;
  plan.kernel = chooseKernel(s.kernel, lim, s.storage == StorageChoice::Image);
  switch (s.storage) {
    case StorageChoice::Auto: plan.storage = plan.kernel == KernelVariant::Cpu ? Storage::Buffer : autoStorage(lim); break;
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

  const BrickCulling culling = cullBricks(src, s, table, coarsest_level);
  const std::vector<uint8_t>& empty = culling.empty;

  PartitionLimits pl;
  if (s.region) {
    if (s.partition != "semi")
      throw InputError(fmt("--partition ", s.partition, ": under MPI only 'semi' (the ranks' regions cut its BSP)"));
    pl.region = &*s.region;
  }
  // A block is staged in host memory on its way to the device, next to a
  // brick cache of at least one brick: at level 0 alone blocks stay within
  // --host-mem less the largest brick (or one brick); the read-ahead
  // double-buffers blocks up to half of --host-mem and assembles larger ones
  // one at a time. With pyramid levels in use every level keeps a brick
  // cache, so blocks stay within a quarter.
  uint64_t largest_brick = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) largest_brick = std::max(largest_brick, src.brick(i).bytes);
  const uint64_t staging_room = s.lod != 0                          ? std::max(s.host_mem / 4, largest_brick)
                                : s.host_mem > 2 * largest_brick ? s.host_mem - largest_brick
                                                                   : largest_brick;
  pl.max_block_bytes = std::min({block_budget, lim.max_alloc, staging_room,
                                 maxBlockVoxels(plan.kernel) * uint64_t(dtypeBytes(v.dtype))});
  // The cost model: fixed by the caller, the block term alone (tests: the
  // view-independent model of blocks and bytes), or measured on the device
  // with the view's work per brick.
  const bool blocks_only = !s.cost && s.block_cost_s > 0.0;
  pl.cost = s.cost ? *s.cost : blocks_only ? CostModel{s.block_cost_s} : deviceCostModel(dev, s, &src);
  std::unique_ptr<ViewWork> view;
  // What a view's work is estimated from, kept for later frames' cameras.
  std::vector<float> occupied;
  Attenuation att;
  const bool attenuated = s.mode == RenderMode::Composite || s.mode == RenderMode::Iso;
  if (!blocks_only) {
    const std::vector<float> on_disk = brickBytesOnDisk(src);
    // The disk is timed only when some brick must come from it.
    if (!s.cost && std::any_of(on_disk.begin(), on_disk.end(), [](float f) { return f > 0.0f; }))
      pl.cost.read_byte_s = sourceDiskByteSeconds(src, pl.cost.read_byte_s);
    occupied = culling.occupied;
    // Opacity stops rays in composite mode, the first hit in iso mode
    // (projections take every sample).
    if (s.mode == RenderMode::Iso) {
      att.extinction = brickIsoExtinction(src, empty, s.iso);
      att.stop_depth = std::numeric_limits<double>::infinity();
      brickIsoSides(src, empty, s.iso, &att.above, &att.below);
      att.cell_chord = macroCellChord(v.spacing);
    } else {
      att.extinction = brickExtinction(src, empty, s.tf);
      att.stop_depth = -std::log1p(-double(s.terminationOpacity()));
    }
    if (s.region) att.region = *s.region;
    view = std::make_unique<ViewWork>(src, resolveCamera(s.camera, v, s.width, s.height), s.stepFor(v.spacing),
                                      occupied, on_disk, attenuated ? &att : nullptr);
    pl.view = view.get();
  }
  plan.cost = pl.cost;
  Index3 axis_max;
  for (int a = 0; a < 3; ++a)
    axis_max[a] = plan.storage == Storage::Image ? int64_t(lim.image3d_max[a]) : (int64_t(1) << 31) - 1;
  pl.max_block_dims = axis_max;
  // Residency across frames, priced by the partition's choice: slots of the
  // largest block's shape within what the blocks may use (macro-cells aside).
  pl.resident_budget = block_budget;
  pl.host_mem = s.host_mem;
  pl.cast = castSchedule(plan.kernel, lim);
  // The threads the frames will read with: by the view's non-empty bricks'
  // bytes and samples (what any partition of them reads and casts, without
  // the block and ray terms, which depend on the partition).
  BlockWork all;
  if (view) {
    const Index3 g = src.brickGrid();
    for (int64_t z = 0; z < g[2]; ++z)
      for (int64_t y = 0; y < g[1]; ++y)
        for (int64_t x = 0; x < g[0]; ++x) {
          if (empty[size_t(src.brickIndex({x, y, z}))]) continue;
          const Box3 b{{x, y, z}, {x + 1, y + 1, z + 1}};
          all.samples += view->samples(b), all.skipped += view->skipped(b), all.hits += view->hits(b);
          all.disk_reads += view->diskReads(b);
          all.bytes_read += uint64_t(view->diskBytes(b)), all.bytes_cached += uint64_t(view->cachedBytes(b));
        }
    all.bytes_uploaded = all.bytes_read + all.bytes_cached;
  }
  CostModel variable = pl.cost;
  variable.block_s = 0.0;
  pl.read_threads = readAheadThreads(lim.is_cpu, readSeconds(variable, all), castSeconds(variable, all));
  pl.slot_bytes = [&plan, &v](const Index3& dims, uint64_t voxels) {
    SlotShape shape;
    shape.dims = dims;
    shape.voxels = voxels;
    return slotBytes(plan.storage, v.dtype, shape);
  };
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
    if (s.partition == "semi") {
      plan.tree = buildBsp(src, pl, empty);  // throws once a single brick no longer fits; predicted
    } else {
      plan.tree = s.partition == "octree" ? buildOctree(src, pl, empty)
                                          : buildUniform(src, std::stoll(s.partition.substr(8)), empty);
      predictLeaves(plan.tree, src, pl);
    }
    SlotShape shape;
    uint64_t cell_bytes = 1;
    for (const BspLeaf& leaf : plan.tree.leaves) {
      if (leaf.empty) continue;
      for (int a = 0; a < 3; ++a) shape.dims[a] = std::max(shape.dims[a], leaf.data.extent(a));
      shape.voxels = std::max(shape.voxels, uint64_t(leaf.data.count()));
      cell_bytes = std::max(cell_bytes, macroCellCount(leaf.core) * uint64_t(macroCellBytes(s.mode, v.dtype)));
    }
    for (int a = 0; a < 3; ++a) shape.dims[a] = std::max<int64_t>(shape.dims[a], 1);
    shape.voxels = std::max<uint64_t>(shape.voxels, 1);
    const uint64_t bytes = slotBytes(plan.storage, v.dtype, shape);
    if (bytes + cell_bytes <= block_budget && bytes <= lim.max_alloc) {
      plan.slot = shape;
      plan.macro_bytes = cell_bytes;
      int rendered = 0;
      for (const BspLeaf& leaf : plan.tree.leaves) rendered += leaf.empty ? 0 : 1;
      plan.slots = int(std::max<uint64_t>(
          1, std::min<uint64_t>(uint64_t(std::max(rendered, 1)), (block_budget - cell_bytes) / bytes)));
      if (view) {
        std::vector<Box3> boxes;
        for (const BspLeaf& leaf : plan.tree.leaves) boxes.push_back(leaf.empty ? Box3{} : leaf.bricks);
        plan.leaf_work = [&src, boxes, occupied, att, attenuated, step = s.stepFor(v.spacing), cost = pl.cost,
                          cast = pl.cast](const ResolvedCamera& cam) {
          const ViewWork frame_view(src, cam, step, occupied, brickBytesOnDisk(src), attenuated ? &att : nullptr);
          PartitionLimits l;
          l.view = &frame_view;
          l.cost = cost, l.cast = cast;  // the spread's relative prices and the device's threads
          std::vector<BlockWork> work(boxes.size());
          double reach = 0.0;
          for (size_t i = 0; i < boxes.size(); ++i)
            if (boxes[i].count() > 0) work[i] = leafWork(src, l, boxes[i], &reach);
          return work;
        };
      }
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
  Renderer renderer(levels, dev, s);
  return renderer.render(s.camera, stats);
}

}  // namespace clvr
