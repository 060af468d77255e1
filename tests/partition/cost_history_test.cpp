// The cost model's cast and frame terms fitted to histories of blocks and
// frames: exact recoveries, the non-negativity and box constraints solved by
// hand, the history's bounds and its JSON.
#include <cmath>

#include <gtest/gtest.h>

#include "partition/cost_history.h"

namespace clvr {
namespace {

/// A block of the given work timed exactly by `c`'s cast terms.
CastSample timed(const CostModel& c, double rays, double samples, double skipped, double hits = 0.0) {
  return {rays,
          samples,
          skipped,
          c.block_s + rays * c.ray_s + samples * c.sample_s + skipped * c.skip_s + hits * c.hit_s,
          1.0,
          hits};
}

void expectCastTerms(const CostModel& c, const CostModel& want) {
  EXPECT_NEAR(c.block_s, want.block_s, 1e-12);
  EXPECT_NEAR(c.ray_s, want.ray_s, 1e-15);
  EXPECT_NEAR(c.sample_s, want.sample_s, 1e-16);
  EXPECT_NEAR(c.skip_s, want.skip_s, 1e-16);
  EXPECT_NEAR(c.hit_s, want.hit_s, 1e-15);
}

TEST(CostHistory, BlocksOfDifferentShapesDetermineEveryCastTerm) {
  CostModel truth;
  truth.block_s = 5e-5, truth.ray_s = 2e-8, truth.sample_s = 5e-9, truth.skip_s = 1.5e-9;
  const std::vector<CastSample> rows = {timed(truth, 1000, 1e5, 0), timed(truth, 4000, 2e4, 3e5),
                                        timed(truth, 500, 3e6, 1e6), timed(truth, 20000, 1e6, 0),
                                        timed(truth, 100, 0, 0)};
  CostModel c;
  ASSERT_TRUE(fitCastTerms(rows, c));
  expectCastTerms(c, truth);
}

TEST(CostHistory, IsoBlocksHitsDetermineTheirOwnTerm) {
  // The same shapes, some with hits at 0.1 us each (a bisection and a
  // gradient of ~20 samples): the hits' term is recovered beside the
  // others; without hits in the rows it stays 0.
  CostModel truth;
  truth.block_s = 5e-5, truth.ray_s = 2e-8, truth.sample_s = 5e-9, truth.skip_s = 1.5e-9, truth.hit_s = 1e-7;
  const std::vector<CastSample> rows = {timed(truth, 1000, 1e5, 0, 800),    timed(truth, 4000, 2e4, 3e5, 0),
                                        timed(truth, 500, 3e6, 1e6, 500),   timed(truth, 20000, 1e6, 0, 2000),
                                        timed(truth, 100, 0, 0, 0),         timed(truth, 4000, 2e5, 1e5, 4000)};
  CostModel c;
  ASSERT_TRUE(fitCastTerms(rows, c));
  expectCastTerms(c, truth);
  CostModel composite = truth;
  composite.hit_s = 0.0;
  std::vector<CastSample> no_hits = rows;
  for (CastSample& r : no_hits) r = timed(composite, r.rays, r.samples, r.skipped);
  c.hit_s = 3.0;
  ASSERT_TRUE(fitCastTerms(no_hits, c));
  expectCastTerms(c, composite);
}

TEST(CostHistory, ANegativeTermIsHeldAtZeroAndTheOthersRefitted) {
  // Blocks of 1000 and 2000 rays that took 0.1 and 0.05 ms: the free line
  // has -5e-8 s per ray. With the ray term at 0 the per-block term minimises
  // log^2(b / 1e-4) + log^2(b / 5e-5): b = sqrt(1e-4 x 5e-5), the geometric
  // mean, residual 2 log^2(sqrt 2) = 0.24; the ray term alone fits worse
  // (5e-8 s per ray, residual 2 log^2 2 = 0.96).
  CostModel c;
  c.sample_s = c.skip_s = 7.0;  // no samples in the rows: these terms are 0 in the fit
  ASSERT_TRUE(fitCastTerms({{1000, 0, 0, 1e-4}, {2000, 0, 0, 5e-5}}, c));
  EXPECT_NEAR(c.block_s, std::sqrt(1e-4 * 5e-5), 1e-12);  // to the passes' convergence
  EXPECT_EQ(c.ray_s, 0.0);
  EXPECT_EQ(c.sample_s, 0.0);
  EXPECT_EQ(c.skip_s, 0.0);
  CostModel unchanged;
  unchanged.block_s = 3.0;
  EXPECT_FALSE(fitCastTerms({}, unchanged));
  EXPECT_EQ(unchanged.block_s, 3.0);
}

TEST(CostHistory, MultiplicativeNoiseIsFittedToItsGeometricMeanNotBelowIt) {
  // Blocks of 5 ns a sample, each shape timed once at twice and once at
  // half its time (noise symmetric in log, as a loaded machine's): the log
  // error's fit is the truth. The least squares of relative error would put
  // the samples' term at sum(n / y) / sum(n^2 / y^2) = (1/2 + 2) / (1/4 + 4)
  // x 5 ns = 2.94 ns, 41% short; the frames' fit alike.
  std::vector<CastSample> rows;
  for (const double n : {1e5, 1e6, 3e6})
    for (const double noise : {2.0, 0.5}) rows.push_back({0, n, 0, noise * n * 5e-9});
  CostModel c;
  ASSERT_TRUE(fitCastTerms(rows, c));
  EXPECT_NEAR(c.sample_s, 5e-9, 1e-12);
  EXPECT_NEAR(c.block_s, 0.0, 1e-9);
  // Frames of 1 ms + serial - 0.5 possible, each timed at 1.5x and 1/1.5x.
  std::vector<FrameSample> frames;
  for (const auto& [serial, possible] : std::vector<std::pair<double, double>>{{4e-3, 0.0}, {20e-3, 8e-3}, {60e-3, 30e-3}})
    for (const double noise : {1.5, 1.0 / 1.5})
      frames.push_back({serial, possible, noise * (1e-3 + serial - 0.5 * possible)});
  ASSERT_TRUE(fitFrameTerms(frames, c));
  EXPECT_NEAR(c.frame_s, 1e-3, 1e-8);
  EXPECT_NEAR(c.overlap, 0.5, 1e-6);
}

TEST(CostHistory, TheProbesAloneGiveTheProbesTermsAndBlocksMoveThem) {
  CostModel probe;
  probe.block_s = 6e-5, probe.ray_s = 4e-8, probe.sample_s = 6e-9, probe.skip_s = 1e-9;
  std::vector<CastSample> rows = probeCastSamples(probe);
  ASSERT_EQ(rows.size(), 4u);
  for (const CastSample& r : rows) EXPECT_EQ(r.weight, 4.0);
  CostModel c;
  ASSERT_TRUE(fitCastTerms(rows, c));
  expectCastTerms(c, probe);
  // Many real blocks whose samples cost 5 ns: the fit follows them.
  CostModel real = probe;
  real.sample_s = 5e-9;
  for (int i = 1; i <= 200; ++i) rows.push_back(timed(real, 1000.0 * i, 4e4 * i * (1 + i % 3), 2e4 * (i % 5)));
  ASSERT_TRUE(fitCastTerms(rows, c));
  EXPECT_NEAR(c.sample_s, 5e-9, 0.05e-9);
}

TEST(CostHistory, AFrameAddsEvenlySpreadBlocksAndTheOldestLeaveByWeight) {
  std::vector<CastSample> frame;
  for (int i = 0; i < 100; ++i) frame.push_back({double(i), 0, 0, 1e-3});
  std::vector<CastSample> history;
  appendCastSamples(history, frame, 512, 2048, 32);  // every 4th: 0, 4, ..., 96
  ASSERT_EQ(history.size(), 25u);
  EXPECT_EQ(history[1].rays, 4.0);
  EXPECT_EQ(history.back().rays, 96.0);
  appendCastSamples(history, std::vector<CastSample>(10, CastSample{-1, 0, 0, 1e-3}), 30, 2048, 32);
  ASSERT_EQ(history.size(), 30u);  // 30 blocks' weight: 25 + 10 - 5 oldest
  EXPECT_EQ(history.front().rays, 20.0);
  EXPECT_EQ(history.back().rays, -1.0);
  // Rows of a small frame (weight 0.1) take a tenth of the room: 40 of them
  // and 26 full rows weigh 30; the row cap holds whatever the weights.
  appendCastSamples(history, std::vector<CastSample>(40, CastSample{-2, 0, 0, 1e-3, 0.1}), 30, 2048, 40);
  ASSERT_EQ(history.size(), 66u);
  EXPECT_EQ(history.front().rays, 36.0);
  appendCastSamples(history, std::vector<CastSample>(40, CastSample{-3, 0, 0, 1e-3, 0.1}), 30, 50, 40);
  EXPECT_EQ(history.size(), 50u);
  // A frame's weight: its predicted variable work over 10 ms, at most 1.
  EXPECT_DOUBLE_EQ(frameWeight(0.02), 1.0);
  EXPECT_DOUBLE_EQ(frameWeight(0.001), 0.1);
  EXPECT_EQ(frameWeight(0.0), 0.0);
}

TEST(CostHistory, SmallFramesFixTheFrameTermAndLargeOnesTheOverlap) {
  // Frames timed as 1 ms + serial - 0.6 x possible overlap.
  const std::vector<FrameSample> frames = {{4e-3, 0.0, 5e-3}, {16e-3, 5e-3, 14e-3}, {80e-3, 20e-3, 69e-3}};
  CostModel c;
  ASSERT_TRUE(fitFrameTerms(frames, c));
  EXPECT_NEAR(c.frame_s, 1e-3, 1e-12);
  EXPECT_NEAR(c.overlap, 0.6, 1e-9);
  // Frames slower than their blocks' sum overlap nothing. Two frames of 4
  // ms of blocks, one of no overlap to gain that took 5 ms and one of 2 ms
  // that took 8: the free line (1 ms, overlap -1.5) is out of the box, and
  // on its edge overlap = 0 both are predicted frame_s + 4 ms, the geometric
  // mean of 5 and 8 ms: frame_s = sqrt(40) - 4 ms (residual 0.11; on the
  // edge frame_s = 0, 0.53).
  ASSERT_TRUE(fitFrameTerms({{4e-3, 0.0, 5e-3}, {4e-3, 2e-3, 8e-3}}, c));
  EXPECT_EQ(c.overlap, 0.0);
  EXPECT_NEAR(c.frame_s, std::sqrt(40e-6) - 4e-3, 1e-12);
  // One frame, or frames of one share of overlap, determine neither term.
  c.overlap = 0.5;
  EXPECT_FALSE(fitFrameTerms({{16e-3, 5e-3, 14e-3}}, c));
  EXPECT_FALSE(fitFrameTerms({{16e-3, 5e-3, 14e-3}, {16e-3, 5e-3, 13e-3}}, c));
  EXPECT_EQ(c.overlap, 0.5);
  // Weights count. Two large frames of one share of overlap that took 14 and
  // 12 ms: the line passes through the small frame (frame_s 1 ms) and their
  // mean of log seconds weighted by weight, so the overlap is (1 ms + 16 ms
  // - that mean) / 5 ms: 0.64 with the 14 ms frame weighing 10, 0.81
  // unweighted.
  const auto overlapFor = [](double w14) {
    const double mean = std::exp((w14 * std::log(14e-3) + std::log(12e-3)) / (w14 + 1.0));
    return (17e-3 - mean) / 5e-3;
  };
  for (const double w14 : {10.0, 1.0}) {
    CostModel f;
    ASSERT_TRUE(fitFrameTerms({{4e-3, 0.0, 5e-3}, {16e-3, 5e-3, 14e-3, w14}, {16e-3, 5e-3, 12e-3}}, f));
    EXPECT_NEAR(f.frame_s, 1e-3, 1e-12);
    EXPECT_NEAR(f.overlap, overlapFor(w14), 1e-9);
  }
  EXPECT_NEAR(overlapFor(10.0), 0.638, 1e-3);
  EXPECT_NEAR(overlapFor(1.0), 0.808, 1e-3);
  std::vector<FrameSample> history;
  for (int i = 0; i < 70; ++i) appendFrameSample(history, {double(i), 0, 1});
  ASSERT_EQ(size_t(history.size()), size_t(kFrameHistoryWeight));
  EXPECT_EQ(history.front().serial, 70.0 - kFrameHistoryWeight);
}

TEST(CostHistory, TheHistoriesRoundTripThroughJsonAndDamagedRowsAreDropped) {
  const std::vector<CastSample> blocks = {{1000, 2e5, 3e4, 1.5e-3}, {64, 0, 9e3, 2e-4, 0.5, 700}};
  const std::vector<CastSample> back = castHistoryFromJson(castHistoryJson(blocks));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].samples, 2e5);
  EXPECT_EQ(back[1].seconds, 2e-4);
  EXPECT_EQ(back[1].weight, 0.5);
  EXPECT_EQ(back[1].hits, 700);
  const std::vector<FrameSample> frames = frameHistoryFromJson(frameHistoryJson({{16e-3, 5e-3, 14e-3}}));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].possible, 5e-3);
  EXPECT_EQ(frames[0].weight, 1.0);
  // Rows of four numbers (written before rows had weights) weigh 1; rows of
  // four or five (before hits) have none.
  const nlohmann::json damaged = nlohmann::json::parse(
      R"([[1, 2, 3, 4], [1, 2, 3, 4, 0.25], [1, 2, 3], [1, -2, 3, 4], [1, "x", 3, 4], 5, [1, 2, 3, 4, 1, 9, 9]])");
  const std::vector<CastSample> kept = castHistoryFromJson(damaged);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].weight, 1.0);
  EXPECT_EQ(kept[1].weight, 0.25);
  EXPECT_EQ(kept[0].hits + kept[1].hits, 0.0);
  EXPECT_TRUE(castHistoryFromJson(nlohmann::json::object()).empty());
}

}  // namespace
}  // namespace clvr
