// The distributed render (mpi_render.h): setup, the rank partition, and per
// frame the rank's render, the collective check and the compositing.
#include "mpi/mpi_render.h"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <memory>

#include <mpi.h>

#include "api/distributed_render.h"
#include "api/render_flags.h"
#include "api/volume_impl.h"
#include "cache/page_residency.h"
#include "cl/device_context.h"
#include "mpi/composite_schedule.h"
#include "mpi/mpi_exchange.h"
#include "mpi/mpi_failure.h"
#include "mpi/mpi_session.h"
#include "mpi/mpi_stats.h"
#include "mpi/rank_device.h"
#include "mpi/rank_partition.h"
#include "mpi/tile_merge.h"
#include "partition/empty_space.h"
#include "render/opencl/cost_calibration.h"
#include "render/opencl/footprint.h"
#include "render/opencl/renderer.h"
#include "render/scene/preintegration.h"
#include "render/scene/projection.h"
#include "shared/projection.h"
#include "util/byte_size.h"
#include "util/error.h"

namespace clvr {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Test hook (README, "MPI"): CLVR_TEST_FAIL_RANK=R[:budget] gives rank R a
/// --device-mem of 1 KiB, too small for any frame, so that rank alone fails
/// in planning as a real budget error would; R:device makes rank R open a
/// device that does not exist.
void applyTestHooks(int rank, RenderSettings& s, int& device) {
  const char* v = std::getenv("CLVR_TEST_FAIL_RANK");
  if (!v || std::atoi(v) != rank) return;
  const std::string what = std::strchr(v, ':') ? std::strchr(v, ':') + 1 : "budget";
  if (what == "device") device = 1000000;
  else s.device_mem = 1024;
}

/// What a rank's share of one view costs: the bricks' work under the cost
/// model measured on its device (rank_partition.h).
struct ViewCosts {
  std::vector<double> bricks;
  double total = 0.0;
};

ViewCosts viewCosts(const BrickSource& src, int levels, DeviceContext& dev, const RenderSettings& s) {
  const double step = s.stepFor(src.info().spacing);
  const TfTable table = classificationTable(s, step);
  // What each rank's planRender will cull and sample.
  const BrickCulling culling = cullBricks(src, s, table, coarsestLevel(s, levels));
  const std::vector<uint8_t>& empty = culling.empty;
  PartitionLimits pl;
  const bool blocks_only = !s.cost && s.block_cost_s > 0.0;
  pl.cost = s.cost ? *s.cost : blocks_only ? CostModel{s.block_cost_s} : deviceCostModel(dev, s, &src);
  const ViewWork view(src, resolveCamera(s.camera, src.info(), s.width, s.height), step,
                      culling.occupied, brickBytesOnDisk(src));
  pl.view = &view;
  ViewCosts c;
  c.bricks = brickCosts(src, pl, empty);
  for (const double b : c.bricks) c.total += b;
  return c;
}

/// Agrees on the regions: rank 0 cuts by its brick costs and every rank's
/// speed, and broadcasts the tree.
RankPartition agreeOnRegions(const BrickSource& src, const ViewCosts& mine, int rank, int size) {
  std::vector<double> totals(static_cast<size_t>(size));
  MPI_Allgather(&mine.total, 1, MPI_DOUBLE, totals.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
  std::vector<int64_t> data;
  // Rank 0 alone cuts: the others must not wait in the broadcast if it fails.
  collectively([&] {
    if (rank != 0) return;
    std::vector<double> speed(static_cast<size_t>(size), 1.0);
    for (int r = 0; r < size; ++r)
      if (totals[0] > 0.0 && totals[size_t(r)] > 0.0) speed[size_t(r)] = totals[0] / totals[size_t(r)];
    data = serializeRanks(cutRanks(src.brickGrid(), src.brickSize(), mine.bricks, speed));
  });
  int64_t n = int64_t(data.size());
  MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  data.resize(size_t(n));
  MPI_Bcast(data.data(), int(n), MPI_INT64_T, 0, MPI_COMM_WORLD);
  return deserializeRanks(data);
}

/// The pixels rank r's region may cover for `cam`.
PixelRect regionFootprint(const BrickSource& src, const RankPartition& p, int r, const ResolvedCamera& cam) {
  const Box3& region = p.region(r);
  if (region.empty()) return {};
  glm::dvec3 lo, hi;
  ownedWorldBox(src, region, lo, hi);
  const Footprint f = blockFootprint(cam, lo, hi);
  return {f.x0, f.y0, f.w, f.h};
}

/// Leaves of the rank's BSP that lie outside its region (culled as "empty"
/// by its Renderer, but other ranks' blocks).
int leavesElsewhere(const RenderPlan& plan, const Box3& region) {
  int n = 0;
  for (const BspLeaf& l : plan.tree.leaves) n += intersect(l.bricks, region).empty() ? 1 : 0;
  return n;
}

/// The composited accumulators (v, n) of a projection as colours, as the
/// Renderer's resolve pass would have made them on one device.
void resolveProjection(const RenderSettings& s, const BrickSource& src, ImageRGBA& img) {
  const TfTable table = classificationTable(s, s.stepFor(src.info().spacing));
  const int mode = projectionKernelMode(s.mode);
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    float rgba[4];
    clvr_project_resolve(mode, table.entries.data(), table.size, table.lo, table.scale, img.rgba[i], img.rgba[i + 1],
                         rgba);
    std::copy(rgba, rgba + 4, &img.rgba[i]);
  }
}

}  // namespace

std::vector<Image> renderDistributed(const Volume& volume, const Options& settings, Stats* total) {
  const Volume::Impl& vol = volume.impl();
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const BrickSource& src = *vol.input.levels[0];
  RenderRequest r;
  std::vector<CameraSpec> cams;
  std::vector<int> factors;
  CompositeScheme scheme = CompositeScheme::RadixK;
  DeviceContext* dev = nullptr;
  ViewCosts costs;
  // Setup: flags, device, the cost model. A bad flag fails on every rank alike.
  collectively([&] {
    r = parseRenderFlags(settings.items());
    resolveForVolume(r, src, vol.demo);
    if (r.reference) throw InputError("--reference: not under MPI (the reference renders the whole volume in one process)");
    cams = r.cameras();
    scheme = !r.composite.empty() ? parseCompositeScheme(r.composite)
             : (size & (size - 1)) == 0 ? CompositeScheme::BinarySwap
                                        : CompositeScheme::RadixK;
    factors = schemeFactors(scheme, size);
    const uint64_t held = vol.input.memory_bytes;
    r.settings.host_mem = r.settings.host_mem > held ? r.settings.host_mem - held : r.settings.host_mem / 2;
    int device = deviceForRank(r.device, localRank(), r.device >= 0 ? std::vector<int>{} : gpuIndices());
    applyTestHooks(rank, r.settings, device);
    dev = &sharedDevice(device);
    RenderSettings first = r.settings;
    first.camera = cams.front();
    costs = viewCosts(src, int(vol.input.levels.size()), *dev, first);
  });
  const RankPartition part = agreeOnRegions(src, costs, rank, size);
  const Box3 region = part.region(rank);
  std::vector<const BrickSource*> levels;
  for (const auto& l : vol.input.levels) levels.push_back(l.get());
  std::unique_ptr<Renderer> renderer;
  int elsewhere = 0;
  // Each rank plans its own BSP inside its region, under its own budgets.
  collectively([&] {
    if (region.empty()) return;
    RenderSettings first = r.settings;
    first.camera = cams.front();
    first.region = region;
    renderer = std::make_unique<Renderer>(levels, *dev, first);
    elsewhere = leavesElsewhere(renderer->plan(), region);
  });
  const MergeRule rule = mergeRuleFor(r.settings.mode);
  RankRun run(rank, size, compositeSchemeName(scheme), dev->limits().name, region);
  std::vector<Image> images;
  for (const CameraSpec& cam : cams) {
    const auto t0 = std::chrono::steady_clock::now();
    // The schedule needs the camera alone: each rank reads back just the
    // pixels it composites, its region's footprint.
    const ResolvedCamera rc = resolveCamera(cam, src.info(), r.settings.width, r.settings.height);
    std::vector<PixelRect> fp(static_cast<size_t>(size));
    for (int k = 0; k < size; ++k) fp[size_t(k)] = regionFootprint(src, part, k, rc);
    const CompositeSchedule schedule =
        planComposite(r.settings.width, r.settings.height, rankOrder(part, rc, src.info()), fp, factors);
    const PixelRect& own = schedule.initial[size_t(rank)];
    RenderStats st;
    Tile mine;
    double render_s = 0.0;  // this rank's own work, not its wait for the others
    const auto r0 = std::chrono::steady_clock::now();
    collectively([&] {
      if (renderer) {
        const FrameWindow window = own.empty() ? FrameWindow{} : FrameWindow{own.x0, own.y0, own.w, own.h};
        mine = Tile{own, renderer->render(cam, &st, window).rgba};
      }
      render_s = since(r0);
    });
    if (!renderer) mine = blankTile(own, rule);
    ExchangeStats ex;
    ImageRGBA img = exchangeAndMerge(schedule, std::move(mine), rule, r.settings.width, r.settings.height, &ex);
    if (rank == 0 && isProjection(r.settings.mode)) resolveProjection(r.settings, src, img);
    st.blocks_total -= elsewhere;
    if (st.blocks_culled.count("empty")) st.blocks_culled["empty"] -= elsewhere;
    run.addFrame(st, render_s, ex, since(t0));
    if (rank == 0) images.push_back(Image{img.width, img.height, std::move(img.rgba)});
  }
  const bool sequence = r.sequence();
  const std::string json = run.gather(sequence, vol.input.mode, vol.input.bytesDecoded());
  if (rank == 0 && total) *total = statsFromJson(nlohmann::json::parse(json));
  return images;
}

}  // namespace clvr
