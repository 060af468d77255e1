// Brick transparency from value ranges.
#include "partition/empty_space.h"

#include <algorithm>
#include <cmath>

#include "render/scene/shading.h"
#include "store/cell_ranges.h"
#include "store/memory_source.h"

namespace clvr {

bool brickTransparent(const BrickInfo& b, const TfTable& table) {
  return b.has_range && table.transparentOver(b.vmin, b.vmax);
}

std::vector<uint8_t> transparentBricks(const BrickSource& src, const TfTable& table) {
  std::vector<uint8_t> out(size_t(src.brickCount()));
  for (int64_t i = 0; i < src.brickCount(); ++i) out[size_t(i)] = brickTransparent(src.brick(i), table);
  return out;
}

namespace {

/// The fraction of each brick's macro-cells whose range (lo, hi) `keep`
/// keeps: 0 for `empty` bricks, `unknown` where the ranges are not at hand.
template <typename Keep>
std::vector<float> keptCellFraction(const BrickSource& src, const std::vector<uint8_t>& empty, const Keep& keep,
                                    float unknown = 1.0f) {
  std::vector<float> f(size_t(src.brickCount()), unknown);
  const bool in_memory = dynamic_cast<const MemorySource*>(&src) != nullptr;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    if (size_t(i) < empty.size() && empty[size_t(i)]) {
      f[size_t(i)] = 0.0f;
      continue;
    }
    // In memory the ranges cost one pass the renderer would make anyway (it
    // keeps them); elsewhere they would cost a read of the brick.
    if (!src.cellRangesReady(i) && !in_memory) continue;
    const MacroRanges r = src.cellRanges(i);
    size_t kept = 0;
    for (size_t c = 0; c < r.lo.size(); ++c) kept += keep(r.lo[c], r.hi[c]);
    if (!r.lo.empty()) f[size_t(i)] = float(double(kept) / double(r.lo.size()));
  }
  return f;
}

/// Whether a macro-cell of range (lo, hi) may hold `iso` (rangeExcludesIso).
struct MayHoldIso {
  double iso;
  bool operator()(float lo, float hi) const { return !rangeExcludesIso(lo, hi, iso); }
};

}  // namespace

std::vector<float> brickOccupancy(const BrickSource& src, const std::vector<uint8_t>& empty, const TfTable& table) {
  return keptCellFraction(src, empty,
                          [&table](float lo, float hi) { return lo <= hi && !table.transparentOver(lo, hi); });
}

std::vector<float> brickIsoOccupancy(const BrickSource& src, const std::vector<uint8_t>& empty, double iso) {
  return keptCellFraction(src, empty, MayHoldIso{iso});
}

double macroCellChord(const glm::dvec3& spacing) {
  const glm::dvec3 e = double(kMacroCell) * spacing;
  return 2.0 * e.x * e.y * e.z / (e.x * e.y + e.y * e.z + e.z * e.x);
}

std::vector<float> brickIsoExtinction(const BrickSource& src, const std::vector<uint8_t>& empty, double iso) {
  const double per_world = -std::log(kIsoCellPass) / macroCellChord(src.info().spacing);
  std::vector<float> f = keptCellFraction(src, empty, MayHoldIso{iso}, 0.0f);
  for (float& x : f) x = float(double(x) * per_world);
  return f;
}

void brickIsoSides(const BrickSource& src, const std::vector<uint8_t>& empty, double iso, std::vector<float>* above,
                   std::vector<float>* below) {
  *above = keptCellFraction(src, empty, [iso](float lo, float hi) { return lo <= hi && double(lo) > iso; }, -1.0f);
  *below = keptCellFraction(src, empty, [iso](float lo, float hi) { return lo <= hi && double(hi) < iso; }, -1.0f);
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    if ((*above)[size_t(i)] >= 0.0f) continue;
    const BrickInfo& b = src.brick(i);
    (*above)[size_t(i)] = b.has_range && double(b.vmin) > iso ? 1.0f : 0.0f;
    (*below)[size_t(i)] = b.has_range && double(b.vmax) < iso ? 1.0f : 0.0f;
  }
}

namespace {

/// The integral of the transfer function's extinction over values, tabulated
/// so that the mean over any range is two lookups.
class ExtinctionIntegral {
 public:
  explicit ExtinctionIntegral(const TransferFunction& tf) : lo_(tf.lo()), hi_(tf.hi()) {
    const auto sigma = [&](double v) {
      const double a = std::clamp(tf.evaluate(v)[3], 0.0, 1.0 - 1e-6);
      return -std::log1p(-a) / tf.unit_distance;
    };
    sigma_lo_ = sigma(lo_);
    sigma_hi_ = sigma(hi_);
    prefix_.assign(kEntries + 1, 0.0);
    width_ = hi_ > lo_ ? (hi_ - lo_) / kEntries : 0.0;
    for (int i = 0; i < kEntries; ++i) prefix_[i + 1] = prefix_[i] + sigma(lo_ + (i + 0.5) * width_) * width_;
  }
  /// Mean extinction over [a, b] (values outside the points take the end values).
  double mean(double a, double b) const {
    if (!(b > a)) return at(a);
    return (integral(b) - integral(a)) / (b - a);
  }

 private:
  static constexpr int kEntries = 1024;
  double at(double v) const {
    if (!(width_ > 0.0) || v <= lo_) return sigma_lo_;
    if (v >= hi_) return sigma_hi_;
    const int i = std::min(kEntries - 1, int((v - lo_) / width_));
    return (prefix_[i + 1] - prefix_[i]) / width_;
  }
  double integral(double v) const {
    if (!(width_ > 0.0)) return v * sigma_lo_;
    if (v <= lo_) return (v - lo_) * sigma_lo_;
    if (v >= hi_) return prefix_.back() + (v - hi_) * sigma_hi_;
    const double x = (v - lo_) / width_;
    const int i = std::min(kEntries - 1, int(x));
    return prefix_[i] + (x - i) * (prefix_[i + 1] - prefix_[i]);
  }
  double lo_, hi_, width_ = 0.0, sigma_lo_ = 0.0, sigma_hi_ = 0.0;
  std::vector<double> prefix_;
};

}  // namespace

std::vector<float> brickExtinction(const BrickSource& src, const std::vector<uint8_t>& empty,
                                   const TransferFunction& tf) {
  std::vector<float> out(size_t(src.brickCount()), 0.0f);
  if (tf.points.empty()) return out;
  const ExtinctionIntegral sigma(tf);
  const bool in_memory = dynamic_cast<const MemorySource*>(&src) != nullptr;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    if (size_t(i) < empty.size() && empty[size_t(i)]) continue;
    const BrickInfo& b = src.brick(i);
    if (src.cellRangesReady(i) || in_memory) {
      const MacroRanges r = src.cellRanges(i);
      double sum = 0.0;
      for (size_t c = 0; c < r.lo.size(); ++c)
        if (r.lo[c] <= r.hi[c]) sum += sigma.mean(r.lo[c], r.hi[c]);
      if (!r.lo.empty()) {
        out[size_t(i)] = float(sum / double(r.lo.size()));
        continue;
      }
    }
    if (b.has_range) out[size_t(i)] = float(sigma.mean(b.vmin, b.vmax));
  }
  return out;
}

}  // namespace clvr
