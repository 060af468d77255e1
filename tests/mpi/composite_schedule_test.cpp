// The compositing schedules without MPI: each scheme's rounds, run in one
// process on random partial images, give exactly the sequential front-to-
// back 'over' of the ranks in visibility order, for any P and any order;
// only overlapping pixels move; and the projections' accumulators merge as
// the kernels merge blocks, in any order.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "mpi/composite_schedule.h"
#include "mpi/tile_merge.h"
#include "util/error.h"

namespace clvr {
namespace {

// A random premultiplied partial image over a random rectangle of a W x H frame.
Tile randomTile(std::mt19937& rng, int W, int H, bool empty) {
  std::uniform_int_distribution<int> x(0, W - 1), y(0, H - 1);
  PixelRect r;
  if (!empty) {
    const int x0 = x(rng), y0 = y(rng);
    r = {x0, y0, std::uniform_int_distribution<int>(1, W - x0)(rng), std::uniform_int_distribution<int>(1, H - y0)(rng)};
  }
  Tile t{r, std::vector<float>(size_t(r.pixels()) * 4)};
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (size_t i = 0; i < t.rgba.size(); i += 4) {
    const float a = u(rng);
    for (int c = 0; c < 3; ++c) t.rgba[i + size_t(c)] = a * u(rng);
    t.rgba[i + 3] = a;
  }
  return t;
}

// The reference: every rank's frame merged one after another in `order`.
ImageRGBA sequential(const std::vector<Tile>& tiles, const std::vector<int>& order, MergeRule rule, int W, int H) {
  Tile acc = blankTile({0, 0, W, H}, rule);
  for (const int r : order) mergeBehind(rule, acc, tiles[size_t(r)].rect, tiles[size_t(r)].rgba.data());
  ImageRGBA img(W, H);
  pasteTile(acc, img);
  return img;
}

TEST(CompositeSchedule, EverySchemeEqualsSequentialOverInVisibilityOrder) {
  const int W = 37, H = 23;
  std::mt19937 rng(7);
  float worst = 0.0f;
  for (int p = 1; p <= 12; ++p)
    for (const CompositeScheme s : {CompositeScheme::BinarySwap, CompositeScheme::RadixK, CompositeScheme::DirectSend}) {
      if (s == CompositeScheme::BinarySwap && (p & (p - 1))) continue;
      for (int trial = 0; trial < 3; ++trial) {
        std::vector<Tile> tiles;
        std::vector<PixelRect> fp;
        for (int r = 0; r < p; ++r) {
          tiles.push_back(randomTile(rng, W, H, r % 5 == 4));
          fp.push_back(tiles.back().rect);
        }
        std::vector<int> order(static_cast<size_t>(p));
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), rng);
        const CompositeSchedule sch = planComposite(W, H, order, fp, schemeFactors(s, p));
        const ImageRGBA got = compositeInMemory(sch, tiles, MergeRule::Over, W, H);
        const float d = maxAbsDifference(got, sequential(tiles, order, MergeRule::Over, W, H));
        worst = std::max(worst, d);
        ASSERT_LE(d, 1e-6f) << compositeSchemeName(s) << " on " << p << " ranks";
      }
    }
  std::printf("  largest difference from sequential over: %.3g\n", double(worst));
}

TEST(CompositeSchedule, ProjectionsMergeTheirAccumulatorsInAnyOrder) {
  // mip, minip and average frames hold (v, n, 0, 0) per pixel
  // (kernels/shared/projection.h): whatever the order and scheme, the result
  // is max / min / sum of v and the sum of n over the ranks covering a pixel,
  // computed here pixel by pixel; a pixel no rank covers has n = 0: no sample.
  const int W = 16, H = 12;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  for (const MergeRule rule : {MergeRule::Max, MergeRule::Min, MergeRule::SumCount})
    for (const CompositeScheme scheme : {CompositeScheme::RadixK, CompositeScheme::DirectSend}) {
      std::vector<Tile> tiles;
      std::vector<PixelRect> fp;
      for (int r = 0; r < 6; ++r) {
        Tile t = randomTile(rng, W, H, r == 5);
        for (size_t i = 0; i < t.rgba.size(); i += 4) {
          t.rgba[i] = u(rng);
          t.rgba[i + 1] = float(rng() % 4);  // samples along this rank's part of the ray
          t.rgba[i + 2] = t.rgba[i + 3] = 0.0f;
        }
        tiles.push_back(t);
        fp.push_back(t.rect);
      }
      const CompositeSchedule sch = planComposite(W, H, {3, 1, 0, 5, 2, 4}, fp, schemeFactors(scheme, 6));
      const ImageRGBA got = compositeInMemory(sch, tiles, rule, W, H);
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          float v = 0.0f, n = 0.0f;
          bool any = false;
          for (const Tile& t : tiles) {
            const PixelRect& r = t.rect;
            if (x < r.x0 || y < r.y0 || x >= r.x0 + r.w || y >= r.y0 + r.h) continue;
            const float* p = &t.rgba[(size_t(y - r.y0) * size_t(r.w) + size_t(x - r.x0)) * 4];
            v = !any ? p[0] : rule == MergeRule::Max ? std::max(v, p[0]) : rule == MergeRule::Min ? std::min(v, p[0]) : v + p[0];
            n += p[1];
            any = true;
          }
          const float* g = got.at(x, y);
          ASSERT_EQ(g[1], n) << x << "," << y;
          // (Where no rank has a sample, n = 0 says so, whatever v holds.)
          if (any) {
            ASSERT_NEAR(g[0], v, 1e-4f) << x << "," << y << " rule " << int(rule);
          }
          ASSERT_EQ(g[2], 0.0f);
        }
    }
}

TEST(CompositeSchedule, OnlyOverlappingPixelsMove) {
  // Two ranks side by side that do not overlap on screen: nothing to merge,
  // so each sends only what falls in the other's band, and a rank with an
  // empty footprint sends nothing at all.
  const int W = 64, H = 64;
  const std::vector<PixelRect> fp{{0, 0, 32, 64}, {32, 0, 32, 64}, {}};
  const CompositeSchedule s = planComposite(W, H, {2, 0, 1}, fp, {3});
  EXPECT_EQ(s.pixels_sent[2], 0);
  // Bands are split across the longer side (rows here, h >= w): each band
  // row-stripe takes from both ranks only their part of it.
  int64_t total = 0;
  for (int r = 0; r < 3; ++r) total += s.pixels_sent[size_t(r)];
  EXPECT_LT(total, int64_t(W) * H);  // less than the image: own pixels stay home
  for (int r = 0; r < 3; ++r)
    for (const PixelTransfer& t : s.rounds[0].sends[size_t(r)]) EXPECT_FALSE(t.rect.empty());
}

TEST(CompositeSchedule, BinarySwapHalvesTheImageEachRound) {
  const int W = 64, H = 64;
  const std::vector<PixelRect> fp(8, PixelRect{0, 0, W, H});
  const CompositeSchedule s = planComposite(W, H, {0, 1, 2, 3, 4, 5, 6, 7}, fp, schemeFactors(CompositeScheme::BinarySwap, 8));
  ASSERT_EQ(s.rounds.size(), 3u);
  // Full overlap: each rank sends half, a quarter, an eighth of the image.
  for (int r = 0; r < 8; ++r) EXPECT_EQ(s.pixels_sent[size_t(r)], W * H / 2 + W * H / 4 + W * H / 8);
  for (int r = 0; r < 8; ++r) EXPECT_EQ(s.result[size_t(r)].pixels(), W * H / 8);
}

TEST(CompositeSchedule, SchemesFactorTheRankCount) {
  EXPECT_EQ(schemeFactors(CompositeScheme::RadixK, 64), (std::vector<int>{4, 4, 4}));
  EXPECT_EQ(schemeFactors(CompositeScheme::RadixK, 12), (std::vector<int>{4, 3}));
  EXPECT_EQ(schemeFactors(CompositeScheme::RadixK, 8), (std::vector<int>{4, 2}));
  EXPECT_EQ(schemeFactors(CompositeScheme::RadixK, 5), (std::vector<int>{5}));
  EXPECT_EQ(schemeFactors(CompositeScheme::DirectSend, 6), (std::vector<int>{6}));
  EXPECT_EQ(schemeFactors(CompositeScheme::BinarySwap, 8), (std::vector<int>{2, 2, 2}));
  EXPECT_THROW(schemeFactors(CompositeScheme::BinarySwap, 6), InputError);
  EXPECT_THROW(parseCompositeScheme("2-3-swap"), InputError);
  EXPECT_EQ(parseCompositeScheme("direct-send"), CompositeScheme::DirectSend);
}

}  // namespace
}  // namespace clvr
