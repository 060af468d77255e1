// Input and convert flags, and the input's brick sources.
#include "api/input_flags.h"

#include <algorithm>

#include "util/byte_size.h"
#include "io/procedural.h"
#include "store/memory_source.h"
#include "store/input_source.h"
#include "util/error.h"

namespace clvr {
namespace {

constexpr int64_t kDemoSize = 128;

bool contains(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

}  // namespace

const std::vector<std::string>& inputFlagList() {
  static const std::vector<std::string> names{"dims", "dtype", "spacing", "origin", "header", "big-endian"};
  return names;
}

const std::vector<std::string>& convertOnlyFlagList() {
  static const std::vector<std::string> names{"brick", "ghost", "mem", "levels"};
  return names;
}

RawFlags parseInputFlags(const FlagList& flags, bool others_ok) {
  RawFlags raw;
  for (const auto& [raw_name, v] : flags) {
    const std::string name = canonicalFlag(raw_name);
    if (name == "dims") raw.dims = v;
    else if (name == "dtype") raw.dtype = v;
    else if (name == "spacing") raw.spacing = v;
    else if (name == "origin") raw.origin = v;
    else if (name == "header") {
      const int64_t h = parseInteger(v, "--header");
      if (h < 0) throw InputError(fmt("--header '", v, "': expected a byte count >= 0"));
      raw.header_bytes = uint64_t(h);
    } else if (name == "big-endian") raw.big_endian = parseSwitch(v, "--big-endian");
    else if (!others_ok) throw InputError(fmt("--", name, ": not an input option"));
  }
  return raw;
}

ConvertRequest parseConvertFlags(const FlagList& flags) {
  ConvertRequest r;
  r.raw = parseInputFlags(flags, true);
  for (const auto& [raw_name, v] : flags) {
    const std::string name = canonicalFlag(raw_name);
    if (name == "brick") r.options.brick_size = parseInteger(v, "--brick");
    else if (name == "ghost") r.options.ghost = int(parseInteger(v, "--ghost"));
    else if (name == "mem") r.options.mem_bytes = parseBytes(v, "--mem");
    else if (name == "levels") {
      if (v == "auto") {
        r.levels = 0;
        continue;
      }
      try {
        size_t used = 0;
        r.levels = std::stoi(v, &used);
        if (used != v.size() || r.levels < 0 || r.levels > 20) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw InputError(fmt("--levels '", v, "': expected auto or a number of levels in 0..20"));
      }
      if (r.levels == 0) r.levels = -1;  // none
    } else if (!contains(inputFlagList(), name)) {
      throw InputError(fmt("--", name, ": not a convert option"));
    }
  }
  return r;
}

std::unique_ptr<BrickSource> openDemo() {
  VolumeInfo v;
  v.dims = {kDemoSize, kDemoSize, kDemoSize};
  v.dtype = DType::U8;
  return std::make_unique<MemorySource>(sampleField(v, demoField), v, kInputBrick, 2);
}

}  // namespace clvr
