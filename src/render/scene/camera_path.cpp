// Turntables, keyframe paths and sequence frame names.
#include "render/scene/camera_path.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/json_fields.h"
#include "util/error.h"

namespace clvr {
namespace {

using nlohmann::json;

constexpr int kMaxFrames = 100000;

glm::dvec3 vec3Field(const json& obj, const char* key, const std::string& what) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(fmt(what, ": missing field '", key, "' (expected [x, y, z])"));
  if (!it->is_array() || it->size() != 3)
    throw InputError(fmt(what, ": field '", key, "' is ", jsonSnippet(*it), " (expected [x, y, z])"));
  glm::dvec3 v;
  for (int a = 0; a < 3; ++a) {
    const json& e = (*it)[size_t(a)];
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      throw InputError(fmt(what, ": field '", key, "' is ", jsonSnippet(*it), " (expected three finite numbers)"));
    v[a] = e.get<double>();
  }
  return v;
}

/// One keyframe as (az, el, dist) or (eye, center, up).
struct Key {
  bool orbit = false;
  glm::dvec3 a, b, c;
};

Key parseKey(const json& k, const std::string& what) {
  if (!k.is_object()) throw InputError(fmt(what, " is ", jsonSnippet(k), " (expected an object)"));
  Key key;
  key.orbit = k.contains("orbit");
  if (key.orbit) {
    rejectUnknownFields(k, {"orbit"}, what);
    key.a = vec3Field(k, "orbit", what);
    if (!(key.a.z > 0.0)) throw InputError(fmt(what, ": orbit distance ", key.a.z, " must be positive"));
  } else {
    rejectUnknownFields(k, {"eye", "center", "up"}, what);
    key.a = vec3Field(k, "eye", what);
    key.b = vec3Field(k, "center", what);
    key.c = vec3Field(k, "up", what);
  }
  return key;
}

CameraSpec cameraAt(const Key& k, const CameraSpec& base) {
  CameraSpec c = base;
  if (k.orbit) {
    c.eye.reset(), c.center.reset(), c.up.reset();
    c.azimuth = k.a.x, c.elevation = k.a.y, c.distance = k.a.z;
  } else {
    c.eye = k.a, c.center = k.b, c.up = k.c;
  }
  return c;
}

}  // namespace

std::vector<CameraSpec> turntable(const CameraSpec& base, int frames) {
  if (frames < 1 || frames > kMaxFrames) throw InputError(fmt("--frames ", frames, ": expected 1..", kMaxFrames));
  if (base.eye) throw InputError("--frames turns the orbit camera: give --orbit, not --eye (or use --camera-path)");
  std::vector<CameraSpec> cams;
  for (int k = 0; k < frames; ++k) {
    CameraSpec c = base;
    c.azimuth = base.azimuth + double(k) * 360.0 / double(frames);
    cams.push_back(c);
  }
  return cams;
}

std::vector<CameraSpec> parseCameraPath(const json& path, const std::string& what, const CameraSpec& base) {
  rejectUnknownFields(path, {"keyframes", "frames"}, what);
  const auto it = path.find("keyframes");
  if (it == path.end() || !it->is_array() || it->empty())
    throw InputError(fmt(what, ": expected \"keyframes\": a non-empty array of {\"orbit\": [az, el, dist]} or "
                           "{\"eye\", \"center\", \"up\"} objects"));
  std::vector<Key> keys;
  for (size_t i = 0; i < it->size(); ++i) {
    keys.push_back(parseKey((*it)[i], fmt(what, ": keyframe ", i)));
    if (keys.back().orbit != keys.front().orbit)
      throw InputError(fmt(what, ": keyframe ", i, " mixes orbit and eye/center/up keyframes (use one kind)"));
  }
  const int frames = int(optionalInt(path, "frames", what, int64_t(keys.size()), 1, kMaxFrames));
  std::vector<CameraSpec> cams;
  for (int f = 0; f < frames; ++f) {
    // Frame f sits at u in [0, keys - 1] along the path, evenly spaced.
    const double u = frames == 1 ? 0.0 : double(f) * double(keys.size() - 1) / double(frames - 1);
    const size_t i = std::min(size_t(u), keys.size() - 1);
    const size_t j = std::min(i + 1, keys.size() - 1);
    const double w = u - double(i);
    Key k = keys[i];
    k.a = (1.0 - w) * keys[i].a + w * keys[j].a;
    k.b = (1.0 - w) * keys[i].b + w * keys[j].b;
    k.c = (1.0 - w) * keys[i].c + w * keys[j].c;
    cams.push_back(cameraAt(k, base));
  }
  return cams;
}

std::vector<CameraSpec> loadCameraPath(const std::string& file, const CameraSpec& base) {
  return parseCameraPath(readJsonObject(file), fmt("--camera-path ", file), base);
}

std::string sequenceFrameName(const std::string& output, int k) {
  const std::filesystem::path p(output);
  char index[16];
  std::snprintf(index, sizeof index, "_%04d", k);
  return (p.parent_path() / (p.stem().string() + index + p.extension().string())).string();
}

}  // namespace clvr
