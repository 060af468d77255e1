// Planning a render (partition and slot pool for the device and budgets),
// footprints and level choice; one frame through a Renderer.
#include "render/cl_renderer.h"

#include <algorithm>
#include <cmath>

#include "cl/cl_error.h"
#include "cl/residency.h"
#include "partition/alternatives.h"
#include "partition/empty_space.h"
#include "render/macro_cells.h"
#include "render/renderer.h"
#include "util/error.h"

namespace clvr {
uint64_t fixedDeviceBytes(const BrickSource& src, const RenderSettings& s) {
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  // frame + block image, table, sample counters, one contribution flag and
  // one occlusion answer per possible leaf (at most one per brick).
  const uint64_t table = s.classify == Classify::Preintegrated
                             ? uint64_t(s.preint_table_size) * uint64_t(s.preint_table_size)
                             : uint64_t(s.tf_table_size);
  return 2 * pixels * 16 + table * 16 + kSampleCounters * 4 + uint64_t(src.brickCount()) * 8;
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
    largest = std::max(largest, b.bytes + kBufferSlotPadding + macroCellCount(b.core));
  }
  return fixedDeviceBytes(src, s) + largest;
}

Footprint blockFootprint(const ResolvedCamera& cam, const glm::dvec3& lo, const glm::dvec3& hi) {
  const int W = cam.width, H = cam.height;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  const double half_h = cam.ortho() ? cam.ortho_half_height : cam.tan_half_fov;
  const double half_w = half_h * cam.aspect();
  const double scale = std::max(glm::length(hi - lo), 1e-30);
  // Invert u = ((px+0.5)/W*2-1)*half_w and v = (1-(py+0.5)/H*2)*half_h for a
  // point with camera coordinates (u, v) on the image plane.
  const auto add = [&](double u, double w) {
    const double px = (u / half_w + 1.0) * 0.5 * W - 0.5;
    const double py = (1.0 - w / half_h) * 0.5 * H - 0.5;
    xmin = std::min(xmin, px);
    xmax = std::max(xmax, px);
    ymin = std::min(ymin, py);
    ymax = std::max(ymax, py);
  };
  glm::dvec3 corner[8];
  double depth[8];
  for (int k = 0; k < 8; ++k) {
    corner[k] = glm::dvec3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z) - cam.eye;
    depth[k] = glm::dot(corner[k], cam.forward);
  }
  if (cam.ortho()) {
    for (const auto& c : corner) add(glm::dot(c, cam.right), glm::dot(c, cam.up));
  } else {
    const glm::dvec3 rel_lo = lo - cam.eye, rel_hi = hi - cam.eye;
    const double m = 1e-9 * scale;
    if (rel_lo.x <= m && rel_lo.y <= m && rel_lo.z <= m && rel_hi.x >= -m && rel_hi.y >= -m && rel_hi.z >= -m)
      return Footprint{0, 0, W, H};  // the eye is in the box: rays start inside it
    // The box's part in front of the near plane z = near is convex; its
    // vertices are the corners in front and the edges' crossings of the plane.
    const double near = 1e-7 * scale;
    const auto project = [&](const glm::dvec3& c, double z) { add(glm::dot(c, cam.right) / z, glm::dot(c, cam.up) / z); };
    bool any = false;
    for (int k = 0; k < 8; ++k) {
      if (depth[k] >= near) {
        project(corner[k], depth[k]);
        any = true;
      }
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int j = k | bit;
        if (j == k || (depth[k] >= near) == (depth[j] >= near)) continue;
        const double f = (near - depth[k]) / (depth[j] - depth[k]);
        project(corner[k] + f * (corner[j] - corner[k]), near);
      }
    }
    if (!any) return Footprint{};  // wholly behind the eye
  }
  // Pixels whose centres fall inside the projected box, widened by a hundredth
  // of a pixel for the rounding of float rays (much less than that here).
  constexpr double eps = 0.01;
  const double x0 = std::max(0.0, std::ceil(xmin - eps)), x1 = std::min(double(W - 1), std::floor(xmax + eps));
  const double y0 = std::max(0.0, std::ceil(ymin - eps)), y1 = std::min(double(H - 1), std::floor(ymax + eps));
  if (x0 > x1 || y0 > y1) return Footprint{};
  return Footprint{int(x0), int(y0), int(x1 - x0) + 1, int(y1 - y0) + 1};
}

RenderPlan planRender(const BrickSource& src, DeviceContext& dev, const RenderSettings& s, const TfTable& table) {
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

  const std::vector<uint8_t> empty =
      s.cull ? transparentBricks(src, table) : std::vector<uint8_t>(size_t(src.brickCount()), 0);

  PartitionLimits pl;
  // A block is staged in host memory on its way to the device, and the
  // read-ahead wants at least two staging buffers with room left for bricks:
  // blocks stay within a quarter of --host-mem (or one brick).
  uint64_t largest_brick = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) largest_brick = std::max(largest_brick, src.brick(i).bytes);
  pl.max_block_bytes = std::min({block_budget, lim.max_alloc, std::max(s.host_mem / 4, largest_brick),
                                 maxBlockVoxels(plan.kernel) * uint64_t(dtypeBytes(v.dtype))});
  pl.cost.block_s = s.block_cost_s > 0.0 ? s.block_cost_s : dev.blockOverheadSeconds();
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
  Renderer renderer(levels, dev, s);
  return renderer.render(s.camera, stats);
}

}  // namespace clvr
