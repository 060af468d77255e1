// The cost model's cast and frame terms fitted to histories of measured
// blocks and frames.
#include "partition/cost_history.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

namespace clvr {

namespace {

/// Drops the oldest rows while the rows weigh more than `cap_weight` or
/// number more than `cap_rows`.
template <class Row>
void dropOldest(std::vector<Row>& rows, double cap_weight, size_t cap_rows) {
  double total = 0.0;
  size_t keep = 0;  // the newest rows within both caps
  for (auto it = rows.rbegin(); it != rows.rend() && keep < cap_rows; ++it, ++keep) {
    if (total + it->weight > cap_weight && keep > 0) break;
    total += it->weight;
  }
  rows.erase(rows.begin(), rows.end() - std::ptrdiff_t(keep));
}

}  // namespace

void appendCastSamples(std::vector<CastSample>& history, const std::vector<CastSample>& frame, double cap_weight,
                       size_t cap_rows, size_t per_frame) {
  if (frame.empty() || per_frame == 0) return;
  const size_t stride = (frame.size() + per_frame - 1) / per_frame;
  for (size_t i = 0; i < frame.size(); i += stride) history.push_back(frame[i]);
  dropOldest(history, cap_weight, cap_rows);
}

double frameWeight(double variable_s) {
  constexpr double kFullWeightWork = 0.01;  // 10 ms of per-ray, per-sample and per-skip work
  return std::clamp(variable_s / kFullWeightWork, 0.0, 1.0);
}

std::vector<CastSample> probeCastSamples(const CostModel& probe) {
  // The calibration's scenes (cost_calibration.cpp): 64x64 rays at step 0.5
  // through 64 voxels of depth, through 4, and through 64 voxels empty but
  // for a corner cell.
  const double rays = 64.0 * 64.0;
  std::vector<CastSample> rows = {{rays, rays * 128.0, 0.0}, {rays, rays * 8.0, 0.0}, {rays, 0.0, rays * 128.0},
                                  {0.0, 0.0, 0.0}};
  for (CastSample& r : rows) {
    r.seconds = probe.block_s + r.rays * probe.ray_s + r.samples * probe.sample_s + r.skipped * probe.skip_s;
    r.weight = 4.0;
  }
  return rows;
}

namespace {

constexpr int kTerms = 5;

std::array<double, kTerms> columns(const CastSample& r) { return {1.0, r.rays, r.samples, r.skipped, r.hits}; }

/// Solves the k x k system a x = b in place (Gaussian elimination, partial
/// pivoting); false when a pivot is negligible (the chosen terms are not
/// determined).
bool solve(std::array<std::array<double, kTerms>, kTerms>& a, std::array<double, kTerms>& b, int k) {
  for (int col = 0; col < k; ++col) {
    int piv = col;
    for (int r = col + 1; r < k; ++r)
      if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
    if (!(std::abs(a[piv][col]) > 1e-12)) return false;
    std::swap(a[piv], a[col]);
    std::swap(b[piv], b[col]);
    for (int r = col + 1; r < k; ++r) {
      const double f = a[r][col] / a[col][col];
      for (int c = col; c < k; ++c) a[r][c] -= f * a[col][c];
      b[r] -= f * b[col];
    }
  }
  for (int r = k - 1; r >= 0; --r) {
    for (int c = r + 1; c < k; ++c) b[r] -= a[r][c] * b[c];
    b[r] /= a[r][r];
  }
  return true;
}

double predicted(const std::array<double, kTerms>& t, const CastSample& r) {
  const auto x = columns(r);
  double p = 0.0;
  for (int j = 0; j < kTerms; ++j) p += t[j] * x[j];
  return p;
}

/// The weighted least squares of targets ~ columns(rows), as its normal
/// equations over the scaled columns (gram = X'WX, moment = X'Wt) and
/// sum(w t^2): one pass over the rows serves every subset of terms.
struct NormalEquations {
  std::array<std::array<double, kTerms>, kTerms> gram{};
  std::array<double, kTerms> moment{};
  double targets2 = 0.0;
};

NormalEquations normalEquations(const std::vector<const CastSample*>& rows, const std::vector<double>& targets,
                                const std::vector<double>& weights, const std::array<double, kTerms>& scale) {
  NormalEquations n;
  for (size_t i = 0; i < rows.size(); ++i) {
    auto x = columns(*rows[i]);
    for (int j = 0; j < kTerms; ++j) x[j] = scale[j] > 0.0 ? x[j] / scale[j] : 0.0;
    for (int p = 0; p < kTerms; ++p) {
      n.moment[p] += weights[i] * x[p] * targets[i];
      for (int q = 0; q < kTerms; ++q) n.gram[p][q] += weights[i] * x[p] * x[q];
    }
    n.targets2 += weights[i] * targets[i] * targets[i];
  }
  return n;
}

/// The non-negative least-squares fit from its normal equations: the
/// least-squares fit on every subset of the terms (the others held at
/// zero), the best of those whose terms are all non-negative. Exact, and 31
/// small solves. Empty when no subset is determined and non-negative.
std::optional<std::array<double, kTerms>> nonNegativeFit(const NormalEquations& n,
                                                         const std::array<double, kTerms>& scale) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<std::array<double, kTerms>> fit;
  for (int mask = 1; mask < (1 << kTerms); ++mask) {
    std::array<int, kTerms> term{};
    int k = 0;
    bool usable = true;
    for (int j = 0; j < kTerms; ++j)
      if (mask & (1 << j)) usable &= scale[j] > 0.0, term[k++] = j;
    if (!usable) continue;
    std::array<std::array<double, kTerms>, kTerms> a{};
    std::array<double, kTerms> b{};
    for (int p = 0; p < k; ++p) {
      b[p] = n.moment[term[p]];
      for (int q = 0; q < k; ++q) a[p][q] = n.gram[term[p]][term[q]];
    }
    if (!solve(a, b, k)) continue;
    bool feasible = true;
    for (int p = 0; p < k; ++p) feasible &= std::isfinite(b[p]) && b[p] >= 0.0;
    if (!feasible) continue;
    // The weighted sum of squares at the subset's solution x: sum(w t^2) -
    // x'moment (the normal equations make x'Gx = x'moment).
    double residual = n.targets2;
    for (int p = 0; p < k; ++p) residual -= b[p] * n.moment[term[p]];
    if (residual < best) {
      best = residual;
      std::array<double, kTerms> t{};
      for (int p = 0; p < k; ++p) t[term[p]] = b[p] / scale[term[p]];
      fit = t;
    }
  }
  return fit;
}

}  // namespace

LogErrorRow logErrorRow(double seconds, double predicted) {
  // Linearised at the prediction p, log(p') ~ log(p) + (p' - p) / p, so
  // (log p' - log y)^2 ~ (p' - p (1 + log(y / p)))^2 / p^2. A prediction of
  // under a thousandth of the measurement (or none) counts as that.
  const double p = std::max(predicted, 1e-3 * seconds), log_ratio = std::log(seconds / p);
  return {p * (1.0 + log_ratio), 1.0 / (p * p), log_ratio * log_ratio};
}

namespace {

/// Gauss-Newton on the squared log error over `rows` (each with its seconds
/// and weight): solve(at) is the weighted linear least squares whose rows'
/// targets and weights are `at`'s (times the rows' own weights), the log
/// error linearised at the last pass's prediction (the first pass at the
/// measurements: relative error); predict(terms, row) is the model. A pass
/// is kept while the error falls; the passes stop when the terms stop
/// moving (Gauss-Newton's error is then the square of its last step).
template <size_t N, class Row, class Solve, class Predict>
std::optional<std::array<double, N>> logErrorFit(const std::vector<const Row*>& rows, Solve solve, Predict predict) {
  std::vector<LogErrorRow> at(rows.size()), next_at(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) at[i] = logErrorRow(rows[i]->seconds, rows[i]->seconds);
  std::optional<std::array<double, N>> fit;
  double error = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < kLogFitPasses; ++pass) {
    const std::optional<std::array<double, N>> next = solve(at);
    if (!next) break;
    double e = 0.0;
    for (size_t i = 0; i < rows.size(); ++i) {
      next_at[i] = logErrorRow(rows[i]->seconds, predict(*next, *rows[i]));
      e += rows[i]->weight * next_at[i].squared_error;
    }
    if (!(e < error)) break;  // converged (or a step that does not help)
    bool moved = !fit;
    for (size_t j = 0; fit && j < N; ++j) moved |= std::abs((*next)[j] - (*fit)[j]) > 1e-9 * (*next)[j];
    fit = next, error = e;
    at.swap(next_at);
    if (!moved) break;
  }
  return fit;
}

}  // namespace

bool fitCastTerms(const std::vector<CastSample>& all, CostModel& c) {
  std::vector<const CastSample*> rows;
  for (const CastSample& r : all)
    if (r.seconds > 0.0 && r.weight > 0.0) rows.push_back(&r);
  // Columns scaled to unit norm in relative error, so one pivot threshold
  // suits terms of 1e-4 s per block and 1e-9 s per sample alike.
  std::array<double, kTerms> scale{};
  for (const CastSample* r : rows) {
    const auto x = columns(*r);
    for (int j = 0; j < kTerms; ++j) scale[j] += r->weight * x[j] * x[j] / (r->seconds * r->seconds);
  }
  for (double& s : scale) s = s > 0.0 ? std::sqrt(s) : 0.0;
  std::vector<double> targets(rows.size()), weights(rows.size());
  const auto fit = logErrorFit<kTerms>(
      rows,
      [&](const std::vector<LogErrorRow>& at) {
        for (size_t i = 0; i < rows.size(); ++i) targets[i] = at[i].target, weights[i] = rows[i]->weight * at[i].weight;
        return nonNegativeFit(normalEquations(rows, targets, weights, scale), scale);
      },
      [](const std::array<double, kTerms>& t, const CastSample& r) { return predicted(t, r); });
  if (!fit) return false;
  c.block_s = (*fit)[0], c.ray_s = (*fit)[1], c.sample_s = (*fit)[2], c.skip_s = (*fit)[3], c.hit_s = (*fit)[4];
  return true;
}

void appendFrameSample(std::vector<FrameSample>& history, const FrameSample& f, double cap_weight,
                       size_t cap_rows) {
  history.push_back(f);
  dropOldest(history, cap_weight, cap_rows);
}

namespace {

/// The least squares of r_i ~ frame_s - overlap possible_i, weighted w_i,
/// over the box frame_s >= 0, 0 <= overlap <= 1: a convex quadratic, so its
/// minimum is the free one or lies on an edge (frame_s = 0, overlap = 0 or
/// overlap = 1), each a 1D fit. Empty unless frames of different shares of
/// possible overlap determine both terms.
std::optional<std::array<double, 2>> boxedFrameFit(const std::vector<const FrameSample*>& frames,
                                                  const std::vector<double>& r, const std::vector<double>& w) {
  double W = 0, Sp = 0, Spp = 0, Sr = 0, Spr = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const double p = frames[i]->possible;
    W += w[i], Sp += w[i] * p, Spp += w[i] * p * p, Sr += w[i] * r[i], Spr += w[i] * p * r[i];
  }
  const double det = W * Spp - Sp * Sp;
  if (frames.size() < 2 || !(det > 1e-9 * W * Spp)) return std::nullopt;
  const auto residual = [&](double fs, double ov) {
    double e = 0.0;
    for (size_t i = 0; i < frames.size(); ++i) e += w[i] * std::pow(fs - ov * frames[i]->possible - r[i], 2);
    return e;
  };
  // The free fit: frame_s = a, overlap = -k for the line r = a + k p.
  const double k = (W * Spr - Sp * Sr) / det, a = (Sr - k * Sp) / W;
  std::vector<std::pair<double, double>> candidates = {
      {0.0, std::clamp(-Spr / Spp, 0.0, 1.0)},            // frame_s = 0
      {std::max(0.0, Sr / W), 0.0},                        // overlap = 0
      {std::max(0.0, (Sr + Sp) / W), 1.0}};                // overlap = 1
  if (a >= 0.0 && -k >= 0.0 && -k <= 1.0) candidates.push_back({a, -k});
  double best = std::numeric_limits<double>::infinity();
  std::optional<std::array<double, 2>> fit;  // frame_s, overlap
  for (const auto& [fs, ov] : candidates) {
    const double e = residual(fs, ov);
    if (e < best) best = e, fit = std::array<double, 2>{fs, ov};
  }
  return fit;
}

}  // namespace

bool fitFrameTerms(const std::vector<FrameSample>& all, CostModel& c) {
  std::vector<const FrameSample*> frames;
  for (const FrameSample& f : all)
    if (f.seconds > 0.0 && f.serial > 0.0 && f.possible >= 0.0 && f.weight > 0.0) frames.push_back(&f);
  // seconds - serial = frame_s - overlap possible, in log error as the cast terms.
  std::vector<double> r(frames.size()), w(frames.size());
  const auto fit = logErrorFit<2>(
      frames,
      [&](const std::vector<LogErrorRow>& at) {
        for (size_t i = 0; i < frames.size(); ++i)
          r[i] = at[i].target - frames[i]->serial, w[i] = frames[i]->weight * at[i].weight;
        return boxedFrameFit(frames, r, w);
      },
      [](const std::array<double, 2>& t, const FrameSample& f) { return t[0] + f.serial - t[1] * f.possible; });
  if (!fit) return false;
  c.frame_s = (*fit)[0], c.overlap = (*fit)[1];
  return true;
}

namespace {

/// The rows of `j` that are `width` non-negative numbers, or up to
/// tail.size() fewer (a history written before its last columns, weights
/// and hits, existed): the missing columns take tail's last values.
std::vector<std::vector<double>> numberRows(const nlohmann::json& j, size_t width, const std::vector<double>& tail) {
  std::vector<std::vector<double>> rows;
  if (!j.is_array()) return rows;
  for (const nlohmann::json& r : j) {
    if (!r.is_array() || r.size() > width || r.size() + tail.size() < width) continue;
    std::vector<double> v;
    for (const nlohmann::json& x : r)
      if (x.is_number() && x.get<double>() >= 0.0) v.push_back(x.get<double>());
    if (v.size() != r.size()) continue;
    while (v.size() < width) v.push_back(tail[tail.size() - (width - v.size())]);
    rows.push_back(v);
  }
  return rows;
}

}  // namespace

nlohmann::json castHistoryJson(const std::vector<CastSample>& history) {
  nlohmann::json rows = nlohmann::json::array();
  for (const CastSample& r : history) rows.push_back({r.rays, r.samples, r.skipped, r.seconds, r.weight, r.hits});
  return rows;
}

std::vector<CastSample> castHistoryFromJson(const nlohmann::json& j) {
  std::vector<CastSample> rows;
  for (const auto& v : numberRows(j, 6, {1.0, 0.0})) rows.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
  return rows;
}

nlohmann::json frameHistoryJson(const std::vector<FrameSample>& history) {
  nlohmann::json rows = nlohmann::json::array();
  for (const FrameSample& f : history) rows.push_back({f.serial, f.possible, f.seconds, f.weight});
  return rows;
}

std::vector<FrameSample> frameHistoryFromJson(const nlohmann::json& j) {
  std::vector<FrameSample> rows;
  for (const auto& v : numberRows(j, 4, {1.0})) rows.push_back({v[0], v[1], v[2], v[3]});
  return rows;
}

}  // namespace clvr
