// Error metrics of an image against a reference.
#include "render/check/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/error.h"

namespace clvr {

double ErrorMetrics::maxAbs() const { return *std::max_element(max_abs.begin(), max_abs.end()); }

std::string ErrorMetrics::summary() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "max %.3g (r %.2g g %.2g b %.2g a %.2g) rmse %.3g psnr %.1f dB >1/255 %.2f%%",
                maxAbs(), max_abs[0], max_abs[1], max_abs[2], max_abs[3], rmse, psnr_db, 100.0 * frac_over_1_255);
  return buf;
}

ErrorMetrics computeErrorMetrics(const ImageRGBA& test, const ImageRGBA& ref) {
  CLVR_CHECK(test.width == ref.width && test.height == ref.height);
  ErrorMetrics m;
  const size_t pixels = size_t(ref.width) * size_t(ref.height);
  double sum_sq = 0.0;
  size_t over = 0;
  for (size_t p = 0; p < pixels; ++p) {
    bool off = false;
    for (size_t c = 0; c < 4; ++c) {
      double d = std::fabs(double(test.rgba[p * 4 + c]) - double(ref.rgba[p * 4 + c]));
      if (!(d == d)) d = 1.0;  // NaN
      m.max_abs[c] = std::max(m.max_abs[c], d);
      sum_sq += d * d;
      off = off || d > 1.0 / 255.0;
    }
    over += off ? 1 : 0;
  }
  m.rmse = pixels ? std::sqrt(sum_sq / double(pixels * 4)) : 0.0;
  m.psnr_db = m.rmse > 0.0 ? -20.0 * std::log10(m.rmse) : std::numeric_limits<double>::infinity();
  m.frac_over_1_255 = pixels ? double(over) / double(pixels) : 0.0;
  return m;
}

}  // namespace clvr
