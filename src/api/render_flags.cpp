// Render flags from text to RenderSettings, with the CLI's messages (moved
// here from the CLI's runRender so the API and the Python module share it).
#include "api/render_flags.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "render/scene/projection.h"
#include "mpi/composite_schedule.h"
#include "render/scene/camera_path.h"
#include "render/opencl/kernel_variant.h"
#include "render/scene/shading.h"
#include "util/byte_size.h"
#include "util/image_size.h"
#include "io/header_text.h"
#include "store/store_source.h"
#include "store/value_histogram.h"
#include "util/error.h"

namespace clvr {
namespace {

/// The camera flags: a look-at camera (--eye, --center, --up) or an orbit.
void parseCamera(const std::map<std::string, std::string>& f, RenderSettings& s) {
  const auto get = [&](const char* k) { const auto it = f.find(k); return it == f.end() ? std::string() : it->second; };
  const std::string eye = get("eye"), center = get("center"), up = get("up"), orbit = get("orbit");
  if (!eye.empty() || !center.empty() || !up.empty()) {
    if (eye.empty()) throw InputError("--center and --up need --eye");
    s.camera.eye = parseVec3(eye, "--eye");
    if (!center.empty()) s.camera.center = parseVec3(center, "--center");
    if (!up.empty()) s.camera.up = parseVec3(up, "--up");
  }
  if (!orbit.empty()) {
    if (!eye.empty()) throw InputError("--orbit and --eye are exclusive: give one camera");
    std::string o3 = orbit;
    if (std::count(o3.begin(), o3.end(), ',') == 1) o3 += ",3";
    const glm::dvec3 a = parseVec3(o3, "--orbit");
    s.camera.azimuth = a.x;
    s.camera.elevation = a.y;
    s.camera.distance = a.z;
  }
}

void parseLod(const std::string& lod, RenderSettings& s) {
  if (lod == "auto") {
    s.lod = -1;
    return;
  }
  try {
    size_t used = 0;
    s.lod = std::stoi(lod, &used);
    if (used != lod.size() || s.lod < 0) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw InputError(fmt("--lod '", lod, "': expected auto or a level number >= 0"));
  }
}

/// The choice flags (--storage, --filter, --classify).
void parseChoice(const std::string& name, const std::string& v, RenderSettings& s) {
  if (name == "storage") {
    if (v == "image") s.storage = StorageChoice::Image;
    else if (v == "buffer") s.storage = StorageChoice::Buffer;
    else if (v == "auto") s.storage = StorageChoice::Auto;
    else throw InputError(fmt("--storage '", v, "': expected image, buffer or auto"));
  } else if (name == "filter") {
    if (v == "manual") s.filter = Filter::Manual;
    else if (v == "hardware") s.filter = Filter::Hardware;
    else throw InputError(fmt("--filter '", v, "': expected hardware or manual"));
  } else if (name == "classify") {
    if (v == "preintegrated") s.classify = Classify::Preintegrated;
    else if (v == "post") s.classify = Classify::Post;
    else throw InputError(fmt("--classify '", v, "': expected post or preintegrated"));
  } else if (name == "mode") {
    if (v == "composite") s.mode = RenderMode::Composite;
    else if (v == "mip") s.mode = RenderMode::Mip;
    else if (v == "minip") s.mode = RenderMode::Minip;
    else if (v == "average") s.mode = RenderMode::Average;
    else if (v == "iso") s.mode = RenderMode::Iso;
    else throw InputError(fmt("--mode '", v, "': expected composite, mip, minip, average or iso"));
  }
}

/// --material KA,KD,KS,P: each coefficient >= 0, the exponent > 0.
Material parseMaterial(const std::string& v) {
  const auto bad = [&] { return InputError(fmt("--material '", v, "': expected KA,KD,KS,P with KA,KD,KS >= 0 and P > 0")); };
  if (std::count(v.begin(), v.end(), ',') != 3) throw bad();
  double c[4];
  size_t at = 0;
  for (int i = 0; i < 4; ++i) {
    const size_t end = i < 3 ? v.find(',', at) : v.size();
    try {
      size_t used = 0;
      const std::string part = v.substr(at, end - at);
      c[i] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(c[i])) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw bad();
    }
    at = end + 1;
  }
  if (c[0] < 0 || c[1] < 0 || c[2] < 0 || !(c[3] > 0)) throw bad();
  return Material{float(c[0]), float(c[1]), float(c[2]), float(c[3])};
}

/// --window LO,HI (LO < HI) or auto.
void parseWindow(const std::string& v, RenderRequest& r) {
  r.window = v;
  if (v == "auto") {
    r.window_auto = true;
    return;
  }
  const size_t comma = v.find(',');
  if (comma == std::string::npos || v.find(',', comma + 1) != std::string::npos)
    throw InputError(fmt("--window '", v, "': expected LO,HI (two numbers) or auto"));
  double lo = 0, hi = 0;
  try {
    lo = parseNumber(v.substr(0, comma), "--window");
    hi = parseNumber(v.substr(comma + 1), "--window");
  } catch (const InputError&) {
    throw InputError(fmt("--window '", v, "': expected LO,HI (two numbers) or auto"));
  }
  if (!(lo < hi)) throw InputError(fmt("--window '", v, "': LO must be below HI"));
  r.window_range = std::array<double, 2>{lo, hi};
}

/// The value histogram --window auto reads: the store's, else counted now.
std::optional<ValueHistogram> windowHistogram(const BrickSource& src) {
  if (const auto* store = dynamic_cast<const StoreSource*>(&src))
    if (auto h = readHistogramFile(store->path())) return h;
  return scanSourceHistogram(src);
}

}  // namespace

std::string canonicalFlag(const std::string& name) {
  std::string n = name.substr(std::min(name.find_first_not_of('-'), name.size()));
  std::replace(n.begin(), n.end(), '_', '-');
  return n;
}

const std::vector<std::string>& renderFlagList() {
  static const std::vector<std::string> names{
      "size",   "eye",    "center", "up",         "orbit",     "fov",       "ortho",        "tf",
      "step",   "ert",    "device-mem", "host-mem", "storage", "filter",    "classify",     "background",
      "device", "reference", "lod", "lod-pixels", "partition", "skip-corrupt", "no-cull", "kernel",
      "frames", "camera-path", "mode", "iso", "iso-color", "shading", "material", "tf-name", "window",
      "composite"};
  return names;
}

bool parseSwitch(const std::string& text, const std::string& flag) {
  if (text.empty() || text == "true" || text == "1" || text == "on" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return false;
  throw InputError(fmt(flag, " '", text, "': expected true or false"));
}

double parseNumber(const std::string& text, const std::string& flag) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw InputError(fmt(flag, " '", text, "': expected a number"));
  return v;
}

int64_t parseInteger(const std::string& text, const std::string& flag) {
  size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw InputError(fmt(flag, " '", text, "': expected an integer"));
  return int64_t(v);
}

RenderRequest parseRenderFlags(const FlagList& flags) {
  std::map<std::string, std::string> f;
  const auto& known = renderFlagList();
  for (const auto& [raw_name, text] : flags) {
    const std::string name = canonicalFlag(raw_name);
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(fmt("--", name, ": not a render option"));
    f[name] = text;  // the last one given wins, as on the command line
  }
  RenderRequest r;
  RenderSettings& s = r.settings;
  for (const auto& [name, v] : f) {
    const std::string flag = "--" + name;
    if (name == "size") parseImageSize(v, flag, s.width, s.height);
    else if (name == "fov") s.camera.fov = parseNumber(v, flag);
    else if (name == "ortho") s.camera.ortho_half_height = parseNumber(v, flag);
    else if (name == "tf") r.tf = v;
    else if (name == "step") s.step = parseNumber(v, flag);
    else if (name == "ert") s.ert = float(parseNumber(v, flag));
    else if (name == "device-mem") s.device_mem = parseBytes(v, flag);
    else if (name == "host-mem") s.host_mem = parseBytes(v, flag);
    else if (name == "storage" || name == "filter" || name == "classify" || name == "mode") parseChoice(name, v, s);
    else if (name == "iso") s.iso = v.empty() ? std::numeric_limits<double>::quiet_NaN() : parseNumber(v, flag);
    else if (name == "iso-color") s.iso_color = parseVec3(v, flag);
    else if (name == "shading") s.shading = parseSwitch(v, flag);
    else if (name == "material") s.material = parseMaterial(v);
    else if (name == "tf-name") r.tf_name = v;
    else if (name == "window") parseWindow(v, r);
    else if (name == "composite") r.composite = compositeSchemeName(parseCompositeScheme(v));
    else if (name == "background") s.background = parseVec3(v, flag);
    else if (name == "device") r.device = int(parseInteger(v, flag));
    else if (name == "reference") r.reference = parseSwitch(v, flag);
    else if (name == "lod") parseLod(v, s);
    else if (name == "lod-pixels") s.lod_pixels = parseNumber(v, flag);
    else if (name == "partition") s.partition = v;
    else if (name == "skip-corrupt") s.skip_corrupt = parseSwitch(v, flag);
    else if (name == "no-cull") s.cull = !parseSwitch(v, flag);
    else if (name == "kernel") s.kernel = parseKernelChoice(v);
    else if (name == "frames") r.frames = int(parseInteger(v, flag));
    else if (name == "camera-path") r.camera_path = v;
  }
  parseCamera(f, s);
  if (s.step < 0.0 || !std::isfinite(s.step)) throw InputError(fmt("--step ", s.step, ": expected a positive number"));
  if (!(s.ert > 0.0f && s.ert <= 1.0f)) throw InputError(fmt("--ert ", s.ert, ": expected a value in (0, 1]"));
  if (!(s.lod_pixels > 0.0)) throw InputError("--lod-pixels: expected a positive number of pixels");
  if (s.mode == RenderMode::Iso && std::isnan(s.iso)) throw InputError("--mode iso needs --iso VALUE");
  if (s.mode != RenderMode::Iso && !std::isnan(s.iso)) throw InputError("--iso needs --mode iso");
  checkProjectionSettings(s);
  return r;
}

void resolveForVolume(RenderRequest& r, const BrickSource& src, bool demo) {
  RenderSettings& s = r.settings;
  const VolumeInfo& v = src.info();
  if (s.step > 0.0 && s.step < 1e-4 * std::min({v.spacing.x, v.spacing.y, v.spacing.z}))
    throw InputError(fmt("--step ", s.step, ": below 1e-4 of the spacing; that many samples is not a render"));
  checkIsoStep(s, v.spacing);  // the default step depends on the spacing, so this waits for the volume
  // Presets span the data's value range: the dtype's range for integers, the
  // bricks' recorded range (else 0..1) for floats.
  double vlo = 0.0, vhi = 255.0;
  if (v.dtype == DType::U16) vhi = 65535.0;
  if (v.dtype == DType::I16) vlo = -32768.0, vhi = 32767.0;
  if (v.dtype == DType::F32) {
    vlo = 0.0, vhi = 1.0;
    bool first = true;
    for (int64_t i = 0; i < src.brickCount(); ++i) {
      const BrickInfo& b = src.brick(i);
      if (!b.has_range) continue;
      vlo = first ? b.vmin : std::min<double>(vlo, b.vmin);
      vhi = first ? b.vmax : std::max<double>(vhi, b.vmax);
      first = false;
    }
    if (!(vhi > vlo)) vhi = vlo + 1.0;
  }
  if (r.window_auto) {
    const std::optional<ValueHistogram> h = windowHistogram(src);
    if (!h) throw InputError(fmt("--window auto: ", src.describe(), " has no finite value to take percentiles of"));
    const double p1 = h->percentile(0.01), p99 = h->percentile(0.99);
    if (!(p1 < p99))
      throw InputError(fmt("--window auto: the 1st and 99th percentiles of ", src.describe(), " are both ", p1,
                           "; give --window LO,HI"));
    r.window_range = std::array<double, 2>{p1, p99};
  }
  s.tf = loadTransferFunction(r.tf.empty() ? (demo ? "demo" : "grey") : r.tf, r.tf_name, r.window_range, vlo, vhi);
}

std::vector<CameraSpec> RenderRequest::cameras() const {
  if (frames >= 0 && !camera_path.empty()) throw InputError("--frames and --camera-path are exclusive");
  if (frames >= 0) return turntable(settings.camera, frames);
  if (!camera_path.empty()) return loadCameraPath(camera_path, settings.camera);
  return {settings.camera};
}

}  // namespace clvr
