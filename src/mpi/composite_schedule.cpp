// Radix-k pixel schedules (composite_schedule.h).
#include "mpi/composite_schedule.h"

#include <algorithm>

#include "util/error.h"

namespace clvr {

PixelRect intersect(const PixelRect& a, const PixelRect& b) {
  if (a.empty() || b.empty()) return {};
  const int x0 = std::max(a.x0, b.x0), y0 = std::max(a.y0, b.y0);
  const int x1 = std::min(a.x0 + a.w, b.x0 + b.w), y1 = std::min(a.y0 + a.h, b.y0 + b.h);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect bound(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b.empty() ? PixelRect{} : b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x0, b.x0), y0 = std::min(a.y0, b.y0);
  const int x1 = std::max(a.x0 + a.w, b.x0 + b.w), y1 = std::max(a.y0 + a.h, b.y0 + b.h);
  return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect band(const PixelRect& r, int j, int k) {
  if (r.empty()) return {};
  const bool rows = r.h >= r.w;
  const int len = rows ? r.h : r.w;
  const int a = int(int64_t(len) * j / k), b = int(int64_t(len) * (j + 1) / k);
  if (b <= a) return {};
  return rows ? PixelRect{r.x0, r.y0 + a, r.w, b - a} : PixelRect{r.x0 + a, r.y0, b - a, r.h};
}

CompositeScheme parseCompositeScheme(const std::string& t) {
  if (t == "binary-swap") return CompositeScheme::BinarySwap;
  if (t == "radix-k") return CompositeScheme::RadixK;
  if (t == "direct-send") return CompositeScheme::DirectSend;
  throw InputError(fmt("--composite '", t, "': expected binary-swap, radix-k or direct-send"));
}

std::string compositeSchemeName(CompositeScheme s) {
  switch (s) {
    case CompositeScheme::BinarySwap: return "binary-swap";
    case CompositeScheme::RadixK: return "radix-k";
    case CompositeScheme::DirectSend: return "direct-send";
  }
  return "?";
}

std::vector<int> schemeFactors(CompositeScheme s, int p) {
  CLVR_CHECK(p >= 1);
  std::vector<int> f;
  if (p == 1) return f;
  switch (s) {
    case CompositeScheme::DirectSend: return {p};
    case CompositeScheme::BinarySwap:
      if (p & (p - 1))
        throw InputError(fmt("--composite binary-swap: needs a power of two ranks, not ", p,
                             " (use radix-k or direct-send)"));
      for (int q = p; q > 1; q /= 2) f.push_back(2);
      return f;
    case CompositeScheme::RadixK: {
      int q = p;
      while (q % 4 == 0) f.push_back(4), q /= 4;
      for (int d = 2; d <= q; ++d)
        while (q % d == 0) f.push_back(d), q /= d;
      return f;
    }
  }
  return f;
}

int64_t CompositeSchedule::pixelsSent() const {
  int64_t n = 0;
  for (const int64_t s : pixels_sent) n += s;
  return n;
}

CompositeSchedule planComposite(int width, int height, const std::vector<int>& order,
                                const std::vector<PixelRect>& footprint, const std::vector<int>& factors) {
  const int p = int(order.size());
  CLVR_CHECK(int(footprint.size()) == p);
  int product = 1;
  for (const int k : factors) product *= k;
  CLVR_CHECK(product == p, "the factors multiply to ", product, ", not ", p);
  CompositeSchedule out;
  out.pixels_sent.assign(size_t(p), 0);
  out.pixels_received.assign(size_t(p), 0);
  std::vector<int> pos(static_cast<size_t>(p));
  for (int i = 0; i < p; ++i) pos[size_t(order[size_t(i)])] = i;
  const PixelRect image{0, 0, width, height};
  PixelRect all;
  std::vector<PixelRect> valid(static_cast<size_t>(p));
  for (int r = 0; r < p; ++r) {
    valid[size_t(r)] = intersect(footprint[size_t(r)], image);
    all = bound(all, valid[size_t(r)]);
  }
  out.initial = valid;
  std::vector<PixelRect> region(static_cast<size_t>(p), all);  // the group's common region before each round
  int stride = 1;                                 // k_0 * ... * k_{i-1}
  for (const int k : factors) {
    CompositeRound round;
    round.sends.resize(size_t(p));
    round.parts.resize(size_t(p));
    round.valid.resize(size_t(p));
    std::vector<PixelRect> next_region(static_cast<size_t>(p));
    for (int r = 0; r < p; ++r) {
      const int digit = pos[size_t(r)] / stride % k;
      const int base = pos[size_t(r)] - digit * stride;  // position of the group's member 0
      const PixelRect mine = band(region[size_t(r)], digit, k);
      next_region[size_t(r)] = mine;
      PixelRect got;
      for (int j = 0; j < k; ++j) {  // members front to back
        const int peer = order[size_t(base + j * stride)];
        const PixelRect part = intersect(valid[size_t(peer)], mine);
        if (part.empty()) continue;
        round.parts[size_t(r)].push_back({peer, part});
        got = bound(got, part);
        if (peer != r) {
          round.sends[size_t(peer)].push_back({r, part});
          out.pixels_sent[size_t(peer)] += part.pixels();
          out.pixels_received[size_t(r)] += part.pixels();
        }
      }
      round.valid[size_t(r)] = got;
    }
    valid = round.valid;
    region = next_region;
    out.rounds.push_back(std::move(round));
    stride *= k;
  }
  out.result = valid;
  return out;
}

}  // namespace clvr
