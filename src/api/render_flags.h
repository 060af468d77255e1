// The one parser from the CLI's render flags (as text) to RenderSettings:
// `clvr render` (CLI11 collects the strings), the C++ API's clvr::Options
// and the Python module's keywords all go through it, so every caller gets
// the same checks and the CLI's error messages.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/scene/render_settings.h"
#include "store/brick_source.h"

namespace clvr {

/// Flags as (name, text) in the order given; a name is the CLI's flag
/// without its dashes ("device-mem"; "device_mem" is the same), a switch's
/// text is "true" or "false".
using FlagList = std::vector<std::pair<std::string, std::string>>;

/// `name` with '_' as '-' and leading dashes dropped: "--device_mem" -> "device-mem".
std::string canonicalFlag(const std::string& name);

/// The render flags parseRenderFlags knows, without dashes.
const std::vector<std::string>& renderFlagList();

/// A render as asked for: the settings, and what is resolved per volume.
struct RenderRequest {
  RenderSettings settings;
  std::string tf;          ///< --tf as given (file, preset or inline JSON); empty: the default
  std::string tf_name;     ///< --tf-name: the entry of a ParaView colour-map file
  std::string window;      ///< --window LO,HI or auto: the value range a preset or file is rescaled to
  TfWindow window_range;   ///< --window LO,HI parsed (LO < HI); resolveForVolume sets it for auto
  bool window_auto = false;  ///< --window auto: the 1st to 99th percentile of the value histogram
  int device = -1;         ///< --device; -1: the default device
  bool reference = false;  ///< --reference: the C++ in-core renderer
  int frames = -1;          ///< --frames N: a turntable of N frames; -1: none
  std::string camera_path;  ///< --camera-path FILE: the frames of a JSON camera path
  /// --composite binary-swap|radix-k|direct-send: the compositing scheme
  /// under MPI (mpi/composite_schedule.h); empty: binary swap for a power of
  /// two ranks, else radix-k. A single process ignores it.
  std::string composite;
  /// The cameras this request renders: settings.camera alone, a turntable or
  /// a camera path (render/camera_path.h). Throws InputError.
  std::vector<CameraSpec> cameras() const;
  bool sequence() const { return frames >= 0 || !camera_path.empty(); }
};

/// Parses and checks the render flags; throws InputError with the CLI's
/// one-line messages (also for a name that is not a render flag).
RenderRequest parseRenderFlags(const FlagList& flags);

/// The checks and defaults that depend on the volume: the step against its
/// spacing, --window auto (the store's histogram.json, else a histogram
/// counted from `level0`'s bricks now), and the transfer function (presets
/// over the window or the data's range; the default "demo" for the demo
/// volume, else "grey").
void resolveForVolume(RenderRequest& request, const BrickSource& level0, bool demo);

/// Parses a switch's text: "", "true", "1", "on", "yes" or "false", "0", "off", "no".
bool parseSwitch(const std::string& text, const std::string& flag);
/// Parses a finite number; throws InputError "`flag` 'text': expected a number".
double parseNumber(const std::string& text, const std::string& flag);
/// Parses an integer; throws InputError "`flag` 'text': expected an integer".
int64_t parseInteger(const std::string& text, const std::string& flag);

}  // namespace clvr
