// The options of every `clvr` subcommand as plain structs, filled by one
// CLI11 parser (options.cpp) and consumed by main.cpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "io/raw_volume.h"
#include "render/render_settings.h"
#include "store/volume_divider.h"

namespace clvr {

/// How to read an input that is a raw file without a sidecar.
struct RawFlags {
  std::string dims, dtype, spacing, origin;
  uint64_t header_bytes = 0;
  bool big_endian = false;
};

struct RenderOptions {
  std::string input;        ///< store directory, sidecar .json or raw file
  bool demo = false;        ///< render the built-in procedural volume instead
  std::string output;
  std::string stats;
  std::string tf = "";      ///< file or preset; default "demo" for the demo, else "grey"
  bool reference = false;
  int device = -1;
  RawFlags raw;
  RenderSettings settings;
};

struct ConvertCommand {
  std::string input, output;
  RawFlags raw;
  ConvertOptions options;
};

/// Parses "512M", "2G", "64K" or a plain byte count; throws InputError naming `flag`.
uint64_t parseBytes(const std::string& text, const std::string& flag);
/// Parses "X,Y,Z" into three numbers; throws InputError naming `flag`.
glm::dvec3 parseVec3(const std::string& text, const std::string& flag);

/// The raw description from flags (dims and dtype required); throws InputError.
RawDesc rawDescFromFlags(const std::string& path, const RawFlags& flags);

}  // namespace clvr
