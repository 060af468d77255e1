// The `clvr` command line: render, convert and devices. Every error ends here
// as one line on stderr and a non-zero exit; outputs are written atomically
// after the work succeeds, so a failure leaves no file behind.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "cl/cl_error.h"
#include "cl/device_context.h"
#include "cli/options.h"
#include "image/image_writer.h"
#include "io/procedural.h"
#include "io/converting_reader.h"
#include "io/open_volume.h"
#include "render/cl_renderer.h"
#include "render/reference_renderer.h"
#include "store/memory_source.h"
#include "store/pyramid.h"
#include "store/region_source.h"
#include "store/stale_debris.h"
#include "store/store_source.h"
#include "store/store_verify.h"
#include "store/volume_summary.h"
#include "util/error.h"

namespace clvr {
namespace {

constexpr int64_t kDemoSize = 128;
// An input read in place (any format but a store) gets 32^3 virtual bricks,
// small enough for tight device budgets; a store keeps the bricks it was
// written with.
constexpr int64_t kInPlaceBrick = 32;

std::unique_ptr<BrickSource> openLevel0(const RenderOptions& o);

/// The input's brick sources: level 0 first, then any pyramid levels.
std::vector<std::unique_ptr<BrickSource>> openInput(const RenderOptions& o) {
  std::vector<std::unique_ptr<BrickSource>> levels;
  if (!o.demo && !o.input.empty() && isStore(o.input)) {
    for (auto& l : openPyramid(o.input)) levels.push_back(std::move(l));
    return levels;
  }
  levels.push_back(openLevel0(o));
  return levels;
}

std::unique_ptr<BrickSource> openLevel0(const RenderOptions& o) {
  if (o.demo) {
    VolumeInfo v;
    v.dims = {kDemoSize, kDemoSize, kDemoSize};
    v.dtype = DType::U8;
    return std::make_unique<MemorySource>(sampleField(v, demoField), v, 32, 2);
  }
  if (o.input.empty()) throw InputError("render: give an input (store, volume file, image slices) or --demo");
  if (isStore(o.input)) return std::make_unique<StoreSource>(o.input);
  return std::make_unique<RegionSource>(openVolume(o.input, o.raw), kInPlaceBrick, 2);
}

/// Writes `text` to `path` through a temporary file and a rename.
void writeTextAtomically(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  const std::filesystem::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw InputError(fmt("--stats '", path, "': cannot write the file"));
    }
  }
  std::filesystem::rename(tmp, target);
}

void addRawFlags(CLI::App* cmd, RawFlags& raw) {
  cmd->add_option("--dims", raw.dims, "raw input: samples per axis X,Y,Z");
  cmd->add_option("--dtype", raw.dtype, "raw input: uint8, int8, uint16, int16, uint32, int32, float32 or float64");
  cmd->add_option("--spacing", raw.spacing, "sample spacing SX,SY,SZ (raw default 1,1,1; overrides a header's)");
  cmd->add_option("--origin", raw.origin, "world position of sample 0 (raw default 0,0,0; overrides a header's)");
  cmd->add_option("--header", raw.header_bytes, "raw input: bytes to skip before the samples");
  cmd->add_flag("--big-endian", raw.big_endian, "raw input: samples are big-endian");
}

int runRender(RenderOptions& o, const std::string& size, const std::string& eye, const std::string& center,
              const std::string& up, const std::string& orbit, const std::string& device_mem,
              const std::string& host_mem, const std::string& storage, const std::string& filter,
              const std::string& classify, const std::string& background) {
  RenderSettings& s = o.settings;
  checkImagePath(o.output);
  {
    const auto x = size.find('x');
    size_t used = 0;
    try {
      if (x == std::string::npos) throw std::invalid_argument("");
      s.width = std::stoi(size.substr(0, x), &used);
      if (used != x) throw std::invalid_argument("");
      s.height = std::stoi(size.substr(x + 1), &used);
      if (used != size.size() - x - 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw InputError(fmt("--size '", size, "': expected WIDTHxHEIGHT, e.g. 512x512"));
    }
    if (s.width <= 0 || s.height <= 0 || s.width > 16384 || s.height > 16384)
      throw InputError(fmt("--size '", size, "': each side must be in 1..16384"));
  }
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
  if (!device_mem.empty()) s.device_mem = parseBytes(device_mem, "--device-mem");
  if (!host_mem.empty()) s.host_mem = parseBytes(host_mem, "--host-mem");
  if (storage == "image") s.storage = StorageChoice::Image;
  else if (storage == "buffer") s.storage = StorageChoice::Buffer;
  else if (storage != "auto") throw InputError(fmt("--storage '", storage, "': expected image, buffer or auto"));
  if (filter == "manual") s.filter = Filter::Manual;
  else if (filter != "hardware") throw InputError(fmt("--filter '", filter, "': expected hardware or manual"));
  if (classify == "preintegrated") s.classify = Classify::Preintegrated;
  else if (classify != "post") throw InputError(fmt("--classify '", classify, "': expected post or preintegrated"));
  if (!background.empty()) s.background = parseVec3(background, "--background");
  if (s.step < 0.0 || !std::isfinite(s.step)) throw InputError(fmt("--step ", s.step, ": expected a positive number"));
  if (!(s.ert > 0.0f && s.ert <= 1.0f)) throw InputError(fmt("--ert ", s.ert, ": expected a value in (0, 1]"));

  const std::vector<std::unique_ptr<BrickSource>> levels = openInput(o);
  const BrickSource* src = levels[0].get();
  const VolumeInfo& v = src->info();
  if (s.step > 0.0 && s.step < 1e-4 * std::min({v.spacing.x, v.spacing.y, v.spacing.z}))
    throw InputError(fmt("--step ", s.step, ": below 1e-4 of the spacing; that many samples is not a render"));
  // Presets span the data's value range: the dtype's range for integers, the
  // bricks' recorded range (else 0..1) for floats.
  double vlo = 0.0, vhi = 255.0;
  if (v.dtype == DType::U16) vhi = 65535.0;
  if (v.dtype == DType::I16) vlo = -32768.0, vhi = 32767.0;
  if (v.dtype == DType::F32) {
    vlo = 0.0, vhi = 1.0;
    bool first = true;
    for (int64_t i = 0; i < src->brickCount(); ++i) {
      const BrickInfo& b = src->brick(i);
      if (!b.has_range) continue;
      vlo = first ? b.vmin : std::min<double>(vlo, b.vmin);
      vhi = first ? b.vmax : std::max<double>(vhi, b.vmax);
      first = false;
    }
    if (!(vhi > vlo)) vhi = vlo + 1.0;
  }
  s.tf = loadTransferFunction(o.tf.empty() ? (o.demo ? "demo" : "grey") : o.tf, vlo, vhi);

  RenderStats stats;
  ImageRGBA img;
  if (o.reference) {
    img = renderReference(*src, s, &stats);
  } else {
    DeviceContext dev(o.device);
    std::vector<const BrickSource*> ptrs;
    for (const auto& l : levels) ptrs.push_back(l.get());
    img = renderOpenCL(ptrs, dev, s, &stats);
  }
  for (const std::string& w : stats.warnings) std::cerr << "clvr: warning: " << w << "\n";
  writeImage(o.output, img, s.background);
  if (!o.stats.empty()) writeTextAtomically(o.stats, stats.toJson().dump(2) + "\n");
  std::cerr << "clvr: wrote " << o.output << " (" << s.width << "x" << s.height << ", " << stats.blocks_rendered
            << " of " << stats.blocks_total << " blocks, " << stats.total_s << " s on " << stats.device << ")\n";
  return 0;
}

int runInfo(const std::string& path, const RawFlags& raw, bool scan, bool json) {
  const VolumeSummary summary = summarizeVolume(path, raw, scan);
  std::cout << (json ? summary.toJson().dump(2) + "\n" : summary.toText());
  return 0;
}

/// Prints each bad brick as it is found and a closing line; exit 1 if any.
int runVerify(const std::string& store) {
  const VerifyReport r = verifyStore(store, [&](const BadBrick& b) {
    std::cerr << "clvr: verify: " << store << (b.level ? fmt("/lod", b.level) : "") << ": brick " << b.index
              << " is corrupt: " << b.reason << "\n";
  });
  for (const std::string& p : r.problems) std::cerr << "clvr: verify: " << store << ": " << p << "\n";
  const double mbs = r.seconds > 0 ? double(r.bytes) / r.seconds / 1e6 : 0.0;
  if (r.ok()) {
    std::cerr << "clvr: verify: " << store << ": ok, " << r.bricks << " bricks in " << r.levels << " levels, "
              << r.bytes << " bytes in " << r.seconds << " s (" << mbs << " MB/s)\n";
    return 0;
  }
  std::cerr << "clvr: error: verify " << store << ": " << r.bad.size() << " of " << r.bricks
            << " bricks corrupt" << (r.problems.empty() ? "" : fmt(", ", r.problems.size(), " store problems"))
            << "\n";
  return 1;
}

int run(int argc, char** argv) {
  CLI::App app{"clvr: out-of-core OpenCL volume renderer"};
  app.require_subcommand(1);

  RenderOptions ro;
  std::string size = "512x512", eye, center, up, orbit, device_mem, host_mem, storage = "auto", filter = "hardware",
              classify = "post", background;
  CLI::App* render = app.add_subcommand("render", "render a volume to an image");
  render->add_option("input", ro.input, "store, .json sidecar, raw file (with --dims/--dtype), .nrrd/.nhdr, .nii[.gz], .mha/.mhd, .tif, or a folder/glob of slices");
  render->add_flag("--demo", ro.demo, "render the built-in procedural volume (no input file)");
  render->add_option("-o,--output", ro.output, "output image (.png, .jpg, .exr, .tif)")->required();
  render->add_option("--size", size, "image size WxH (default 512x512)");
  render->add_option("--eye", eye, "camera position X,Y,Z (world units)");
  render->add_option("--center", center, "point looked at X,Y,Z (default: the volume's centre)");
  render->add_option("--up", up, "up vector X,Y,Z (default 0,0,1)");
  render->add_option("--orbit", orbit, "AZ,EL[,DIST]: orbit camera in degrees, DIST in bounding radii (default 30,20,3)");
  render->add_option("--fov", ro.settings.camera.fov, "vertical field of view, degrees (default 30)");
  render->add_option("--ortho", ro.settings.camera.ortho_half_height, "parallel projection of this half height");
  render->add_option("--tf", ro.tf, "transfer function: JSON file or preset grey|fire|bone|demo");
  render->add_option("--step", ro.settings.step, "sample distance, world units (default half the smallest spacing)");
  render->add_option("--ert", ro.settings.ert, "early ray termination opacity in (0, 1] (default 1: only when opaque)");
  render->add_option("--device-mem", device_mem, "device memory budget, e.g. 512M (default: half the device's)");
  render->add_option("--host-mem", host_mem, "host brick cache budget (default 1G)");
  render->add_option("--storage", storage, "block storage on the device: image|buffer|auto (default auto)");
  render->add_option("--filter", filter, "image interpolation: hardware|manual (default hardware)");
  render->add_option("--classify", classify,
                     "post (the transfer function at each sample, default) or preintegrated (each segment "
                     "between samples integrated, Engel et al. 2001)");
  render->add_option("--background", background, "background colour R,G,B in [0,1] (default 0,0,0)");
  render->add_option("--stats", ro.stats, "write render statistics as JSON to this file");
  render->add_option("--device", ro.device, "OpenCL device index (see 'clvr devices'; default: first GPU, else first)");
  render->add_flag("--reference", ro.reference, "render with the C++ in-core reference renderer");
  std::string lod = "0";
  render->add_option("--lod", lod, "pyramid level: 0 (full resolution, default), N, or auto (per block, see --lod-pixels)");
  render->add_option("--lod-pixels", ro.settings.lod_pixels, "auto LOD: largest projected voxel in pixels (default 1)");
  render->add_option("--partition", ro.settings.partition, "semi (default), octree or uniform:EDGE, to compare partitions");
  render->add_flag("--skip-corrupt", ro.settings.skip_corrupt,
                   "leave out blocks whose bricks fail their checksum (saying so) instead of stopping");
  bool no_cull = false;
  render->add_flag("--no-cull", no_cull, "render every block and sample (no empty, frustum, occlusion or macro-cell culling)");
  addRawFlags(render, ro.raw);

  ConvertCommand cc;
  std::string mem;
  CLI::App* convert = app.add_subcommand("convert", "divide a volume into a bricked store");
  convert->add_option("input", cc.input, "volume: .json sidecar, raw file (with --dims/--dtype), .nrrd/.nhdr, .nii[.gz], .mha/.mhd, .tif, or a folder/glob of slices")->required();
  convert->add_option("output", cc.output, "store directory to create")->required();
  convert->add_option("--brick", cc.options.brick_size, "brick edge in samples (default 64)");
  convert->add_option("--ghost", cc.options.ghost, "ghost voxels on every inner face (default 2)");
  convert->add_option("--mem", mem, "memory budget of the pass (default 256M)");
  std::string levels_arg = "auto";
  convert->add_option("--levels", levels_arg,
                      "pyramid levels of half resolution: auto (until one brick holds a level) or N; 0 for none");
  addRawFlags(convert, cc.raw);

  app.add_subcommand("devices", "list the OpenCL devices");

  std::string info_path;
  RawFlags info_raw;
  bool info_scan = false, info_json = false;
  CLI::App* info = app.add_subcommand("info", "show what a store or volume file holds");
  info->add_option("path", info_path, "store directory or any input clvr reads")->required();
  info->add_flag("--scan", info_scan, "read every sample once for the value range and histogram");
  info->add_flag("--json", info_json, "print one JSON object instead of text");
  addRawFlags(info, info_raw);

  std::string verify_path;
  CLI::App* verify = app.add_subcommand("verify", "check every brick of a store against its checksum");
  verify->add_option("store", verify_path, "store directory")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  ro.settings.cull = !no_cull;
  if (lod == "auto") {
    ro.settings.lod = -1;
  } else {
    try {
      size_t used = 0;
      ro.settings.lod = std::stoi(lod, &used);
      if (used != lod.size() || ro.settings.lod < 0) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw InputError(fmt("--lod '", lod, "': expected auto or a level number >= 0"));
    }
  }
  if (!(ro.settings.lod_pixels > 0.0)) throw InputError("--lod-pixels: expected a positive number of pixels");
  if (render->parsed())
    return runRender(ro, size, eye, center, up, orbit, device_mem, host_mem, storage, filter, classify, background);
  if (info->parsed()) return runInfo(info_path, info_raw, info_scan, info_json);
  if (verify->parsed()) return runVerify(verify_path);
  if (convert->parsed()) {
    if (!mem.empty()) cc.options.mem_bytes = parseBytes(mem, "--mem");
    for (const std::string& d : removeStaleDebris(cc.output))
      std::cerr << "clvr: removed '" << d << "', left by a conversion that was killed\n";
    if (std::filesystem::exists(cc.output))
      throw InputError(fmt("'", cc.output, "' already exists; remove it or choose another name"));
    const std::unique_ptr<RegionReader> reader = openVolume(cc.input, cc.raw);
    int levels = 0;  // auto
    if (levels_arg != "auto") {
      try {
        size_t used = 0;
        levels = std::stoi(levels_arg, &used);
        if (used != levels_arg.size() || levels < 0 || levels > 20) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw InputError(fmt("--levels '", levels_arg, "': expected auto or a number of levels in 0..20"));
      }
      if (levels == 0) levels = -1;  // none
    }
    // Level 0 and the pyramid are built under a partial name and renamed
    // together, so OUT appears complete or not at all.
    const std::string partial = cc.output + ".partial-" + std::to_string(::getpid());
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const ConvertReport r = convertToStore(*reader, partial, cc.options);
      const int built = levels < 0 ? 0 : buildPyramid(partial, levels, cc.options);
      std::filesystem::rename(partial, cc.output);
      std::cerr << "clvr: wrote " << cc.output << ": " << r.bricks << " bricks, " << built << " pyramid levels, "
                << r.bytes_read << " bytes read, " << r.bytes_written << " written (level 0) in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove_all(partial, ec);
      throw;
    }
    if (const auto* conv = dynamic_cast<const ConvertingReader*>(reader.get())) {
      const NonFiniteReport nf = conv->nonFinite();
      if (nf.scanned)
        std::cerr << "clvr: replaced " << nf.nan << " NaN and " << nf.neg_inf << " -Inf samples by " << nf.min_finite
                  << " and " << nf.pos_inf << " +Inf samples by " << nf.max_finite
                  << " (the volume's finite range)\n";
    }
    return 0;
  }
  const auto devices = listDevices();
  if (devices.empty()) throw InputError("no OpenCL device found: install an OpenCL driver (e.g. pocl-opencl-icd)");
  for (const auto& line : devices) std::cout << line << "\n";
  return 0;
}

}  // namespace
}  // namespace clvr

int main(int argc, char** argv) {
  try {
    return clvr::run(argc, argv);
  } catch (const cl::Error& e) {
    std::cerr << "clvr: error: " << clvr::describeClError(e) << "\n";
  } catch (const std::exception& e) {
    std::string msg = e.what();
    std::cerr << "clvr: error: " << msg << (msg.empty() || msg.back() != '\n' ? "\n" : "");
  }
  return 1;
}
