// The cost model's cast and frame terms fitted to histories of measured
// blocks and frames.
#include "partition/cost_history.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

constexpr int kTerms = 4;

std::array<double, kTerms> columns(const CastSample& r) { return {1.0, r.rays, r.samples, r.skipped}; }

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

}  // namespace

bool fitCastTerms(const std::vector<CastSample>& all, CostModel& c) {
  // The rows that count, each with its weight in relative error.
  std::vector<std::pair<const CastSample*, double>> rows;
  for (const CastSample& r : all)
    if (r.seconds > 0.0 && r.weight > 0.0) rows.push_back({&r, r.weight / (r.seconds * r.seconds)});
  // Columns scaled to unit weighted norm, so one pivot threshold suits terms
  // of 1e-4 s per block and 1e-9 s per sample alike.
  std::array<double, kTerms> scale{};
  for (const auto& [r, w] : rows) {
    const auto x = columns(*r);
    for (int j = 0; j < kTerms; ++j) scale[j] += w * x[j] * x[j];
  }
  for (double& s : scale) s = s > 0.0 ? std::sqrt(s) : 0.0;
  // Non-negative least squares with four unknowns: the least-squares fit on
  // every subset of the terms (the others held at zero), the best of those
  // whose terms are all non-negative. Exact, and 15 small solves.
  double best = std::numeric_limits<double>::infinity();
  std::array<double, kTerms> fit{};
  for (int mask = 1; mask < (1 << kTerms); ++mask) {
    std::array<int, kTerms> term{};
    int k = 0;
    bool usable = true;
    for (int j = 0; j < kTerms; ++j)
      if (mask & (1 << j)) usable &= scale[j] > 0.0, term[k++] = j;
    if (!usable) continue;
    std::array<std::array<double, kTerms>, kTerms> a{};
    std::array<double, kTerms> b{};
    for (const auto& [r, w] : rows) {
      const auto x = columns(*r);
      for (int p = 0; p < k; ++p) {
        const double xp = x[term[p]] / scale[term[p]];
        b[p] += w * xp * r->seconds;
        for (int q = 0; q < k; ++q) a[p][q] += w * xp * x[term[q]] / scale[term[q]];
      }
    }
    if (!solve(a, b, k)) continue;
    std::array<double, kTerms> t{};
    bool feasible = true;
    for (int p = 0; p < k; ++p) feasible &= std::isfinite(b[p]) && b[p] >= 0.0, t[term[p]] = b[p] / scale[term[p]];
    if (!feasible) continue;
    double residual = 0.0;  // sum of weight x (relative error)^2
    for (const auto& [r, w] : rows) {
      const auto x = columns(*r);
      double pred = 0.0;
      for (int j = 0; j < kTerms; ++j) pred += t[j] * x[j];
      residual += w * (pred - r->seconds) * (pred - r->seconds);
    }
    if (residual < best) best = residual, fit = t;
  }
  if (!std::isfinite(best)) return false;
  c.block_s = fit[0], c.ray_s = fit[1], c.sample_s = fit[2], c.skip_s = fit[3];
  return true;
}

void appendFrameSample(std::vector<FrameSample>& history, const FrameSample& f, double cap_weight,
                       size_t cap_rows) {
  history.push_back(f);
  dropOldest(history, cap_weight, cap_rows);
}

bool fitFrameTerms(const std::vector<FrameSample>& frames, CostModel& c) {
  // seconds - serial = frame_s - overlap possible: a line in `possible`,
  // weighted 1 / seconds^2. The objective is a convex quadratic over the box
  // frame_s >= 0, 0 <= overlap <= 1, so its minimum is the free one or lies
  // on an edge (frame_s = 0, overlap = 0 or overlap = 1), each a 1D fit.
  double W = 0, Sp = 0, Spp = 0, Sr = 0, Spr = 0;
  int n = 0;
  const auto usable = [](const FrameSample& f) {
    return f.seconds > 0.0 && f.serial > 0.0 && f.possible >= 0.0 && f.weight > 0.0;
  };
  for (const FrameSample& f : frames) {
    if (!usable(f)) continue;
    const double w = f.weight / (f.seconds * f.seconds), r = f.seconds - f.serial;
    W += w, Sp += w * f.possible, Spp += w * f.possible * f.possible, Sr += w * r, Spr += w * f.possible * r;
    ++n;
  }
  const double det = W * Spp - Sp * Sp;
  if (n < 2 || !(det > 1e-9 * W * Spp)) return false;
  const auto residual = [&](double fs, double ov) {
    double e = 0.0;
    for (const FrameSample& f : frames)
      if (usable(f)) e += f.weight * std::pow((fs + f.serial - ov * f.possible - f.seconds) / f.seconds, 2);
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
  for (const auto& [fs, ov] : candidates) {
    const double e = residual(fs, ov);
    if (e < best) best = e, c.frame_s = fs, c.overlap = ov;
  }
  return std::isfinite(best);
}

namespace {

/// The rows of `j` that are `width` non-negative numbers, or `width` - 1 (a
/// history written before rows had weights: weight 1 is appended).
std::vector<std::vector<double>> numberRows(const nlohmann::json& j, size_t width) {
  std::vector<std::vector<double>> rows;
  if (!j.is_array()) return rows;
  for (const nlohmann::json& r : j) {
    if (!r.is_array() || (r.size() != width && r.size() != width - 1)) continue;
    std::vector<double> v;
    for (const nlohmann::json& x : r)
      if (x.is_number() && x.get<double>() >= 0.0) v.push_back(x.get<double>());
    if (v.size() != r.size()) continue;
    if (v.size() == width - 1) v.push_back(1.0);
    rows.push_back(v);
  }
  return rows;
}

}  // namespace

nlohmann::json castHistoryJson(const std::vector<CastSample>& history) {
  nlohmann::json rows = nlohmann::json::array();
  for (const CastSample& r : history) rows.push_back({r.rays, r.samples, r.skipped, r.seconds, r.weight});
  return rows;
}

std::vector<CastSample> castHistoryFromJson(const nlohmann::json& j) {
  std::vector<CastSample> rows;
  for (const auto& v : numberRows(j, 5)) rows.push_back({v[0], v[1], v[2], v[3], v[4]});
  return rows;
}

nlohmann::json frameHistoryJson(const std::vector<FrameSample>& history) {
  nlohmann::json rows = nlohmann::json::array();
  for (const FrameSample& f : history) rows.push_back({f.serial, f.possible, f.seconds, f.weight});
  return rows;
}

std::vector<FrameSample> frameHistoryFromJson(const nlohmann::json& j) {
  std::vector<FrameSample> rows;
  for (const auto& v : numberRows(j, 4)) rows.push_back({v[0], v[1], v[2], v[3]});
  return rows;
}

}  // namespace clvr
