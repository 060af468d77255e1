// The input and convert flags from text, and the demo volume (inputs are
// opened by the input policy, store/input_source.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "api/render_flags.h"
#include "io/open_volume.h"
#include "store/brick_source.h"
#include "store/volume_divider.h"

namespace clvr {

/// The input flags, without dashes: dims, dtype, spacing, origin, header,
/// big-endian. (Volume::open also takes host-mem, the render's budget, which
/// decides whether an input is decoded into memory.)
const std::vector<std::string>& inputFlagList();
/// The convert flags besides the input flags: brick, ghost, mem, levels.
const std::vector<std::string>& convertOnlyFlagList();

/// The input flags of `flags` as RawFlags; names not in inputFlagList() are
/// skipped when `others_ok`, else an InputError.
RawFlags parseInputFlags(const FlagList& flags, bool others_ok);

/// A conversion as asked for: the input flags, the divider's options and
/// the pyramid levels (0: auto, -1: none, else that many).
struct ConvertRequest {
  RawFlags raw;
  ConvertOptions options;
  int levels = 0;
};
/// Parses the convert flags (and the input flags); throws InputError.
ConvertRequest parseConvertFlags(const FlagList& flags);

/// The built-in demo volume (128^3 uint8, 32^3 bricks).
std::unique_ptr<BrickSource> openDemo();

}  // namespace clvr
