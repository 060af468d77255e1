// The cost model's cast terms (per block, ray, sample and skipped sample)
// and its frame terms (overlap, per frame) fitted to histories of measured
// blocks and frames, pooled over frames, scenes and partitions. One frame's
// blocks rarely separate the terms (within a scene rays, samples and skips
// grow together), so a per-frame refit can only scale them by one factor
// and keeps the calibration probes' proportions for good; blocks of many
// frames and shapes determine each term. The probes stay in the fit as pinned rows, a prior for what the
// history does not determine.
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "partition/cost_model.h"

namespace clvr {

/// One block's cast: its predicted work and what it took (kernel and
/// composite events plus the cast loop's own time), with its weight in the
/// fit (1 for a block of a frame of 10 ms or more of work, less for smaller
/// frames: frameWeight).
struct CastSample {
  double rays = 0.0, samples = 0.0, skipped = 0.0;
  double seconds = 0.0;
  double weight = 1.0;
  double hits = 0.0;  ///< predicted isosurface hits (iso mode)
};

/// The newest blocks the fit keeps, by weight (512 full blocks' worth, and
/// at most 2048 rows), and how many of one frame's blocks enter (evenly
/// spread over its cast order): a frame of 500 small blocks would otherwise
/// fill the history with one shape.
constexpr double kCastHistoryWeight = 512.0;
constexpr size_t kCastHistoryRows = 2048;
constexpr size_t kCastSamplesPerFrame = 32;

/// Appends at most `per_frame` of `frame` (every ceil(n / per_frame)-th, from
/// the first) to `history` and drops its oldest rows while their weights
/// sum to more than `cap_weight` or they number more than `cap_rows`: light
/// rows (small frames) take little of the history.
void appendCastSamples(std::vector<CastSample>& history, const std::vector<CastSample>& frame,
                       double cap_weight = kCastHistoryWeight, size_t cap_rows = kCastHistoryRows,
                       size_t per_frame = kCastSamplesPerFrame);

/// The probes' blocks priced by `probe`'s cast terms, each of weight 4: a
/// thick block (64x64 rays of 128 samples), a thin one over the same rays (8
/// samples), one empty but for a corner (128 skipped a ray) and a block of no
/// work (the per-block term alone). With no history the fit returns
/// `probe`'s terms.
std::vector<CastSample> probeCastSamples(const CostModel& probe);

/// The fits minimise the weighted squared log error, sum w log^2(pred /
/// seconds), by Gauss-Newton passes from the least squares of relative error
/// (its first pass). Relative error alone sits below the typical time under
/// multiplicative noise: for one term it is sum(1/y) / sum(1/y^2), the
/// median times exp(-1.5 sigma^2) for log-normal noise of sigma (13% short
/// at sigma = 0.3); on this machine's blocks it was 20-22% short in the
/// median, in core and out. The log error's fit of one term is the
/// geometric mean: over- and under-prediction by one factor weigh alike.
constexpr int kLogFitPasses = 8;

/// One Gauss-Newton pass's row: where the model predicts `predicted` for a
/// row that took `seconds`, the weighted linear least squares with this
/// target and weight (times the row's own) is the squared log error
/// linearised at the prediction, and `squared_error` is log^2(predicted /
/// seconds) (a prediction under a thousandth of the measurement, or none,
/// counted as that). With predicted = seconds it is the row of relative
/// error: target seconds, weight 1 / seconds^2.
struct LogErrorRow {
  double target = 0.0, weight = 0.0, squared_error = 0.0;
};
LogErrorRow logErrorRow(double seconds, double predicted);

/// Sets `c`'s block_s, ray_s, sample_s, skip_s and hit_s to the
/// non-negative fit, in squared log error (each row weighted by its
/// weight), of seconds = block_s + rays ray_s + samples sample_s + skipped
/// skip_s + hits hit_s over `rows`. Rows without hits (composite modes)
/// leave hit_s at 0.
/// False (c unchanged) when no non-negative set of terms fits.
bool fitCastTerms(const std::vector<CastSample>& rows, CostModel& c);

/// One frame as pipelinedSeconds sees it, from its blocks' measured reads
/// and casts: their serial sum, how much of it the ideal pipeline overlaps
/// (serial - ideal), and what the frame took (from its first block's set-up
/// to the image: not the partition's planning nor the program's load).
struct FrameSample {
  double serial = 0.0, possible = 0.0, seconds = 0.0;
  double weight = 1.0;  ///< as CastSample's
};

/// The newest frames the frame terms are fitted to, by weight, and at most
/// 256 of them.
constexpr double kFrameHistoryWeight = 64.0;
constexpr size_t kFrameHistoryRows = 256;

/// Appends `f` and drops the oldest frames as appendCastSamples does.
void appendFrameSample(std::vector<FrameSample>& history, const FrameSample& f,
                       double cap_weight = kFrameHistoryWeight, size_t cap_rows = kFrameHistoryRows);

/// A frame's weight in the histories: 1 for 10 ms or more of predicted
/// per-ray, per-sample and per-skip work (`variable_s`), in proportion
/// below. Small frames' blocks are mostly launch and hand-over: twenty
/// 64x64 demo renders at full weight took most of the history and raised
/// the next benchmark's median block error from 12/25/25% to 22/27/34%.
double frameWeight(double variable_s);

/// Sets `c`'s frame_s and overlap to the fit, in squared log error (times
/// each frame's weight), of seconds = frame_s + serial - overlap possible
/// over `frames`, with frame_s >= 0 and overlap in [0, 1]. Small frames (little to
/// overlap) fix frame_s, large ones the overlap: one frame alone determines
/// neither, and a running mean of each frame's own figure pulled the overlap
/// between 0 (small frames took longer than their blocks' sum) and 0.8.
/// False (c unchanged) unless two or more frames of different shares of
/// possible overlap determine both.
bool fitFrameTerms(const std::vector<FrameSample>& frames, CostModel& c);

/// The histories as JSON rows [rays, samples, skipped, seconds, weight,
/// hits] and back (rows of four numbers have weight 1, of four or five no
/// hits; rows that are not four to six non-negative numbers are dropped).
nlohmann::json castHistoryJson(const std::vector<CastSample>& history);
std::vector<CastSample> castHistoryFromJson(const nlohmann::json& j);
/// ... and [serial, possible, seconds, weight].
nlohmann::json frameHistoryJson(const std::vector<FrameSample>& history);
std::vector<FrameSample> frameHistoryFromJson(const nlohmann::json& j);

}  // namespace clvr
