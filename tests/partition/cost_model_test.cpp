// The view-dependent cost model with fixed costs: its work estimates match
// closed forms, and on a scene built so that the answer is clear the BSP
// picks the partition a hand computation picks, with the predicted costs of
// its leaves equal to the hand-computed ones.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>


#include "partition/alternatives.h"
#include "partition/bsp.h"
#include "partition/cost_model.h"
#include "partition/empty_space.h"
#include "render/opencl/cost_calibration.h"
#include "render/opencl/footprint.h"
#include "store/memory_source.h"

namespace clvr {
namespace {

/// A 129 x 33 x 33 uint8 volume in 32^3 bricks: 5 x 2 x 2 bricks, of which
/// the last on each axis owns only the upper face (zero volume).
/// 129 x 33 x 33 uint8 samples, 1 and 2 alternating along x, or `value(x)`
/// where one is given; bricks of 32 + 2 ghosts. Alternating, no brick is
/// constant, so every brick is read (constant ones are filled instead).
std::unique_ptr<MemorySource> slabVolume(int (*value)(int64_t x) = nullptr) {
  VolumeInfo v;
  v.dims = {129, 33, 33};
  v.dtype = DType::U8;
  std::vector<std::byte> data(size_t(v.voxelCount()));
  for (size_t i = 0; i < data.size(); ++i) {
    const int64_t x = int64_t(i % 129);
    data[i] = std::byte(value ? value(x) : 1 + int(x & 1));
  }
  return std::make_unique<MemorySource>(std::move(data), v, 32, 2);
}

/// Parallel rays at the volume's centre from `offset` away, one world unit
/// per pixel (64 pixels span the image's height).
ResolvedCamera orthoView(const VolumeInfo& v, const glm::dvec3& offset, const glm::dvec3& up, int width) {
  CameraSpec spec;
  const glm::dvec3 c = 0.5 * (v.boxLo() + v.boxHi());
  spec.eye = c + offset;
  spec.center = c;
  spec.up = up;
  spec.ortho_half_height = 32.0;
  return resolveCamera(spec, v, width, 64);
}

/// Looks down -z on a 256 x 64 image: the whole volume is on screen.
ResolvedCamera topView(const VolumeInfo& v) { return orthoView(v, {0, 0, 100}, {0, 1, 0}, 256); }

TEST(CostModel, PredictsTheWeightedSumOfTheWork) {
  CostModel c{1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
  c.hit_s = 9.0;
  BlockWork w;
  w.rays = 10, w.samples = 100, w.skipped = 1000, w.bytes_read = 7, w.bytes_cached = 11, w.bytes_uploaded = 13;
  w.hits = 17;
  w.disk_reads = 3;
  EXPECT_DOUBLE_EQ(predictSeconds(c, w), 1 + 2 * 10 + 3 * 100 + 4 * 1000 + 5 * 7 + 6 * 11 + 7 * 13 + 8 * 3 + 9 * 17);
  EXPECT_DOUBLE_EQ(costModelFromJson(costModelJson(c)).read_op_s, 8.0);
  EXPECT_DOUBLE_EQ(costModelFromJson(costModelJson(c)).hit_s, 9.0);
  EXPECT_DOUBLE_EQ(costModelFromJson(costModelJson(c)).overlap, c.overlap);
}

TEST(CostModel, ParallelSamplesAreTheVolumeOverStepTimesPixelArea) {
  const auto src = slabVolume();
  const ResolvedCamera cam = topView(src->info());
  const double step = 0.5;
  // Bricks 0 and 1 on x occupied, the rest empty (occupancy 0).
  std::vector<float> occupied(size_t(src->brickCount()), 0.0f);
  for (int64_t y = 0; y < 2; ++y)
    for (int64_t z = 0; z < 2; ++z)
      for (int64_t x = 0; x < 2; ++x) occupied[size_t(src->brickIndex({x, y, z}))] = 1.0f;
  const ViewWork w(*src, cam, step, occupied);
  const Box3 all{{0, 0, 0}, src->brickGrid()};
  // Owned world volume 128 x 32 x 32, pixel area 1: samples = V / step.
  EXPECT_NEAR(w.samples(all) + w.skipped(all), 128.0 * 32 * 32 / step, 1e-6);
  EXPECT_NEAR(w.samples(all), 64.0 * 32 * 32 / step, 1e-6);
  EXPECT_NEAR(w.skipped(Box3{{2, 0, 0}, {5, 2, 2}}), 64.0 * 32 * 32 / step, 1e-6);
  // Rays: the footprint rectangle of the box's owned region.
  glm::dvec3 lo, hi;
  ownedWorldBox(*src, all, lo, hi);
  const Footprint f = blockFootprint(cam, lo, hi);
  EXPECT_EQ(w.rays(all), double(f.w) * double(f.h));
  EXPECT_EQ(f.w, 128);  // x in [0, 128] world units at one unit per pixel, edges on pixel boundaries
  EXPECT_EQ(f.h, 32);
}

/// Looks down -x at the slab volume: parallel rays meet x-brick 4 (the
/// face, no volume), then 3, 2, 1, 0.
ResolvedCamera sideView(const VolumeInfo& v) { return orthoView(v, {200, 0, 0}, {0, 0, 1}, 64); }

TEST(CostModel, EarlyTerminationStopsTheSamplesBehindAnOpaqueBrick) {
  const auto src = slabVolume();
  const ResolvedCamera cam = sideView(src->info());
  const std::vector<float> occupied(size_t(src->brickCount()), 1.0f);
  const ViewWork plain(*src, cam, 0.5, occupied);
  // Without extinction nothing changes.
  Attenuation clear;
  clear.extinction.assign(size_t(src->brickCount()), 0.0f);
  clear.stop_depth = 10.0;
  const ViewWork same(*src, cam, 0.5, occupied, {}, &clear);
  const Box3 all{{0, 0, 0}, src->brickGrid()};
  EXPECT_DOUBLE_EQ(same.samples(all), plain.samples(all));
  // x-bricks 3 nearly opaque, the rest faint.
  Attenuation att = clear;
  for (int64_t z = 0; z < 2; ++z)
    for (int64_t y = 0; y < 2; ++y)
      for (int64_t x = 0; x < 5; ++x) att.extinction[size_t(src->brickIndex({x, y, z}))] = x == 3 ? 1e6f : 0.01f;
  const ViewWork w(*src, cam, 0.5, occupied, {}, &att);
  // Everything behind brick 3 is out of reach: its first half-brick step
  // alone passes the stop depth.
  EXPECT_EQ(w.samples(Box3{{0, 0, 0}, {3, 2, 2}}), 0.0);
  // Brick 3 itself: nothing in front of it (brick 4 has no volume, its march
  // leaves the box), so rays take stop_depth / (extinction * mean chord) of
  // its depth; the owned box is 32^3, mean chord 4 V / S = 2 * 32 / 3.
  const Box3 b3{{3, 0, 0}, {4, 2, 2}};
  EXPECT_NEAR(w.samples(b3), plain.samples(b3) * 10.0 / (1e6 * 2.0 * 32.0 / 3.0), 1e-9 * plain.samples(b3));
  EXPECT_GT(plain.samples(b3), 0.0);
  // An MPI rank whose region is x-bricks 0..2 composites brick 3 elsewhere:
  // nothing of its own frame stops its rays, so it takes what the faint
  // bricks leave (stop depth 10 is never reached: 0.01 x 32 x 3 < 10).
  att.region = Box3{{0, 0, 0}, {3, 2, 2}};
  const ViewWork rank(*src, cam, 0.5, occupied, {}, &att);
  for (int64_t x = 0; x < 3; ++x) {
    const Box3 b{{x, 0, 0}, {x + 1, 2, 2}};
    EXPECT_NEAR(rank.samples(b), plain.samples(b), 1e-9 * plain.samples(b)) << "x-brick " << x;
    EXPECT_GT(rank.reach(b), kHiddenReach);
  }
}

TEST(CostModel, BrickExtinctionIsTheTransferFunctionsAbsorption) {
  const auto src = slabVolume();  // samples 1 and 2, one opacity for both
  TransferFunction tf;
  tf.points = {{0, 1, 1, 1, 0.5}, {255, 1, 1, 1, 0.5}};
  tf.unit_distance = 2.0;
  const std::vector<float> e = brickExtinction(*src, std::vector<uint8_t>(size_t(src->brickCount()), 0), tf);
  for (int64_t i = 0; i < src->brickCount(); ++i)
    if (src->brick(i).has_range) {
      EXPECT_NEAR(e[size_t(i)], std::log(2.0) / 2.0, 1e-6) << "brick " << i;
    }
  // A ramp of opacity: the mean of -ln(1 - a) over a cell's range [0, 255]
  // as if uniform, closed form for a = v / 510 (a in [0, 1/2]):
  // mean = (1/255) * 510 * integral_0^{1/2} -ln(1 - u) du, over unit distance 1.
  tf.points = {{0, 1, 1, 1, 0.0}, {255, 1, 1, 1, 0.5}};
  tf.unit_distance = 1.0;
  VolumeInfo v;
  v.dims = {2, 1, 1};
  v.dtype = DType::U8;
  std::vector<std::byte> ramp{std::byte(0), std::byte(255)};
  const MemorySource two(std::move(ramp), v, 32, 2);
  // integral_0^{h} -ln(1 - u) du = (1 - h) ln(1 - h) + h
  const double h = 0.5, exact = ((1.0 - h) * std::log(1.0 - h) + h) * 510.0 / 255.0;
  const std::vector<float> r = brickExtinction(two, {0}, tf);
  EXPECT_NEAR(r[0], exact, 1e-4);
}

TEST(CostModel, IsoRaysSampleTheCellsWhoseRangeMayHoldTheValue) {
  // One brick of 16^3 in 8 macro-cells: 50 where x < 8, 200 beyond. A cell
  // of x < 8 reads its +1 neighbours at x = 8 (the interpolant's corners),
  // so its range is [50, 200]; the others' is [200, 200].
  VolumeInfo v;
  v.dims = {16, 16, 16};
  v.dtype = DType::U8;
  std::vector<std::byte> data(16 * 16 * 16);
  for (size_t i = 0; i < data.size(); ++i) data[i] = std::byte(i % 16 < 8 ? 50 : 200);
  const MemorySource src(std::move(data), v, 16, 2);
  const std::vector<uint8_t> none{0};
  EXPECT_FLOAT_EQ(brickIsoOccupancy(src, none, 100.0)[0], 0.5f) << "4 of 8 cells hold 100";
  EXPECT_FLOAT_EQ(brickIsoOccupancy(src, none, 50.0)[0], 0.5f);
  EXPECT_FLOAT_EQ(brickIsoOccupancy(src, none, 200.0)[0], 1.0f);
  EXPECT_FLOAT_EQ(brickIsoOccupancy(src, none, 20.0)[0], 0.0f);
  EXPECT_FLOAT_EQ(brickIsoOccupancy(src, {1}, 100.0)[0], 0.0f) << "a brick culled by range takes nothing";
}

TEST(CostModel, IsoRaysStopWhereTheyCrossTheValue) {
  // 200 in x-brick 3 (x >= 96), 50 elsewhere, iso 100. Brick 3's cells lie
  // wholly above; bricks 0 and 1 wholly below; brick 2's last cell layer
  // (x in [88, 96), whose corners reach x = 96) may hold the value: 1/4 of
  // its cells, the rest below.
  const auto src = slabVolume([](int64_t x) { return x >= 96 ? 200 : 50; });
  const int64_t n = src->brickCount();
  const std::vector<uint8_t> none(size_t(n), 0);
  Attenuation att;
  att.extinction = brickIsoExtinction(*src, none, 100.0);
  att.stop_depth = std::numeric_limits<double>::infinity();
  brickIsoSides(*src, none, 100.0, &att.above, &att.below);
  att.cell_chord = macroCellChord(src->info().spacing);
  const double cell_chord = 2.0 * 8.0 / 3.0;  // 4 V / S of an 8^3 cell
  EXPECT_DOUBLE_EQ(att.cell_chord, cell_chord);
  const size_t b2 = size_t(src->brickIndex({2, 0, 0})), b3 = size_t(src->brickIndex({3, 0, 0}));
  EXPECT_FLOAT_EQ(att.above[b3], 1.0f);
  EXPECT_FLOAT_EQ(att.below[size_t(src->brickIndex({1, 1, 1}))], 1.0f);
  EXPECT_FLOAT_EQ(att.below[b2], 0.75f);
  EXPECT_FLOAT_EQ(att.above[b2], 0.0f);
  EXPECT_NEAR(att.extinction[b2], 0.25 * -std::log(kIsoCellPass) / cell_chord, 1e-7);
  EXPECT_FLOAT_EQ(att.extinction[b3], 0.0f);

  const std::vector<float> occupied(size_t(n), 1.0f);
  const auto brickX = [](int64_t x) { return Box3{{x, 0, 0}, {x + 1, 2, 2}}; };
  {
    // Down -x: rays meet brick 3 (above) first and take all of it; every
    // ray that goes on has crossed into the values below, so bricks 2..0
    // (mostly below) are out of reach: hidden, no samples.
    const ResolvedCamera cam = sideView(src->info());
    const ViewWork plain(*src, cam, 0.5, occupied), w(*src, cam, 0.5, occupied, {}, &att);
    EXPECT_DOUBLE_EQ(w.samples(brickX(3)), plain.samples(brickX(3)));
    EXPECT_DOUBLE_EQ(w.reach(brickX(3)), 1.0);
    // Every ray that reaches brick 3 crosses the value at the wall behind
    // it: its hits are its rays (samples x step / its mean chord, 64/3).
    EXPECT_NEAR(w.hits(brickX(3)), plain.samples(brickX(3)) * 0.5 / (2.0 * 32.0 / 3.0),
                1e-6 * w.hits(brickX(3)));
    EXPECT_EQ(plain.hits(brickX(3)), 0.0);  // composite's attenuation, or none: no hits
    for (int64_t x = 0; x < 3; ++x) {
      // Near, not equal: the prefix sums round.
      EXPECT_NEAR(w.samples(brickX(x)), 0.0, 1e-9 * plain.samples(brickX(x))) << "x-brick " << x;
      EXPECT_LT(w.reach(brickX(x)), kHiddenReach) << "x-brick " << x;
      EXPECT_NEAR(w.hits(brickX(x)), 0.0, 1e-9 * w.hits(brickX(3))) << "x-brick " << x;
    }
  }
  {
    // Up +x: bricks 0 and 1 (below, nothing in front that may hold 100) take
    // all their samples; brick 2 the mean of exp(-sigma t) over its chord
    // (64/3); brick 3 lies beyond the crossing: hidden.
    const ResolvedCamera cam = orthoView(src->info(), {-200, 0, 0}, {0, 0, 1}, 64);
    const ViewWork plain(*src, cam, 0.5, occupied), w(*src, cam, 0.5, occupied, {}, &att);
    for (int64_t x = 0; x < 2; ++x) EXPECT_DOUBLE_EQ(w.samples(brickX(x)), plain.samples(brickX(x)));
    const double tau = att.extinction[b2] * (2.0 * 32.0 / 3.0);
    EXPECT_NEAR(w.samples(brickX(2)), plain.samples(brickX(2)) * (1.0 - std::exp(-tau)) / tau,
                1e-9 * plain.samples(brickX(2)));
    EXPECT_DOUBLE_EQ(w.reach(brickX(2)), 1.0);
    // Light reaches brick 2 and not brick 3 behind it: every ray through
    // brick 2 hits there; none before it, none beyond.
    EXPECT_NEAR(w.hits(brickX(2)), plain.samples(brickX(2)) * 0.5 / (2.0 * 32.0 / 3.0), 1e-6 * w.hits(brickX(2)));
    for (const int64_t x : {0, 1, 3}) EXPECT_NEAR(w.hits(brickX(x)), 0.0, 1e-9 * w.hits(brickX(2))) << x;
    EXPECT_NEAR(w.samples(brickX(3)), 0.0, 1e-9 * plain.samples(brickX(3)));
    EXPECT_GT(plain.samples(brickX(3)), 0.0);
    EXPECT_LT(w.reach(brickX(3)), kHiddenReach);
  }
}

TEST(CostModel, PoclDealsEachThreadThatComesFreeTheNextRunOfGroups) {
  // Two threads, 144 groups: runs of min(64, ceil(remaining / 2)): 64 to
  // the first, 40 to the second, then 20, 10, 5, 3, 1, 1 to whichever is free.
  std::vector<double> even(144, 1.0);
  EXPECT_DOUBLE_EQ(scheduledSpread(even, 2), 1.0);  // 64 + 5 + 3 against 40 + 20 + 10 + 1 + 1
  std::vector<double> front(144, 0.0);
  for (size_t g = 0; g < 72; ++g) front[g] = 1.0;
  // The first run holds 64 of the 72: 64 against an even share of 36.
  EXPECT_DOUBLE_EQ(scheduledSpread(front, 2), 64.0 / 36.0);
  std::vector<double> heavy(144, 1.0);
  for (size_t g = 0; g < 72; ++g) heavy[g] = 9.0;
  // 576 in the first run; the second thread takes 8 x 9 + 32 and then all the rest (40).
  EXPECT_DOUBLE_EQ(scheduledSpread(heavy, 2), 576.0 / 360.0);
  std::vector<double> back(144, 0.0);
  for (size_t g = 72; g < 144; ++g) back[g] = 1.0;
  // 8 in the second's first run, the rest dealt in halving runs: 36 against 36.
  EXPECT_DOUBLE_EQ(scheduledSpread(back, 2), 1.0);
  // Beyond 256 T^2 groups the runs are 256 T: one thread takes the first 512.
  std::vector<double> many(2048, 0.0);
  for (size_t g = 0; g < 512; ++g) many[g] = 1.0;
  EXPECT_DOUBLE_EQ(scheduledSpread(many, 2), 2.0);
  EXPECT_DOUBLE_EQ(scheduledSpread(front, 1), 1.0);
  EXPECT_DOUBLE_EQ(scheduledSpread(std::vector<double>(144, 0.0), 2), 1.0);
}

TEST(CostModel, ABlocksWorkInTheRowsItLaunchesFirstKeepsOneThreadBusy) {
  // 257 x 65 x 17 samples in 16^3 bricks (the last brick on each axis owns
  // only the face), seen from above at one world unit a pixel: the block's
  // footprint is 256 x 64 pixels, 32 x 8 groups of 8 x 8, two group rows a
  // brick row. Two threads take the groups in runs of 64, 64, 64, 32, 16, ...
  VolumeInfo v;
  v.dims = {257, 65, 17};
  v.dtype = DType::U8;
  const MemorySource src(std::vector<std::byte>(size_t(v.voxelCount()), std::byte(1)), v, 16, 2);
  const ResolvedCamera cam = orthoView(v, {0, 0, 100}, {0, 1, 0}, 256);
  const Box3 all{{0, 0, 0}, src.brickGrid()};
  glm::dvec3 lo, hi;
  ownedWorldBox(src, all, lo, hi);
  const Footprint f = blockFootprint(cam, lo, hi);
  ASSERT_EQ(f.w, 256);
  ASSERT_EQ(f.h, 64);
  // The brick row whose pixels the launch starts with, and the one it ends with.
  int64_t first = -1, last = -1;
  for (int64_t y = 0; y < 4; ++y) {
    ownedWorldBox(src, Box3{{0, y, 0}, {16, y + 1, 1}}, lo, hi);
    const Footprint r = blockFootprint(cam, lo, hi);
    ASSERT_EQ(r.h, 16);
    if (r.y0 == f.y0) first = y;
    if (r.y0 + r.h == f.y0 + f.h) last = y;
  }
  ASSERT_GE(first, 0);
  ASSERT_GE(last, 0);
  const auto spreadWithWorkIn = [&](int64_t row, const CostModel& c, int threads) {
    std::vector<float> occupied(size_t(src.brickCount()), 0.0f);
    for (int64_t x = 0; x < 16; ++x) occupied[size_t(src.brickIndex({x, row, 0}))] = 1.0f;
    const ViewWork w(src, cam, 0.5, occupied);
    return w.castSpread(all, c, CastSchedule{threads, 8});
  };
  CostModel samples_only;
  samples_only.sample_s = 1e-9;
  // In the first run of 64 groups (two rows): one thread does it all.
  EXPECT_NEAR(spreadWithWorkIn(first, samples_only, 2), 2.0, 1e-9);
  // In the last two rows, dealt 32 (one row) to one thread and 16 + 8 + 4
  // + 2 + 1 + 1 to the other: an even share.
  EXPECT_NEAR(spreadWithWorkIn(last, samples_only, 2), 1.0, 1e-9);
  // Rays alone are even over the footprint; one thread has no spread.
  CostModel rays_only;
  rays_only.ray_s = 1e-9;
  EXPECT_NEAR(spreadWithWorkIn(first, rays_only, 2), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(spreadWithWorkIn(first, samples_only, 1), 1.0);
  // The model prices the spread work: castSeconds scales the four work terms.
  BlockWork work;
  work.samples = 1000.0, work.bytes_uploaded = 10, work.spread = 2.0;
  samples_only.upload_byte_s = 1.0;
  EXPECT_DOUBLE_EQ(castSeconds(samples_only, work), samples_only.block_s + 2.0 * 1e-6 + 10.0);
}

TEST(CostModel, AFrameOverlapsEachBlocksReadWithTheCastsInFrontOfIt) {
  // Reads of 1, 4 and 1 ms (page-cache bytes at 1 ns), casts of 3, 2 and 5 ms
  // (samples at 1 ns). One reader (the renderer's beside a CPU device when
  // casts outweigh reads, as here: 10 ms against 6): reads end at 1, 5,
  // 6 ms; casts at 4, max(4, 5) + 2 = 7 and max(7, 6) + 5 = 12 ms. Two
  // readers (beside a GPU, or reads outweighing casts): reads end at 1, 4 and
  // 1 + 1 = 2 ms; casts at 4, max(4, 4) + 2 = 6 and max(6, 2) + 5 = 11 ms.
  // Serially the frame takes 16 ms.
  EXPECT_EQ(readAheadThreads(true, 6e-3, 10e-3), 1);
  EXPECT_EQ(readAheadThreads(true, 10e-3, 10e-3), 1) << "a tie keeps the casts' cores";
  EXPECT_EQ(readAheadThreads(true, 11e-3, 10e-3), 2);
  EXPECT_EQ(readAheadThreads(false, 6e-3, 10e-3), 2);
  const ReadAhead one{1, 0}, two{2, 0};
  EXPECT_NEAR(pipelineEnd({1, 4, 1}, {3, 2, 5}, 1), 12.0, 1e-12);
  EXPECT_NEAR(pipelineEnd({1, 4, 1}, {3, 2, 5}, 2), 11.0, 1e-12);
  CostModel c;
  c.block_s = 0.0, c.cache_byte_s = 1e-9, c.sample_s = 1e-9, c.upload_byte_s = 0.0;
  std::vector<BlockWork> blocks(3);
  const double reads[] = {1e6, 4e6, 1e6}, casts[] = {3e6, 2e6, 5e6};
  for (int i = 0; i < 3; ++i) blocks[size_t(i)].bytes_cached = uint64_t(reads[i]), blocks[size_t(i)].samples = casts[i];
  EXPECT_EQ(readAheadThreads(true, c, blocks), 1) << "reads 6 ms, casts 10 ms";
  EXPECT_EQ(readAheadThreads(false, c, blocks), 2);
  double serial = 0.0, ideal = 0.0;
  frameBounds(c, blocks, two, &serial, &ideal);
  EXPECT_NEAR(serial, 16e-3, 1e-12);
  EXPECT_NEAR(ideal, 11e-3, 1e-12);
  frameBounds(c, blocks, one, &serial, &ideal);
  EXPECT_NEAR(ideal, 12e-3, 1e-12);
  c.overlap = 1.0;
  EXPECT_NEAR(pipelinedSeconds(c, blocks, two), 11e-3, 1e-12);
  c.overlap = 0.25;
  EXPECT_NEAR(pipelinedSeconds(c, blocks, two), 16e-3 - 0.25 * 5e-3, 1e-12);
  EXPECT_NEAR(pipelinedSeconds(c, blocks, one), 16e-3 - 0.25 * 4e-3, 1e-12);
  // One large read after small casts is not hidden: 10 ms of reads behind 1 ms of casts.
  std::vector<BlockWork> late(2);
  late[0].bytes_cached = 0, late[0].samples = 1e6;
  late[1].bytes_cached = 10000000, late[1].samples = 5e6;
  frameBounds(c, late, two, &serial, &ideal);
  EXPECT_NEAR(ideal, 15e-3, 1e-12);  // max(1, 10) + 5
  EXPECT_NEAR(serial, 16e-3, 1e-12);
  // A gated block reads only once the block in front is cast (its occlusion
  // test): the third block's 1 ms read starts at 6 ms, not at 1, so its cast
  // ends at 6 + 1 + 5 = 12 ms.
  const std::vector<uint8_t> third{0, 0, 1};
  EXPECT_NEAR(pipelineEnd({1, 4, 1}, {3, 2, 5}, 2, &third), 12.0, 1e-12);
  blocks[2].gated = true;
  frameBounds(c, blocks, two, &serial, &ideal);
  EXPECT_NEAR(ideal, 12e-3, 1e-12);
  blocks[2].gated = false;
  // A read-ahead arena of one block's bytes: a block is read into the bytes
  // the block in front gives back as its cast starts. The second read starts
  // at 1 ms (the first cast's start), ends at 5, cast to 7; the third starts
  // at 5, ends at 6, cast to max(7, 6) + 5 = 12 ms. Two blocks' bytes: the
  // third takes the first block's, free from 1 ms, as if unbounded (11 ms).
  const std::vector<double> equal{10, 10, 10};
  EXPECT_NEAR(pipelineEnd({1, 4, 1}, {3, 2, 5}, 2, nullptr, &equal, 10), 12.0, 1e-12);
  EXPECT_NEAR(pipelineEnd({1, 4, 1}, {3, 2, 5}, 2, nullptr, &equal, 20), 11.0, 1e-12);
  // By bytes, small blocks share it. Reads of 1, 4 and 4 ms, the second
  // and third block a quarter of the first's bytes, an arena of the first
  // block's: the second waits for the first cast's start (1 ms), ends at 5,
  // cast to 7; the third fits beside it and is read from 1 ms by the other
  // thread, ends at 5, cast to 7 + 5 = 12 ms. Had every block taken the
  // largest one's bytes (one buffer), the third would wait for the
  // second's cast at 5, end at 9, cast to 14. Unbounded: 11.
  const std::vector<double> mixed{4, 1, 1}, largest{4, 4, 4};
  EXPECT_NEAR(pipelineEnd({1, 4, 4}, {3, 2, 5}, 2, nullptr, &mixed, 4), 12.0, 1e-12);
  EXPECT_NEAR(pipelineEnd({1, 4, 4}, {3, 2, 5}, 2, nullptr, &largest, 4), 14.0, 1e-12);
  EXPECT_NEAR(pipelineEnd({1, 4, 4}, {3, 2, 5}, 2), 11.0, 1e-12);
  for (int i = 0; i < 3; ++i) blocks[size_t(i)].bytes_uploaded = uint64_t(equal[size_t(i)]);
  frameBounds(c, blocks, ReadAhead{2, 10}, &serial, &ideal);
  EXPECT_NEAR(ideal, 12e-3, 1e-12);
  frameBounds(c, blocks, ReadAhead{2, 20}, &serial, &ideal);
  EXPECT_NEAR(ideal, 11e-3, 1e-12);
  for (BlockWork& b : blocks) b.bytes_uploaded = 0;
  // The renderer's arena: half of --host-mem, at most 8 of the largest
  // block, at least one.
  EXPECT_EQ(stagingBytes(10000, 3000), 5000u);
  EXPECT_EQ(stagingBytes(10000, 6000), 6000u);
  EXPECT_EQ(stagingBytes(uint64_t(1) << 30, 1000), kMaxStagedBlocks * 1000);

  // The same blocks measured so, as the frame terms' fit sees them: 16 ms
  // serially, 5 ms of it the ideal pipeline's overlap.
  std::vector<BlockTiming> measured(3);
  for (int i = 0; i < 3; ++i) measured[size_t(i)].io_s = reads[i] * 1e-9, measured[size_t(i)].kernel_s = casts[i] * 1e-9;
  const FrameSample f = frameSample(measured, 13e-3, two);
  EXPECT_NEAR(f.serial, 16e-3, 1e-12);
  EXPECT_NEAR(f.possible, 5e-3, 1e-12);
  EXPECT_EQ(f.seconds, 13e-3);
  for (BlockTiming& b : measured) b.bytes_uploaded = 10;
  EXPECT_NEAR(frameSample(measured, 13e-3, ReadAhead{2, 10}).possible, 4e-3, 1e-12);  // one block's bytes: ends at 12 ms
  EXPECT_NEAR(frameSample(measured, 13e-3, one).possible, 4e-3, 1e-12);  // one reader: ends at 12 ms
  CostModel with_fixed = c;
  with_fixed.frame_s = 1e-3;
  EXPECT_NEAR(pipelinedSeconds(with_fixed, blocks, two), 1e-3 + 16e-3 - 0.25 * 5e-3, 1e-12);
}

TEST(CostModel, DiskBricksCountOneReadEachAndTheirBytesOnDisk) {
  const auto src = slabVolume();
  const ResolvedCamera cam = topView(src->info());
  // Brick 0 wholly on disk, brick 1 half (part of it in the page cache), the rest cached.
  std::vector<float> on_disk(size_t(src->brickCount()), 0.0f);
  on_disk[size_t(src->brickIndex({0, 0, 0}))] = 1.0f;
  on_disk[size_t(src->brickIndex({1, 0, 0}))] = 0.5f;
  const ViewWork w(*src, cam, 0.5, {}, on_disk);
  const Box3 all{{0, 0, 0}, src->brickGrid()};
  const double b0 = double(src->brick(src->brickIndex({0, 0, 0})).bytes);
  const double b1 = double(src->brick(src->brickIndex({1, 0, 0})).bytes);
  EXPECT_DOUBLE_EQ(w.diskReads(all), 2.0);
  EXPECT_DOUBLE_EQ(w.diskBytes(all), b0 + 0.5 * b1);
  EXPECT_DOUBLE_EQ(w.diskReads(Box3{{2, 0, 0}, src->brickGrid()}), 0.0);
  PartitionLimits lim{uint64_t(1) << 30, {1 << 20, 1 << 20, 1 << 20}};
  lim.view = &w;
  // One read a block (its bricks are hinted together), for the share of its
  // bricks on disk: bricks 0 and 1 both; 2 of the 2 x 2 x 2 box's 8 (four
  // x-rows in the file, still one read); 2 of the whole grid's.
  EXPECT_DOUBLE_EQ(blockWork(*src, lim, Box3{{0, 0, 0}, {2, 1, 1}}).disk_reads, 1.0);
  EXPECT_DOUBLE_EQ(blockWork(*src, lim, Box3{{0, 0, 0}, {2, 2, 2}}).disk_reads, 2.0 / 8.0);
  EXPECT_DOUBLE_EQ(blockWork(*src, lim, all).disk_reads, 2.0 / double(all.count()));
}

TEST(CostModel, ConstantBricksAreNeitherReadNorPricedForReading) {
  // 0 wherever x < 40: the x-bricks 0 (data boxes x 0..34) hold it alone.
  const auto src = slabVolume([](int64_t x) { return x < 40 ? 0 : 1 + int(x & 1); });
  const Index3 g = src->brickGrid();
  double varying = 0.0;
  for (int64_t i = 0; i < src->brickCount(); ++i) {
    EXPECT_EQ(isConstantBrick(src->brick(i), DType::U8), i % g[0] == 0) << "brick " << i;
    if (i % g[0] != 0) varying += double(src->brick(i).bytes);
  }
  const std::vector<float> on_disk(size_t(src->brickCount()), 1.0f);
  const ViewWork w(*src, topView(src->info()), 0.5, {}, on_disk);
  const Box3 all{{0, 0, 0}, g}, first{{0, 0, 0}, {1, g[1], g[2]}};
  EXPECT_EQ(w.diskBytes(first), 0.0);
  EXPECT_EQ(w.diskReads(first), 0.0);
  EXPECT_DOUBLE_EQ(w.diskBytes(all), varying);
  EXPECT_DOUBLE_EQ(w.diskReads(all), double(src->brickCount() - g[1] * g[2]));
  PartitionLimits lim{uint64_t(1) << 30, {1 << 20, 1 << 20, 1 << 20}};
  lim.view = &w;
  const BlockWork b = blockWork(*src, lim, first);
  EXPECT_EQ(b.bytes_read, 0u);
  EXPECT_EQ(b.disk_reads, 0.0);
  EXPECT_EQ(b.bytes_uploaded, uint64_t(34 * 33 * 33)) << "the device still gets every sample";
}

TEST(CostModel, RefinementMovesTheByteTermsTowardsWhatBlocksMeasured) {
  const CostModel used{1e-4, 1e-8, 4e-9, 1e-9, 1e-9, 1e-10, 1e-10};
  // Two blocks whose kernels took twice the variable terms' prediction,
  // whose assembly from memory took 1 ns per byte and whose upload 0.5 ns.
  std::vector<BlockTiming> blocks(2);
  for (BlockTiming& b : blocks) {
    b.rays = 1000, b.samples = 100000, b.skipped = 50000;
    const double var = b.rays * used.ray_s + b.samples * used.sample_s + b.skipped * used.skip_s;
    b.kernel_s = used.block_s + 2.0 * var - 1e-5;
    b.composite_s = 1e-5;
    b.bytes_cached = 200000, b.bytes_uploaded = 400000;
    b.io_s = 1e-9 * double(b.bytes_cached);
    b.upload_s = 0.5e-9 * double(b.bytes_uploaded);
  }
  double disk = -1.0;
  const CostModel full = refinedCostModel(used, used, blocks, 1.0, &disk);
  // The cast terms are the history's (CostHistory.*), not one frame's.
  EXPECT_EQ(full.block_s, used.block_s);
  EXPECT_EQ(full.sample_s, used.sample_s);
  EXPECT_NEAR(full.cache_byte_s, 1e-9, 1e-21);
  EXPECT_NEAR(full.upload_byte_s, 0.5e-9, 1e-21);
  EXPECT_EQ(full.read_byte_s, used.read_byte_s);
  EXPECT_EQ(disk, 0.0);  // nothing came from disk
  // Half weight averages; a frame from disk fits the disk's speed instead.
  const CostModel half = refinedCostModel(used, used, blocks, 0.5);
  EXPECT_NEAR(half.upload_byte_s, 0.5 * 1e-10 + 0.5 * 0.5e-9, 1e-21);
  for (BlockTiming& b : blocks) b.bytes_read = b.bytes_cached, b.bytes_cached = 0;
  const CostModel from_disk = refinedCostModel(used, used, blocks, 1.0, &disk);
  EXPECT_EQ(from_disk.cache_byte_s, used.cache_byte_s);
  EXPECT_NEAR(disk, 1e-9, 1e-21);
  // Reads counted: the bandwidth stays `used`'s, the rest is latency per read
  // (200000 bytes took 2e-4 s, of which 1e-9 s per byte is bandwidth).
  for (BlockTiming& b : blocks) b.disk_reads = 4, b.io_s = 2e-4 + 3.2e-4;
  const CostModel counted = refinedCostModel(used, used, blocks, 1.0, &disk);
  EXPECT_EQ(disk, 0.0);
  EXPECT_NEAR(counted.read_op_s, 8e-5, 1e-15);
  EXPECT_EQ(counted.read_byte_s, used.read_byte_s);
  // Large blocks of one shape, one read each, far slower than the bandwidth
  // (128 MiB in 0.5 s against 0.134 s): latency takes kMaxReadLatencyS a
  // read, the bandwidth the rest, 0.48 s for 128 MiB.
  {
    std::vector<BlockTiming> large(8);
    for (BlockTiming& b : large) b.bytes_read = uint64_t(1) << 27, b.disk_reads = 1, b.io_s = 0.5;
    const CostModel slow = refinedCostModel(used, used, large, 1.0, &disk);
    EXPECT_NEAR(slow.read_op_s, kMaxReadLatencyS, 1e-15);
    EXPECT_NEAR(disk, (0.5 - kMaxReadLatencyS) / double(uint64_t(1) << 27), 1e-18);
    CostModel stale = used;  // a model refitted before the bound
    stale.read_op_s = 0.84;
    EXPECT_EQ(refinedCostModel(stale, used, large, 0.1).read_op_s, kMaxReadLatencyS);
    // Faster than the bandwidth (hinted ahead: 128 MiB in 0.06 s against
    // 0.134 s): no latency, and the bandwidth is what they took.
    for (BlockTiming& b : large) b.io_s = 0.06;
    CostModel had_latency = used;
    had_latency.read_op_s = 4e-5;
    const CostModel fast = refinedCostModel(had_latency, used, large, 0.5, &disk);
    EXPECT_NEAR(disk, 0.06 / double(uint64_t(1) << 27), 1e-20);
    EXPECT_NEAR(fast.read_op_s, 2e-5, 1e-15);
  }
  // Blocks mostly in the page cache (one brick of 20 on disk, a twentieth of
  // a read each) do not time the disk: their copies' excess over the
  // page-cache term, 1e-4 s a block, had made 1e-3 s a read.
  for (BlockTiming& b : blocks)
    b.bytes_read = 10000, b.bytes_cached = 190000, b.disk_reads = 0.05,
    b.io_s = 190000 * used.cache_byte_s + 1e-4;
  const CostModel mostly_cached = refinedCostModel(used, used, blocks, 1.0, &disk);
  EXPECT_EQ(mostly_cached.read_op_s, used.read_op_s);
  EXPECT_EQ(disk, 0.0);
  EXPECT_EQ(mostly_cached.cache_byte_s, used.cache_byte_s) << "a frame that read from disk does not time the page cache";
  // A warm frame: blocks from the page cache alone whose copies took 5x the
  // page-cache term, and one small block from disk (two reads, 80000 bytes
  // in 2e-4 s). Only that block times the disk: (2e-4 - 80000 x 1e-9) / 2
  // a read, not the cached blocks' excess (8e-4 s) shared over its reads.
  for (BlockTiming& b : blocks)
    b.bytes_read = 0, b.bytes_cached = 1000000, b.disk_reads = 0, b.io_s = 5.0 * 1e6 * used.cache_byte_s;
  BlockTiming cold;
  cold.bytes_read = 80000, cold.disk_reads = 2, cold.io_s = 2e-4;
  blocks.push_back(cold);
  const CostModel warm = refinedCostModel(used, used, blocks, 1.0, &disk);
  EXPECT_NEAR(warm.read_op_s, (2e-4 - 80000 * used.read_byte_s) / 2, 1e-15);
  EXPECT_EQ(warm.cache_byte_s, used.cache_byte_s);
}

TEST(CostModel, AFramesRefitWeightFollowsTheScheduleAndShrinksWithItsWork) {
  const CostModel used{1e-4, 1e-8, 4e-9, 1e-9, 1e-9, 1e-10, 1e-10};
  // Two blocks of 1000 rays, 1e6 samples and 1e6 skipped: 2 x 5.01 ms = 10.02 ms
  // of per-ray, per-sample and per-skip work, over the 10 ms of full weight.
  std::vector<BlockTiming> blocks(2);
  for (BlockTiming& b : blocks) b.rays = 1000, b.samples = 1e6, b.skipped = 1e6;
  EXPECT_DOUBLE_EQ(refitWeight(0, used, blocks), 1.0);         // the first frame replaces the probes
  EXPECT_DOUBLE_EQ(refitWeight(3, used, blocks), 0.25);        // then 1/(n+1)
  EXPECT_DOUBLE_EQ(refitWeight(40, used, blocks), 0.1);        // down to 0.1
  // A tenth of the work (a small render): a tenth of the weight.
  for (BlockTiming& b : blocks) b.rays /= 10, b.samples /= 10, b.skipped /= 10;
  EXPECT_NEAR(refitWeight(0, used, blocks), 0.1002, 1e-12);
  EXPECT_NEAR(refitWeight(3, used, blocks), 0.02505, 1e-12);
  EXPECT_EQ(refitWeight(3, used, {}), 0.0);  // no blocks, nothing to learn
}

TEST(CostModel, BlocksOfDifferentReadsAndBytesFitBothDiskTerms) {
  // Cold blocks timed as 0.2 ms per read plus 2 ns per byte (page-cache
  // bytes at 1 ns on top): the fit recovers both, and the refinement moves
  // read_op_s to it and reports the bytes' term as the disk's speed.
  std::vector<BlockTiming> blocks;
  for (const auto& [reads, bytes] : std::vector<std::pair<double, double>>{{1, 5e4}, {4, 2e5}, {2, 1e6}, {8, 3e5}}) {
    BlockTiming b;
    b.disk_reads = reads, b.bytes_read = uint64_t(bytes), b.bytes_cached = 10000;
    b.io_s = 2e-4 * reads + 2e-9 * bytes + 1e-9 * 10000;
    blocks.push_back(b);
  }
  double per_read = 0.0, per_byte = 0.0;
  ASSERT_TRUE(fitDiskTerms(blocks, 1e-9, per_read, per_byte));
  EXPECT_NEAR(per_read, 2e-4, 1e-12);
  EXPECT_NEAR(per_byte, 2e-9, 1e-18);
  const CostModel used{1e-4, 1e-8, 4e-9, 1e-9, 1e-10, 1e-9, 1e-10};
  double disk = 0.0;
  const CostModel c = refinedCostModel(used, used, blocks, 1.0, &disk);
  EXPECT_NEAR(c.read_op_s, 2e-4, 1e-12);
  EXPECT_NEAR(disk, 2e-9, 1e-18);
  // Reads and bytes in proportion cannot be told apart: no fit.
  for (BlockTiming& b : blocks) b.bytes_read = uint64_t(1e5 * b.disk_reads);
  EXPECT_FALSE(fitDiskTerms(blocks, 1e-9, per_read, per_byte));
}

/// Occupied x-bricks 0, 3 and 4 (the face), empty 1 and 2: the choice is
/// one block over everything, or two blocks with the empty middle culled.
struct TwoSlabs {
  std::unique_ptr<MemorySource> src = slabVolume();
  ResolvedCamera cam = topView(src->info());
  std::vector<uint8_t> empty;
  std::vector<float> occupied;
  TwoSlabs() {
    empty.assign(size_t(src->brickCount()), 0);
    occupied.assign(size_t(src->brickCount()), 1.0f);
    for (int64_t z = 0; z < 2; ++z)
      for (int64_t y = 0; y < 2; ++y)
        for (const int64_t x : {1, 2}) {
          empty[size_t(src->brickIndex({x, y, z}))] = 1;
          occupied[size_t(src->brickIndex({x, y, z}))] = 0.0f;
        }
  }
};

/// The hand computation of both candidates' costs.
struct Hand {
  double one_block, two_blocks;
};

Hand handCosts(const CostModel& c, const TwoSlabs& s, const ViewWork& w) {
  // Brick data boxes: x extents 34, 36, 36, 35, 3 (ghost 2, clamped to
  // 129), and 33 + 3 on y and on z (clamped to 33); a block reads its
  // bricks and uploads its own data box.
  const double yz = (33.0 + 3.0) * (33.0 + 3.0);
  const double read_all = (34.0 + 36 + 36 + 35 + 3) * yz, read_ends = (34.0 + 35 + 3) * yz;
  const double up_all = 129.0 * 33 * 33, up_left = 34.0 * 33 * 33, up_right = 35.0 * 33 * 33;
  // Owned volume 32^3 in each occupied slab, 64 x 32 x 32 empty; step 0.5, pixel area 1.
  const double taken = 2 * 32.0 * 32 * 32 / 0.5, skipped = 64.0 * 32 * 32 / 0.5;
  const Box3 all{{0, 0, 0}, s.src->brickGrid()}, left{{0, 0, 0}, {1, 2, 2}}, right{{3, 0, 0}, {5, 2, 2}};
  Hand h;
  h.one_block = c.block_s + c.ray_s * w.rays(all) + c.sample_s * taken + c.skip_s * skipped +
                c.cache_byte_s * read_all + c.upload_byte_s * up_all;
  h.two_blocks = 2 * c.block_s + c.ray_s * (w.rays(left) + w.rays(right)) + c.sample_s * taken +
                 c.cache_byte_s * read_ends + c.upload_byte_s * (up_left + up_right);
  return h;
}

int renderedLeaves(const BspTree& t, double* predicted) {
  int n = 0;
  *predicted = 0.0;
  for (const BspLeaf& l : t.leaves)
    if (!l.empty) ++n, *predicted += l.predicted_s;
  return n;
}

TEST(CostModel, TheBspPicksThePartitionAHandComputationPicks) {
  const TwoSlabs s;
  const ViewWork w(*s.src, s.cam, 0.5, s.occupied);
  PartitionLimits lim{uint64_t(1) << 30, {1 << 20, 1 << 20, 1 << 20}};
  lim.view = &w;
  // Samples dear, blocks cheap: skipping 64 x 32 x 32 / 0.5 empty samples
  // costs more than a second block, so the empty middle is cut out.
  lim.cost = CostModel{1e-5, 1e-9, 1e-8, 1e-8, 0.0, 1e-10, 1e-10};
  Hand h = handCosts(lim.cost, s, w);
  std::cout << "skips dear: one block " << h.one_block << " s, two blocks " << h.two_blocks << " s\n";
  ASSERT_LT(h.two_blocks, h.one_block);
  double predicted = 0.0;
  BspTree t = buildBsp(*s.src, lim, s.empty);
  EXPECT_EQ(renderedLeaves(t, &predicted), 2);
  EXPECT_NEAR(predicted, h.two_blocks, 1e-9 * h.two_blocks);

  // Blocks dear, skips cheap: one block, at the hand-computed cost.
  lim.cost = CostModel{1e-2, 1e-9, 1e-8, 1e-10, 0.0, 1e-10, 1e-10};
  h = handCosts(lim.cost, s, w);
  std::cout << "blocks dear: one block " << h.one_block << " s, two blocks " << h.two_blocks << " s\n";
  ASSERT_LT(h.one_block, h.two_blocks);
  t = buildBsp(*s.src, lim, s.empty);
  EXPECT_EQ(renderedLeaves(t, &predicted), 1);
  EXPECT_NEAR(predicted, h.one_block, 1e-9 * h.one_block);
}

TEST(CostModel, BlocksThatCannotAllStayResidentPayTheirUploadsAgainInLaterFrames) {
  const TwoSlabs s;
  const ViewWork w(*s.src, s.cam, 0.5, s.occupied);
  PartitionLimits lim{uint64_t(1) << 30, {1 << 20, 1 << 20, 1 << 20}};
  lim.view = &w;
  lim.cost = CostModel{1e-5, 1e-9, 1e-8, 1e-8, 0.0, 2e-9, 3e-10};  // skips dear: two blocks
  const BspTree t = buildBsp(*s.src, lim, s.empty);
  double predicted = 0.0;
  ASSERT_EQ(renderedLeaves(t, &predicted), 2);
  EXPECT_EQ(reuploadSeconds(t, lim), 0.0) << "not priced without a slot rule";
  // Image slots of the larger block's shape, 35 x 33 x 33 (the right block's
  // data box; the left one's is 34 wide): a budget of 1.5 slots holds one.
  lim.slot_bytes = [](const Index3& d, uint64_t) { return uint64_t(d[0] * d[1] * d[2]); };
  const double slot = 35.0 * 33 * 33;
  lim.resident_budget = uint64_t(1.5 * slot);
  const double uploads = 34.0 * 33 * 33 + 35.0 * 33 * 33;
  EXPECT_NEAR(reuploadSeconds(t, lim), uploads * (2e-9 + 3e-10), 1e-15);
  lim.resident_budget = uint64_t(2 * slot);
  EXPECT_EQ(reuploadSeconds(t, lim), 0.0);
}

TEST(CostModel, TheChoiceCountsALaterFramesUploadsForBlocksThatDoNotStayResident) {
  // 8^3 bricks of 16: an occupied row of bricks along x and one along y.
  // The greedy tree makes them two blocks, 130 x 20 x 20 and 20 x 130 x 20,
  // whose slots (the per-axis maximum, 130 x 130 x 20) fit 1.5 times in the
  // budget; the grid of one brick per block fits all 16 of its blocks.
  VolumeInfo v;
  v.dims = {128, 128, 128};
  const MemorySource src(std::vector<std::byte>(size_t(v.voxelCount()), std::byte(1)), v, 16, 2);
  std::vector<uint8_t> empty(size_t(src.brickCount()), 1);
  std::vector<float> occupied(size_t(src.brickCount()), 0.0f);
  for (int64_t i = 0; i < 8; ++i)
    for (const Index3 b : {Index3{i, 1, 2}, Index3{6, i, 5}}) {
      empty[size_t(src.brickIndex(b))] = 0;
      occupied[size_t(src.brickIndex(b))] = 1.0f;
    }
  const ViewWork w(src, orthoView(v, {0, 0, 300}, {0, 1, 0}, 64), 0.5, occupied);
  PartitionLimits lim{uint64_t(1) << 30, {1 << 20, 1 << 20, 1 << 20}};
  lim.view = &w;
  // Blocks cheap, uploads dear: one later frame's uploads of the two long
  // blocks (2 x 52000 bytes at 2e-8 s) outweigh 14 more blocks' fixed cost.
  lim.cost = CostModel{1e-4, 1e-12, 1e-12, 1e-12, 0.0, 1e-8, 1e-8};
  // Rendered blocks, and the largest count of bricks in one.
  const auto blocks = [](const BspTree& t) {
    int n = 0;
    int64_t most = 0;
    for (const BspLeaf& l : t.leaves)
      if (!l.empty) ++n, most = std::max(most, l.bricks.count());
    return std::make_pair(n, most);
  };
  EXPECT_EQ(blocks(buildBsp(src, lim, empty)), std::make_pair(2, int64_t(8))) << "without residency priced";
  lim.slot_bytes = [](const Index3& d, uint64_t) { return uint64_t(d[0] * d[1] * d[2]); };
  lim.resident_budget = uint64_t(1.5 * 130 * 130 * 20);
  const BspTree t = buildBsp(src, lim, empty);
  EXPECT_EQ(blocks(t), std::make_pair(16, int64_t(1))) << "the grid of one brick per block";
  EXPECT_EQ(reuploadSeconds(t, lim), 0.0);
}

TEST(CostModel, AFramesReadsRunAheadOnlyAsFarAsItsStagingBytes) {
  // Two blocks of one brick each, cast along x, two read-ahead threads:
  // each reads r (its bytes at the page-cache term) and casts c = block_s < r.
  // With room for both the second block is read beside the first: r + 2c.
  // With room for one (--host-mem of two slots: half of it holds the
  // read-ahead) it is read once the first block's cast has started:
  // max(r + c, 2r) + c = 2r + c, as one thread reads them with any room.
  VolumeInfo v;
  v.dims = {64, 32, 32};
  std::vector<std::byte> ramp(size_t(v.voxelCount()));
  for (size_t i = 0; i < ramp.size(); ++i) ramp[i] = std::byte(i % 251);  // not constant: its bricks are read
  const MemorySource src(std::move(ramp), v, 32, 2);
  const std::vector<uint8_t> empty(size_t(src.brickCount()), 0);
  const std::vector<float> occupied(size_t(src.brickCount()), 1.0f), on_disk(size_t(src.brickCount()), 0.0f);
  const ViewWork w(src, orthoView(v, {300, 0, 0}, {0, 0, 1}, 64), 0.5, occupied, on_disk);  // in the page cache
  PartitionLimits lim{uint64_t(1) << 30, {1 << 20, 1 << 20, 1 << 20}};
  lim.view = &w;
  lim.cost = CostModel{1e-3, 0.0, 0.0, 0.0, 0.0, 1e-7, 0.0};
  lim.cost.overlap = 1.0;
  lim.read_threads = 2;
  BspTree t = buildUniform(src, 32, empty);
  predictLeaves(t, src, lim);
  ASSERT_EQ(t.leaves.size(), 2u);
  const double r = double(t.leaves[0].work.bytes_cached) * 1e-7, c = 1e-3;
  ASSERT_EQ(t.leaves[1].work.bytes_cached, t.leaves[0].work.bytes_cached);
  ASSERT_GT(r, c);
  EXPECT_NEAR(predictedFrameSeconds(t, src, lim), r + 2 * c, 1e-12) << "no --host-mem given: unbounded";
  lim.slot_bytes = [](const Index3&, uint64_t voxels) { return voxels; };
  const uint64_t slot = uint64_t(t.leaves[0].data.count());
  ASSERT_EQ(uint64_t(t.leaves[1].data.count()), slot);
  ASSERT_EQ(t.leaves[0].work.bytes_uploaded, slot) << "uint8: a voxel a byte";
  lim.host_mem = 4 * slot;
  EXPECT_NEAR(predictedFrameSeconds(t, src, lim), r + 2 * c, 1e-12) << "room for two";
  lim.read_threads = 1;
  EXPECT_NEAR(predictedFrameSeconds(t, src, lim), 2 * r + c, 1e-12) << "room for two, one thread";
  lim.read_threads = 2;
  lim.host_mem = 2 * slot;
  EXPECT_NEAR(predictedFrameSeconds(t, src, lim), 2 * r + c, 1e-12) << "room for one";
}

TEST(CostModel, TheBspNeverCostsMoreThanOneBlockOrARegularGridByItsOwnModel) {
  // Random scenes (blobs of occupied bricks in an 8^3 grid), random costs and
  // block limits: whatever the model, the tree it picks is predicted (as a
  // frame, reads overlapping casts) no dearer than the whole volume as one
  // block (where that fits) or any regular grid of 2^k bricks per block edge
  // that fits the limits. (The greedy tree alone loses to a grid in some of
  // these 400 scenes.)
  VolumeInfo v;
  v.dims = {128, 128, 128};
  const MemorySource src(std::vector<std::byte>(size_t(v.voxelCount()), std::byte(1)), v, 16, 2);
  CameraSpec spec;
  spec.eye = glm::dvec3(-150, -220, 260);
  spec.center = glm::dvec3(63.5, 63.5, 63.5);
  spec.up = glm::dvec3(0, 0, 1);
  const ResolvedCamera cam = resolveCamera(spec, v, 128, 128);
  uint64_t rng = 12345;
  const auto uniform01 = [&] {
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return double(rng >> 11) * 0x1.0p-53;
  };
  const Index3 g = src.brickGrid();
  int grids_priced = 0, cut_scenes = 0, reuploads_priced = 0;
  for (int scene = 0; scene < 400; ++scene) {
    std::vector<uint8_t> empty(size_t(src.brickCount()), 1);
    std::vector<float> occupied(size_t(src.brickCount()), 0.0f);
    const int blobs = 1 + int(uniform01() * 4);
    for (int k = 0; k < blobs; ++k) {
      const glm::dvec3 c(uniform01() * 8, uniform01() * 8, uniform01() * 8);
      const double r = 0.8 + uniform01() * 3.0;
      for (int64_t z = 0; z < g[2]; ++z)
        for (int64_t y = 0; y < g[1]; ++y)
          for (int64_t x = 0; x < g[0]; ++x)
            if (glm::length(glm::dvec3(x + 0.5, y + 0.5, z + 0.5) - c) < r) {
              empty[size_t(src.brickIndex({x, y, z}))] = 0;
              occupied[size_t(src.brickIndex({x, y, z}))] = float(0.2 + 0.8 * uniform01());
            }
    }
    const ViewWork w(src, cam, 0.5, occupied);
    PartitionLimits lim{uint64_t((0.1 + uniform01()) * double(v.voxelCount())), {1 << 20, 1 << 20, 1 << 20}};
    lim.view = &w;
    const auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, uniform01()); };
    lim.cost = CostModel{log_uniform(1e-6, 1e-2), log_uniform(1e-10, 1e-6), log_uniform(1e-10, 1e-7),
                         log_uniform(1e-11, 1e-8), 0.0, log_uniform(1e-11, 1e-8), log_uniform(1e-11, 1e-8)};
    // Half the scenes price residency: image slots of the largest block's
    // shape, a budget of 1-40 one-brick slots.
    if (scene % 2) {
      lim.resident_budget = uint64_t((1.0 + 39.0 * uniform01()) * 20 * 20 * 20);
      lim.slot_bytes = [](const Index3& d, uint64_t) { return uint64_t(d[0] * d[1] * d[2]); };
    }
    const BspTree tree = buildBsp(src, lim, empty);
    const double chosen = predictedFrameSeconds(tree, src, lim) + reuploadSeconds(tree, lim);
    reuploads_priced += reuploadSeconds(tree, lim) > 0.0 ? 1 : 0;
    int rendered = 0;
    for (const BspLeaf& l : tree.leaves) rendered += l.empty ? 0 : 1;
    cut_scenes += rendered > 1 ? 1 : 0;
    for (int64_t per = 1; per <= 8; per *= 2) {
      BspTree grid = buildUniform(src, per * 16, empty);
      bool fits = true;
      for (const BspLeaf& l : grid.leaves) fits = fits && (l.empty || l.bytes <= lim.max_block_bytes);
      if (!fits) continue;
      ++grids_priced;
      predictLeaves(grid, src, lim);
      EXPECT_LE(chosen, (predictedFrameSeconds(grid, src, lim) + reuploadSeconds(grid, lim)) * (1.0 + 1e-9))
          << "scene " << scene << ", grid of " << per << "^3 bricks";
    }
  }
  // The scenes must exercise the rule: grids priced, trees that cut, trees
  // chosen although their blocks do not all stay resident.
  EXPECT_GT(grids_priced, 40);
  EXPECT_GT(reuploads_priced, 5);
  EXPECT_GT(cut_scenes, 10);
}

}  // namespace
}  // namespace clvr
