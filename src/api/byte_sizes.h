// Byte sizes as flags give them ("512M", "2G", "1048576").
#pragma once

#include <cstdint>
#include <string>

namespace clvr {

/// Parses "512M", "2G", "64K" or a plain byte count; throws InputError naming `flag`.
uint64_t parseBytes(const std::string& text, const std::string& flag);

}  // namespace clvr
