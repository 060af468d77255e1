// Typed JSON field access with messages naming the file and field.
#include "io/json_fields.h"

#include <cmath>
#include <fstream>
#include <limits>

#include "util/error.h"

namespace clvr {

using nlohmann::json;

std::string jsonSnippet(const json& value) {
  std::string s = value.dump();  // dump() without indent is a single line
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

json readJsonObject(const std::string& path, const json::parser_callback_t& callback) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt(path, ": cannot open for reading (expected a JSON file)"));
  json j;
  try {
    j = json::parse(in, callback);
  } catch (const json::exception& e) {
    // parse_error carries "line L, column C" and what was expected; a number
    // too large for a double ("1e999") is an out_of_range error (found by
    // tests/fuzz/manifest_fuzz), which must name the file just the same.
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n' || c == '\r') c = ' ';
    throw InputError(fmt(path, ": malformed JSON: ", msg));
  }
  if (!j.is_object())
    throw InputError(fmt(path, ": top level is ", j.type_name(), " (expected a JSON object {...})"));
  return j;
}

void rejectUnknownFields(const json& obj, std::initializer_list<const char*> allowed, const std::string& what) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = false;
    for (const char* a : allowed) known = known || it.key() == a;
    if (known) continue;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    throw InputError(fmt(what, ": unknown field '", it.key(), "' (expected only ", list, ")"));
  }
}

std::string requireString(const json& obj, const char* key, const std::string& what) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(fmt(what, ": missing field '", key, "' (expected a string)"));
  if (!it->is_string())
    throw InputError(fmt(what, ": field '", key, "' is ", jsonSnippet(*it), " (expected a string)"));
  return it->get<std::string>();
}

std::string optionalString(const json& obj, const char* key, const std::string& what, const std::string& def) {
  return obj.contains(key) ? requireString(obj, key, what) : def;
}

// An integer JSON value as int64, or false if it is not an integer that fits.
static bool asInt64(const json& v, int64_t& out) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<uint64_t>();
    if (u > uint64_t(std::numeric_limits<int64_t>::max())) return false;
    out = int64_t(u);
    return true;
  }
  if (v.is_number_integer()) {
    out = v.get<int64_t>();
    return true;
  }
  return false;
}

int64_t requireInt(const json& obj, const char* key, const std::string& what, int64_t lo, int64_t hi) {
  const auto it = obj.find(key);
  if (it == obj.end())
    throw InputError(fmt(what, ": missing field '", key, "' (expected an integer in [", lo, ", ", hi, "])"));
  int64_t v = 0;
  if (!asInt64(*it, v) || v < lo || v > hi)
    throw InputError(fmt(what, ": field '", key, "' is ", jsonSnippet(*it), " (expected an integer in [", lo,
                         ", ", hi, "])"));
  return v;
}

int64_t optionalInt(const json& obj, const char* key, const std::string& what, int64_t def, int64_t lo,
                    int64_t hi) {
  return obj.contains(key) ? requireInt(obj, key, what, lo, hi) : def;
}

static glm::dvec3 optionalVec3(const json& obj, const char* key, const std::string& what, glm::dvec3 def) {
  const auto it = obj.find(key);
  if (it == obj.end()) return def;
  const bool ok = it->is_array() && it->size() == 3 && (*it)[0].is_number() && (*it)[1].is_number() &&
                  (*it)[2].is_number();
  if (!ok) throw InputError(fmt(what, ": field '", key, "' is ", jsonSnippet(*it), " (expected [x, y, z] numbers)"));
  return {(*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>()};
}

VolumeInfo readGridFields(const json& obj, const std::string& what) {
  const VolumeInfo g = readGeometryFields(obj, what);
  VolumeInfo v = g;
  v.dtype = parseDType(requireString(obj, "dtype", what), what);
  return v;
}

VolumeInfo readGeometryFields(const json& obj, const std::string& what) {
  VolumeInfo v;
  const auto dims = obj.find("dims");
  if (dims == obj.end()) throw InputError(fmt(what, ": missing field 'dims' (expected [x, y, z] sample counts)"));
  bool ok = dims->is_array() && dims->size() == 3;
  for (int a = 0; ok && a < 3; ++a) ok = asInt64((*dims)[size_t(a)], v.dims[size_t(a)]);
  if (!ok)
    throw InputError(fmt(what, ": field 'dims' is ", jsonSnippet(*dims), " (expected [x, y, z] positive integers)"));
  v.spacing = optionalVec3(obj, "spacing", what, {1.0, 1.0, 1.0});
  v.origin = optionalVec3(obj, "origin", what, {0.0, 0.0, 0.0});
  return v;
}

}  // namespace clvr
