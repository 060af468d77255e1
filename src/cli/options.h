// The options of every `clvr` subcommand as plain structs, filled by one
// CLI11 parser (options.cpp) and consumed by main.cpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "io/header_text.h"
#include "io/open_volume.h"
#include "render/render_settings.h"
#include "store/volume_divider.h"
#include "util/byte_size.h"

namespace clvr {

struct RenderOptions {
  std::string input;        ///< store directory, sidecar .json or raw file
  bool demo = false;        ///< render the built-in procedural volume instead
  std::string output;
  std::string stats;
  std::string tf = "";      ///< file or preset; default "demo" for the demo, else "grey"
  bool reference = false;
  int device = -1;
  int frames = -1;          ///< --frames N: a turntable of N frames (-1: one image)
  std::string camera_path;  ///< --camera-path FILE: JSON keyframes (render/camera_path.h)
  RawFlags raw;
  RenderSettings settings;
};

struct ConvertCommand {
  std::string input, output;
  RawFlags raw;
  ConvertOptions options;
};

}  // namespace clvr
