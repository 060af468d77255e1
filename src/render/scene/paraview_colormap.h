// ParaView's colour-map presets as transfer functions: the JSON array that
// ParaView's preset export (and its ColorMaps.json) writes, one object per
// map with "Name", "ColorSpace", "RGBPoints" = [x, r, g, b, ...] and
// optionally "Points" = [x, opacity, midpoint, sharpness, ...].
#pragma once

#include <string>

#include "render/scene/transfer_function.h"

namespace clvr {

/// Whether `text` is a ParaView colour-map file (its JSON starts with '['
/// holding objects), as opposed to clvr's {"points": ...} object.
bool isParaViewColorMapText(const std::string& text);

/// The entry `name` of the ParaView colour-map file `text` (read from
/// `what`, for messages); `name` may be empty when the file holds one map.
/// Colours interpolate in the entry's ColorSpace (RGB exactly; HSV, Lab and
/// Diverging as ParaView does, sampled 32 times per segment; Step as steps).
/// Without "Points" the opacity is ParaView's default for volumes: a ramp
/// from 0 at the first RGB point to 1 at the last. Values stay in the file's
/// data units. Throws InputError with one line naming the file and entry.
TransferFunction parseParaViewColorMap(const std::string& text, const std::string& what, const std::string& name);

}  // namespace clvr
