// Error metrics of a rendered image against a reference image (max absolute
// error per channel, RMSE, PSNR, fraction of pixels off by more than 1/255),
// shared by the tests and the accuracy benchmark.
#pragma once

#include <array>
#include <string>

#include "render/image.h"

namespace clvr {

/// How far an image is from a reference, over premultiplied RGBA in [0, 1].
struct ErrorMetrics {
  std::array<double, 4> max_abs{0, 0, 0, 0};  ///< largest |test - ref| per channel (r, g, b, a)
  double rmse = 0.0;                          ///< root mean square over all channels of all pixels
  double psnr_db = 0.0;                       ///< 20 log10(1 / rmse) (peak 1); infinity when rmse = 0
  double frac_over_1_255 = 0.0;               ///< pixels with some channel off by more than 1/255

  /// The largest of max_abs.
  double maxAbs() const;
  /// "max 1.2e-06 (r 1e-6 g ... a ...) rmse ... psnr ... dB >1/255 ...%", for test logs.
  std::string summary() const;
};

/// Metrics of `test` against `reference`; both must have the same size (CHECK).
/// A NaN in `test` counts as an error of 1 on that channel.
ErrorMetrics computeErrorMetrics(const ImageRGBA& test, const ImageRGBA& reference);

}  // namespace clvr
