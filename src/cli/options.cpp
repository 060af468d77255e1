// Value parsers shared by the subcommands.
#include "cli/options.h"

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

glm::dvec3 parseVec3(const std::string& text, const std::string& flag) {
  std::vector<double> vals;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    size_t used = 0;
    try {
      vals.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(vals.back()))
      throw InputError(fmt(flag, " '", text, "': expected three numbers X,Y,Z"));
  }
  if (vals.size() != 3) throw InputError(fmt(flag, " '", text, "': expected three numbers X,Y,Z"));
  return {vals[0], vals[1], vals[2]};
}

RawDesc rawDescFromFlags(const std::string& path, const RawFlags& f) {
  if (f.dims.empty() || f.dtype.empty())
    throw InputError(fmt("'", path, "': a raw file needs --dims X,Y,Z and --dtype (or a .json sidecar)"));
  RawDesc d;
  d.path = path;
  const glm::dvec3 dims = parseVec3(f.dims, "--dims");
  for (int a = 0; a < 3; ++a) {
    if (dims[a] != std::floor(dims[a]) || dims[a] < -9e18 || dims[a] > 9e18)
      throw InputError(fmt("--dims '", f.dims, "': expected whole numbers"));
    d.info.dims[a] = int64_t(dims[a]);
  }
  d.info.dtype = parseDType(f.dtype, "--dtype");
  if (!f.spacing.empty()) d.info.spacing = parseVec3(f.spacing, "--spacing");
  if (!f.origin.empty()) d.info.origin = parseVec3(f.origin, "--origin");
  d.header_bytes = f.header_bytes;
  d.big_endian = f.big_endian;
  validateVolumeInfo(d.info, path);
  return d;
}

}  // namespace clvr
