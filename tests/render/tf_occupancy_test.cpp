// TfTable::transparentOver answers from prefix counts; these tests hold it to
// the linear scan it replaced (transparentOverByScan, the reference) over random
// tables and intervals, plain and pre-integrated, and check that a
// pre-integrated range it calls transparent has only zero-opacity entries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "render/scene/preintegration.h"
#include "render/scene/transfer_function.h"

namespace clvr {
namespace {

// A transfer function over [0, 1000] with runs of zero opacity between
// opaque islands (points of equal value make steps), so intervals land on
// both answers.
TransferFunction randomTf(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TransferFunction tf;
  double v = 0.0;
  tf.points.push_back({0.0, 0, 0, 0, 0});
  while (v < 1000.0) {
    v = std::min(1000.0, v + 1.0 + u(rng) * 150.0);
    const double a = u(rng) < 0.6 ? 0.0 : u(rng) * 0.5;
    tf.points.push_back({v, u(rng), u(rng), u(rng), a});
    if (u(rng) < 0.3 && v < 1000.0) tf.points.push_back({v, 0, 0, 0, 0});  // a step down
  }
  tf.unit_distance = 0.5 + u(rng);
  return tf;
}

// Interval ends: mostly inside the table, some outside it, some NaN or
// infinite, some reversed (lo > hi).
double randomValue(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = u(rng);
  if (r < 0.02) return std::numeric_limits<double>::quiet_NaN();
  if (r < 0.04) return r < 0.03 ? INFINITY : -INFINITY;
  return -100.0 + u(rng) * 1200.0;
}

void expectSameAsScan(const TfTable& t, std::mt19937& rng, int intervals, int* transparent) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < intervals; ++k) {
    double lo = randomValue(rng), hi = randomValue(rng);
    if (u(rng) < 0.8 && lo > hi) std::swap(lo, hi);
    if (u(rng) < 0.3 && std::isfinite(lo)) hi = lo + u(rng) * 5.0;  // narrow, like a macro-cell
    const bool expect = transparentOverByScan(t, lo, hi);
    ASSERT_EQ(t.transparentOver(lo, hi), expect) << "[" << lo << ", " << hi << "]";
    *transparent += expect;
  }
}

TEST(TfOccupancy, PrefixCountsAnswerLikeTheScanOnPlainTables) {
  std::mt19937 rng(11);
  int transparent = 0, total = 0;
  for (int table = 0; table < 60; ++table) {
    const TransferFunction tf = randomTf(rng);
    const int size = table % 3 == 0 ? 4096 : 2 + int(rng() % 300);
    expectSameAsScan(buildTfTable(tf, 0.5, size), rng, 2000, &transparent);
    total += 2000;
  }
  // Both answers were exercised, not just one.
  EXPECT_GT(transparent, total / 20);
  EXPECT_LT(transparent, total - total / 20);
}

TEST(TfOccupancy, PrefixCountsAnswerLikeTheScanOnPreintegratedTables) {
  std::mt19937 rng(12);
  int transparent = 0, total = 0;
  for (int table = 0; table < 12; ++table) {
    const TransferFunction tf = randomTf(rng);
    expectSameAsScan(buildPreintTable(tf, 0.5, 2 + int(rng() % 90)), rng, 2000, &transparent);
    total += 2000;
  }
  EXPECT_GT(transparent, total / 20);
  EXPECT_LT(transparent, total - total / 20);
}

TEST(TfOccupancy, SinglePointTablesAnswerByTheirOnlyValue) {
  TransferFunction clear, opaque;
  clear.points = {{5.0, 1, 1, 1, 0.0}};
  opaque.points = {{5.0, 1, 1, 1, 0.3}};
  for (const bool pre : {false, true}) {
    const TfTable c = pre ? buildPreintTable(clear, 0.5, 16) : buildTfTable(clear, 0.5, 16);
    const TfTable o = pre ? buildPreintTable(opaque, 0.5, 16) : buildTfTable(opaque, 0.5, 16);
    EXPECT_TRUE(c.transparentOver(-1e9, 1e9));
    EXPECT_FALSE(o.transparentOver(5.0, 5.0));
    EXPECT_FALSE(o.transparentOver(-INFINITY, INFINITY));
  }
}

TEST(TfOccupancy, PreintegratedTransparentRangesHoldOnlyZeroEntries) {
  // Consistency of the pre-integrated answer with the table the kernel
  // reads: for every range called transparent, every (front, back) pair of
  // entries the range's samples can look up has zero opacity.
  std::mt19937 rng(13);
  for (int table = 0; table < 8; ++table) {
    const TfTable t = buildPreintTable(randomTf(rng), 0.5, 48);
    const double per = 1.0 / double(t.scale);
    for (int i0 = 0; i0 < t.size; ++i0)
      for (int i1 = i0; i1 < std::min(t.size, i0 + 12); ++i1) {
        const double vlo = double(t.lo) + (i0 + 0.25) * per, vhi = double(t.lo) + (i1 - 0.25) * per;
        if (vhi < vlo) continue;
        // Entries the values [vlo, vhi] reach by interpolation.
        const int a = int(std::floor((vlo - t.lo) * t.scale)), b = std::min(t.size - 1, int(std::ceil((vhi - t.lo) * t.scale)));
        bool any = false;
        for (int f = a; f <= b; ++f)
          for (int k = a; k <= b; ++k) any = any || t.entries[size_t(k) * size_t(t.size) + size_t(f)].w != 0.0f;
        if (t.transparentOver(vlo, vhi)) {
          ASSERT_FALSE(any) << i0 << " " << i1;
        }
      }
  }
}

}  // namespace
}  // namespace clvr
