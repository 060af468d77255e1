// Byte sizes from flag text, for every budget flag (--mem, --device-mem, --host-mem).
#include "api/byte_sizes.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

#include "util/error.h"

namespace clvr {

uint64_t parseBytes(const std::string& text, const std::string& flag) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw InputError(fmt(flag, " '", text, "': expected a size such as 512M, 2G or 1048576"));
  }
  std::string unit = text.substr(used);
  for (auto& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (!unit.empty() && unit.back() == 'B') unit.pop_back();
  if (!unit.empty() && unit.back() == 'I') unit.pop_back();
  double mul = 1;
  if (unit == "K") mul = 1024.0;
  else if (unit == "M") mul = 1024.0 * 1024;
  else if (unit == "G") mul = 1024.0 * 1024 * 1024;
  else if (unit == "T") mul = 1024.0 * 1024 * 1024 * 1024;
  else if (!unit.empty()) throw InputError(fmt(flag, " '", text, "': unknown unit (expected K, M, G or T)"));
  if (!(v > 0) || !std::isfinite(v * mul) || v * mul > 9.0e18)
    throw InputError(fmt(flag, " '", text, "': expected a positive size"));
  return uint64_t(v * mul);
}

}  // namespace clvr
