// Interpolating between two colours in the colour spaces of VTK's
// vtkColorTransferFunction (which ParaView's colour maps name): RGB, HSV
// (the shorter way round the hue circle), CIE L*a*b* and Moreland's
// diverging Msh space.
#pragma once

#include <array>
#include <string>

namespace clvr {

using Rgb = std::array<double, 3>;

enum class ColorSpace { RgbLinear, Hsv, Lab, Diverging, Step };

/// The colour at `t` in [0, 1] between `a` (t = 0) and `b` (t = 1), each
/// channel clamped to [0, 1].
Rgb interpolateColor(ColorSpace space, const Rgb& a, const Rgb& b, double t);

}  // namespace clvr
