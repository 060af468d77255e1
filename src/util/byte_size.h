// Byte sizes as people write them ("512M", "2G"), for flags and environment
// variables alike.
#pragma once

#include <cstdint>
#include <string>

namespace clvr {

/// Parses "512M", "2G", "64K" or a plain byte count; throws InputError naming `flag`.
uint64_t parseBytes(const std::string& text, const std::string& flag);

}  // namespace clvr
