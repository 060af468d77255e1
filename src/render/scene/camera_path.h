// The cameras of a sequence: a turntable around the orbit camera, or a path
// of JSON keyframes interpolated linearly; and the file name of each frame
// (CONVENTIONS.md "Outputs of clvr render": NAME_0000.EXT for -o NAME.EXT).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/scene/camera.h"

namespace clvr {

/// `frames` orbit cameras: frame k at azimuth base.azimuth + k * 360 / frames,
/// the rest of `base` unchanged. Throws InputError for frames < 1 or a
/// look-at (--eye) camera.
std::vector<CameraSpec> turntable(const CameraSpec& base, int frames);

/// The cameras of a path (see README "Sequences"):
///   {"keyframes": [{"orbit": [az, el, dist]}, ...], "frames": N}
///   {"keyframes": [{"eye": [x,y,z], "center": [x,y,z], "up": [x,y,z]}, ...]}
/// Keyframes are all orbits or all look-ats; "frames" (default: one per
/// keyframe) spreads N frames evenly over the path, first and last keyframe
/// included, each interpolated linearly between its two keyframes. Lens
/// (fov, ortho) comes from `base`. Throws InputError naming `what` and the
/// problem.
std::vector<CameraSpec> parseCameraPath(const nlohmann::json& path, const std::string& what, const CameraSpec& base);
/// parseCameraPath of the JSON file `file`.
std::vector<CameraSpec> loadCameraPath(const std::string& file, const CameraSpec& base);

/// The name of frame `k` of a sequence written to `output`: NAME_0000.EXT.
std::string sequenceFrameName(const std::string& output, int k);

}  // namespace clvr
