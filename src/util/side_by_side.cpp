// The paired statistic of side-by-side rounds.
#include "util/side_by_side.h"

#include <algorithm>
#include <cmath>

namespace clvr {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<double> pairedMedians(const std::vector<std::vector<double>>& times) {
  if (times.empty()) return {};
  size_t rounds = times.front().size();
  for (const auto& t : times) rounds = std::min(rounds, t.size());
  if (rounds == 0) return {};
  std::vector<double> scale(rounds, 0.0);  // each round's geometric mean
  for (size_t r = 0; r < rounds; ++r) {
    double logs = 0.0;
    for (const auto& t : times) logs += std::log(t[r]);
    scale[r] = std::exp(logs / double(times.size()));
  }
  const double typical = median(scale);
  std::vector<double> out;
  for (const auto& t : times) {
    std::vector<double> relative(rounds);
    for (size_t r = 0; r < rounds; ++r) relative[r] = t[r] / scale[r];
    out.push_back(median(relative) * typical);
  }
  return out;
}

}  // namespace clvr
