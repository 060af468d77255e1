// Writing and validating store manifests (format described in manifest.h).
#include "store/manifest.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "io/json_fields.h"
#include "store/brick_params.h"
#include "util/error.h"

namespace clvr {

using nlohmann::json;

std::string hashHex(uint64_t hash) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

// JSON has no infinities, so they travel as strings.
static nlohmann::ordered_json rangeBound(float v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return double(v);
}

static nlohmann::ordered_json vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

void writeManifest(const Manifest& m, File& out) {
  // ordered_json keeps the fields in the order written, so "bricks" comes last.
  using ojson = nlohmann::ordered_json;
  ojson head;
  head["format"] = kStoreFormat;
  head["version"] = m.version;
  head["dims"] = ojson::array({m.info.dims[0], m.info.dims[1], m.info.dims[2]});
  head["dtype"] = dtypeName(m.info.dtype);
  head["spacing"] = vec3(m.info.spacing);
  head["origin"] = vec3(m.info.origin);
  head["brick_size"] = m.brick_size;
  head["ghost"] = m.ghost;
  if (m.version >= 2) head["macro_cell"] = m.macro_cell;
  head["bricks"] = ojson::array();
  // Print the header without its closing "[]}", then the bricks one per line,
  // flushing as we go.
  std::string text = head.dump();
  const std::string tail = "[]}";
  CLVR_CHECK(text.size() > tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0, text);
  text.resize(text.size() - tail.size());
  text += "[\n";
  for (size_t i = 0; i < m.bricks.size(); ++i) {
    const BrickInfo& b = m.bricks[i];
    ojson j = ojson::object();
    j["core"] = ojson::array({b.core.lo[0], b.core.lo[1], b.core.lo[2], b.core.hi[0], b.core.hi[1], b.core.hi[2]});
    j["offset"] = b.offset;
    j["bytes"] = b.bytes;
    j["range"] = b.has_range ? ojson::array({rangeBound(b.vmin), rangeBound(b.vmax)}) : ojson(nullptr);
    j["hash"] = hashHex(b.hash);
    text += j.dump();
    text += i + 1 < m.bricks.size() ? ",\n" : "\n";
    if (text.size() >= (1u << 20)) {
      out.write(text.data(), text.size());
      text.clear();
    }
  }
  text += "]}\n";
  out.write(text.data(), text.size());
}

static bool parseBound(const json& v, float& out) {
  if (v.is_number()) {
    out = float(v.get<double>());
    return !std::isnan(out);
  }
  if (v == "inf" || v == "-inf") {
    out = v == "inf" ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
    return true;
  }
  return false;
}

static bool parseHash(const json& v, uint64_t& out) {
  if (!v.is_string()) return false;
  const std::string& s = v.get_ref<const std::string&>();
  if (s.size() != 16) return false;
  out = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return false;
    out = out << 4 | uint64_t(d);
  }
  return true;
}

static std::string boxText(const Box3& b) {
  return fmt("[", b.lo[0], ",", b.lo[1], ",", b.lo[2], ",", b.hi[0], ",", b.hi[1], ",", b.hi[2], "]");
}

// Type-checks brick `index`'s fields into a BrickInfo (core, offset, bytes,
// range, hash); its agreement with the layout is checked once the grid is known.
static BrickInfo parseBrick(const json& j, int64_t index, const std::string& what) {
  const std::string where = fmt(what, ": brick ", index);
  rejectUnknownFields(j, {"core", "offset", "bytes", "range", "hash"}, where);
  BrickInfo b;
  const auto core = j.find("core");
  bool ok = core != j.end() && core->is_array() && core->size() == 6;
  for (size_t k = 0; ok && k < 6; ++k) {
    const json& c = (*core)[k];
    ok = c.is_number_integer() && c.get<int64_t>() >= 0 && c.get<int64_t>() <= kMaxBrickSize;
    if (ok) (k < 3 ? b.core.lo[k] : b.core.hi[k - 3]) = c.get<int64_t>();
  }
  if (!ok)
    throw InputError(fmt(where, ": core is ", core == j.end() ? std::string("missing") : jsonSnippet(*core),
                         " (expected [x0,y0,z0,x1,y1,z1] sample indices)"));
  b.offset = uint64_t(requireInt(j, "offset", where, 0, std::numeric_limits<int64_t>::max()));
  b.bytes = uint64_t(requireInt(j, "bytes", where, 0, std::numeric_limits<int64_t>::max()));
  const auto range = j.find("range");
  if (range == j.end()) throw InputError(fmt(where, ": missing field 'range' (expected [min, max] or null)"));
  if (!range->is_null()) {
    ok = range->is_array() && range->size() == 2 && parseBound((*range)[0], b.vmin) &&
         parseBound((*range)[1], b.vmax) && b.vmin <= b.vmax;
    if (!ok)
      throw InputError(
          fmt(where, ": range is ", jsonSnippet(*range), " (expected [min, max] with min <= max, or null)"));
    b.has_range = true;
  }
  const auto hash = j.find("hash");
  if (hash == j.end() || !parseHash(*hash, b.hash))
    throw InputError(fmt(where, ": hash is ", hash == j.end() ? std::string("missing") : jsonSnippet(*hash),
                         " (expected 16 hex digits of XXH3-64)"));
  return b;
}

// Checks a parsed brick against its layout entry and the data file's size.
static void checkBrick(const BrickInfo& got, const BrickInfo& expect, int64_t index, const std::string& what,
                       const std::string& data_path, uint64_t data_bytes) {
  const std::string where = fmt(what, ": brick ", index);
  if (!(got.core == expect.core))
    throw InputError(fmt(where, ": core is ", boxText(got.core), " (expected ", boxText(expect.core),
                         " from the brick layout)"));
  if (got.bytes != expect.bytes)
    throw InputError(fmt(where, ": bytes is ", got.bytes, " (expected ", expect.bytes, " for its data box ",
                         boxText(expect.data), ")"));
  if (got.offset > data_bytes || got.bytes > data_bytes - got.offset)
    throw InputError(fmt(data_path, ": file is ", data_bytes, " bytes, but brick ", index, " needs bytes [",
                         got.offset, ", ", got.offset + got.bytes, ") (truncated store?)"));
}

Manifest readManifest(const std::string& manifest_path, const std::string& data_path, uint64_t data_bytes) {
  const std::string& what = manifest_path;
  // A large volume has millions of bricks, and a parsed JSON object costs
  // ~10x its BrickInfo, so each brick is checked and dropped as it is parsed.
  std::vector<BrickInfo> parsed;
  std::string top_key;
  const auto onEvent = [&](int depth, json::parse_event_t event, json& value) {
    if (depth == 1 && event == json::parse_event_t::key) top_key = value.get<std::string>();
    if (depth != 2 || top_key != "bricks") return true;
    if (event == json::parse_event_t::object_end) {
      parsed.push_back(parseBrick(value, int64_t(parsed.size()), what));
      return false;
    }
    if (event == json::parse_event_t::value || event == json::parse_event_t::array_end)
      throw InputError(fmt(what, ": brick ", parsed.size(), " is ", jsonSnippet(value), " (expected an object)"));
    return true;
  };
  const json j = readJsonObject(manifest_path, onEvent);

  const std::string format = requireString(j, "format", what);
  if (format != kStoreFormat)
    throw InputError(fmt(what, ": format is \"", format, "\" (expected \"", kStoreFormat, "\")"));
  // The version decides which fields exist, so check it before anything else.
  const int64_t version = requireInt(j, "version", what, 0, std::numeric_limits<int64_t>::max());
  if (version < kOldestStoreVersion || version > kStoreVersion)
    throw InputError(fmt(what, ": unsupported store version ", version, " (this clvr reads versions ",
                         kOldestStoreVersion, " to ", kStoreVersion, ")"));
  if (version >= 2)
    rejectUnknownFields(
        j, {"format", "version", "dims", "dtype", "spacing", "origin", "brick_size", "ghost", "macro_cell", "bricks"},
        what);
  else
    rejectUnknownFields(j, {"format", "version", "dims", "dtype", "spacing", "origin", "brick_size", "ghost", "bricks"},
                        what);

  Manifest m;
  m.version = int(version);
  if (version >= 2) m.macro_cell = int(requireInt(j, "macro_cell", what, 1, kMaxBrickSize));
  m.info = readGridFields(j, what);
  validateVolumeInfo(m.info, what);
  m.brick_size = requireInt(j, "brick_size", what, 1, kMaxBrickSize);
  m.ghost = int(requireInt(j, "ghost", what, 0, m.brick_size));
  validateBrickParams(m.brick_size, m.ghost, what);

  // validateVolumeInfo bounds the voxel count, hence the brick count, by 2^50.
  int64_t count = 1;
  for (int a = 0; a < 3; ++a) count *= (m.info.dims[a] + m.brick_size - 1) / m.brick_size;
  const auto bricks = j.find("bricks");
  if (bricks == j.end() || !bricks->is_array())
    throw InputError(fmt(what, ": field 'bricks' is ", bricks == j.end() ? std::string("missing") : jsonSnippet(*bricks),
                         " (expected an array of ", count, " bricks)"));
  if (int64_t(parsed.size()) != count)
    throw InputError(fmt(what, ": field 'bricks' has ", parsed.size(), " bricks (expected ", count,
                         " for brick size ", m.brick_size, ")"));
  m.bricks = layoutBricks(m.info, m.brick_size, m.ghost);
  for (int64_t i = 0; i < count; ++i) {
    BrickInfo& b = m.bricks[size_t(i)];
    const BrickInfo& got = parsed[size_t(i)];
    checkBrick(got, b, i, what, data_path, data_bytes);
    b.offset = got.offset;
    b.has_range = got.has_range;
    b.vmin = got.vmin;
    b.vmax = got.vmax;
    b.hash = got.hash;
  }
  return m;
}

}  // namespace clvr
