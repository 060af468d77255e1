// Volumes computed instead of read: the built-in demo, the Marschner-Lobb
// test signal and smooth fields for tests, as raw samples of any dtype.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "io/volume_info.h"

namespace clvr {

/// Samples f(x, y, z), with x, y, z in [-1, 1] across the volume and f in
/// [0, 1], quantized to `info.dtype`'s full range (uint8 0..255, uint16
/// 0..65535, int16 -32768..32767; float32 keeps f).
std::vector<std::byte> sampleField(const VolumeInfo& info, const std::function<double(double, double, double)>& f);

/// The Marschner-Lobb signal (f_M = 6, alpha = 0.25), in [0, 1].
double marschnerLobb(double x, double y, double z);
/// A smooth field: two overlapping Gaussian blobs and a soft shell, in [0, 1].
double smoothField(double x, double y, double z);
/// The demo scene: a torus knot wrapped in a soft shell with a dense core.
double demoField(double x, double y, double z);

/// A named field ("demo", "marschner-lobb", "smooth"); throws InputError otherwise.
std::function<double(double, double, double)> namedField(const std::string& name);

}  // namespace clvr
