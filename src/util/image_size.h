// Image sizes as people write them ("512x512"), for the CLI, the API's
// flags and the tools alike.
#pragma once

#include <string>

namespace clvr {

/// Parses "WIDTHxHEIGHT" (each side 1..16384, nothing else in the text)
/// into `width` and `height`; throws InputError naming `flag`.
void parseImageSize(const std::string& text, const std::string& flag, int& width, int& height);

}  // namespace clvr
