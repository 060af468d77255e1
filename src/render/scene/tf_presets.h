// The named transfer functions `--tf NAME` selects: colour maps written over
// [0, 1] and laid over the data's value range (or --window), and CT windows
// written in Hounsfield units.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/scene/transfer_function.h"

namespace clvr {

/// Every preset name, in the order messages and --help list them.
const std::vector<std::string>& presetNames();
/// The names joined for a message: "grey, fire, ..., ct-soft-tissue".
std::string presetNameList();

/// Preset `name`, or nullopt when there is none of that name. A colour-map
/// preset spans `window` when given, else the data's range [vlo, vhi]; a CT
/// preset keeps its Hounsfield values, or with a window has its span moved
/// onto the window (rescaleTransferFunction).
std::optional<TransferFunction> presetTransferFunction(const std::string& name, double vlo, double vhi,
                                                       const TfWindow& window);

}  // namespace clvr
