// Parsing WIDTHxHEIGHT image sizes.
#include "util/image_size.h"

#include <stdexcept>

#include "util/error.h"

namespace clvr {

void parseImageSize(const std::string& text, const std::string& flag, int& width, int& height) {
  const auto x = text.find('x');
  size_t used = 0;
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    w = std::stoi(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("");
    h = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw InputError(fmt(flag, " '", text, "': expected WIDTHxHEIGHT, e.g. 512x512"));
  }
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw InputError(fmt(flag, " '", text, "': each side must be in 1..16384"));
  width = w, height = h;
}

}  // namespace clvr
