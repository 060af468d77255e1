// The `clvr` command line: render, convert, devices, info and verify. render,
// convert and devices go through the public API (include/clvr/clvr.h): CLI11
// collects each flag's text and the API's one parser checks it. Every error
// ends here as one line on stderr and a non-zero exit; outputs are written
// atomically after the work succeeds, so a failure leaves no file behind.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "cl/cl_error.h"
#include "clvr/clvr.h"
#include "io/open_volume.h"
#include "render/scene/camera_path.h"
#include "render/scene/tf_presets.h"
#include "store/store_verify.h"
#include "store/volume_summary.h"
#include "util/error.h"
#include "util/progress.h"
#ifdef CLVR_WITH_MPI
#include <mpi.h>

#include "api/distributed_render.h"
#include "mpi/mpi_failure.h"
#include "mpi/mpi_render.h"
#include "mpi/mpi_session.h"
#endif

namespace clvr {
namespace {

/// Flag texts as CLI11 fills them, by name without dashes; only flags given
/// on the command line reach the API (so its defaults stay the defaults).
class FlagTexts {
 public:
  /// Adds `--name` taking a value.
  CLI::Option* text(CLI::App* cmd, const std::string& name, const std::string& help) {
    return remember(name, cmd->add_option("--" + name, texts_[name], help));
  }
  /// Adds the switch `--name`.
  CLI::Option* flag(CLI::App* cmd, const std::string& name, const std::string& help) {
    return remember(name, cmd->add_flag("--" + name, switches_[name], help));
  }
  /// The flags given, as the API's Options.
  Options given() const {
    Options o;
    for (const auto& [name, opt] : options_)
      if (opt->count() > 0) o.set(name, texts_.count(name) ? texts_.at(name) : "true");
    return o;
  }

 private:
  CLI::Option* remember(const std::string& name, CLI::Option* opt) {
    options_.emplace_back(name, opt);
    return opt;
  }
  std::map<std::string, std::string> texts_;  // map nodes stay put: CLI11 keeps pointers to them
  std::map<std::string, bool> switches_;
  std::vector<std::pair<std::string, CLI::Option*>> options_;
};

/// What --progress and --quiet ask of a command's stderr.
struct Verbosity {
  bool progress = false, quiet = false;
  ProgressMode mode() const { return progressModeFor(::isatty(2) == 1, progress, quiet); }
};

void addVerbosity(CLI::App* cmd, Verbosity& v) {
  cmd->add_flag("--progress", v.progress, "show progress on stderr even when it is not a terminal (plain lines)");
  cmd->add_flag("--quiet", v.quiet, "print nothing but errors (no progress, warnings or summary)");
}

/// A callback drawing `bar`, which restarts its line when the stage or frame changes.
ProgressCallback drawOn(ProgressBar& bar) {
  auto last = std::make_shared<std::string>();
  return [&bar, last](const Progress& p) {
    const std::string label = p.frames > 1 ? fmt(p.stage, " frame ", p.frame, "/", p.frames) : p.stage;
    if (label != *last) bar.restart(label), *last = label;
    bar.update(p.done, p.total);
  };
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

/// The raw-input flags for `info` (read as RawFlags by summarizeVolume).
void addRawFlags(CLI::App* cmd, RawFlags& raw) {
  cmd->add_option("--dims", raw.dims, "raw input: samples per axis X,Y,Z");
  cmd->add_option("--dtype", raw.dtype, "raw input: uint8, int8, uint16, int16, uint32, int32, float32 or float64");
  cmd->add_option("--spacing", raw.spacing, "sample spacing SX,SY,SZ (raw default 1,1,1; overrides a header's)");
  cmd->add_option("--origin", raw.origin, "world position of sample 0 (raw default 0,0,0; overrides a header's)");
  cmd->add_option("--header", raw.header_bytes, "raw input: bytes to skip before the samples");
  cmd->add_flag("--big-endian", raw.big_endian, "raw input: samples are big-endian");
}

/// The same flags for render and convert, collected as text for the API.
void addRawFlags(CLI::App* cmd, FlagTexts& f) {
  f.text(cmd, "dims", "raw input: samples per axis X,Y,Z");
  f.text(cmd, "dtype", "raw input: uint8, int8, uint16, int16, uint32, int32, float32 or float64");
  f.text(cmd, "spacing", "sample spacing SX,SY,SZ (raw default 1,1,1; overrides a header's)");
  f.text(cmd, "origin", "world position of sample 0 (raw default 0,0,0; overrides a header's)");
  f.text(cmd, "header", "raw input: bytes to skip before the samples");
  f.flag(cmd, "big-endian", "raw input: samples are big-endian");
}

/// Splits `all` into the input flags and the rest.
std::pair<Options, Options> splitInputFlags(const Options& all) {
  const std::vector<std::string> input = inputFlagNames();
  Options in, rest;
  for (const auto& [name, text] : all.items()) {
    (std::find(input.begin(), input.end(), name) != input.end() ? in : rest).set(name, text);
    if (name == "host-mem") in.set(name, text);  // also decides whether the input is decoded into memory
  }
  return {in, rest};
}

struct RenderCommand {
  std::string input, output, stats;
  bool demo = false;
  FlagTexts flags;
  Verbosity verbosity;
};

int writeRender(const RenderCommand& c, const Options& settings, bool sequence, const std::vector<Image>& images,
                const Stats& total);

int runRender(const RenderCommand& c) {
  const auto [input_flags, settings] = splitInputFlags(c.flags.given());
  bool sequence = false;
  for (const auto& [name, text] : settings.items()) sequence = sequence || name == "frames" || name == "camera-path";
  const auto check = [&, &settings = settings] {
    checkSavePath(c.output);
    checkRenderSettings(settings);  // a bad flag fails before the input is read
  };
  const auto open = [&, &input_flags = input_flags] {
    return c.demo ? Volume::demo() : Volume::open(c.input, input_flags);
  };
#ifdef CLVR_WITH_MPI
  // Under mpirun every rank opens the volume and renders its region; rank 0
  // composites, writes and reports (src/mpi, README "MPI"). Each step that
  // may fail ends in the collective check, so one line names the rank.
  if (mpiActive()) {
    std::optional<Volume> volume;
    collectively([&] {
      check();
      volume.emplace(open());
    });
    const bool root = worldRank() == 0;
    if (root && !c.verbosity.quiet)
      for (const std::string& n : volume->notes()) std::cerr << "clvr: note: " << n << "\n";
    setDistributedRender(renderDistributed);  // renderSequence now renders across the ranks
    Stats total;
    const std::vector<Image> images = renderSequence(*volume, settings, nullptr, &total);
    return root ? writeRender(c, settings, sequence, images, total) : 0;
  }
#endif
  check();
  const Volume volume = open();
  if (!c.verbosity.quiet)
    for (const std::string& n : volume.notes()) std::cerr << "clvr: note: " << n << "\n";
  Stats total;
  ProgressBar bar(c.verbosity.mode(), "render", "blocks");
  const std::vector<Image> images = renderSequence(volume, settings, nullptr, &total, drawOn(bar));
  bar.finish();
  return writeRender(c, settings, sequence, images, total);
}

/// Writes the frames and the stats of a render, and says what it wrote.
int writeRender(const RenderCommand& c, const Options& settings, bool sequence, const std::vector<Image>& images,
                const Stats& total) {
  if (!c.verbosity.quiet)
    for (const std::string& w : total.warnings) std::cerr << "clvr: warning: " << w << "\n";
  // Frame k of a sequence is NAME_000k.EXT; a failed sequence leaves none behind.
  std::vector<std::string> written;
  try {
    for (size_t k = 0; k < images.size(); ++k) {
      const std::string name = sequence ? sequenceFrameName(c.output, int(k)) : c.output;
      saveImage(name, images[k], settings);
      written.push_back(name);
    }
    if (!c.stats.empty()) writeTextAtomically(c.stats, total.json + "\n");
  } catch (...) {
    for (const std::string& w : written) {
      std::error_code ec;
      std::filesystem::remove(w, ec);
    }
    throw;
  }
  if (!c.verbosity.quiet)
    std::cerr << "clvr: wrote " << (sequence ? fmt(images.size(), " frames ", written.front(), "..") : c.output)
              << " (" << images.front().width << "x" << images.front().height << ", " << total.blocks_rendered
              << " of " << total.blocks_total << " blocks, " << total.total_s << " s on " << total.device << ")\n";
  return 0;
}

struct ConvertCommand {
  std::string input, output;
  FlagTexts flags;
  Verbosity verbosity;
};

int runConvert(const ConvertCommand& c) {
  ProgressBar bar(c.verbosity.mode(), "convert", "bytes");
  const ConvertResult r = convert(c.input, c.output, c.flags.given(), drawOn(bar));
  bar.finish();
  if (c.verbosity.quiet) return 0;
  for (const std::string& note : r.notes) std::cerr << "clvr: " << note << "\n";
  std::cerr << "clvr: wrote " << c.output << ": " << r.bricks << " bricks, " << r.levels << " pyramid levels, "
            << r.bytes_read << " bytes read, " << r.bytes_written << " written (level 0) in " << r.seconds << " s\n";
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
              << (r.histogram ? "histogram, " : "") << r.bytes << " bytes in " << r.seconds << " s (" << mbs << " MB/s)\n";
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

  RenderCommand rc;
  FlagTexts& rf = rc.flags;
  CLI::App* render = app.add_subcommand("render", "render a volume to an image");
  render->add_option("input", rc.input, "store, .json sidecar, raw file (with --dims/--dtype), .nrrd/.nhdr, .nii[.gz], .mha/.mhd, .tif, or a folder/glob of slices");
  render->add_flag("--demo", rc.demo, "render the built-in procedural volume (no input file)");
  render->add_option("-o,--output", rc.output, "output image (.png, .jpg, .exr, .tif)")->required();
  rf.text(render, "size", "image size WxH (default 512x512)");
  rf.text(render, "eye", "camera position X,Y,Z (world units)");
  rf.text(render, "center", "point looked at X,Y,Z (default: the volume's centre)");
  rf.text(render, "up", "up vector X,Y,Z (default 0,0,1)");
  rf.text(render, "orbit", "AZ,EL[,DIST]: orbit camera in degrees, DIST in bounding radii (default 30,20,3)");
  rf.text(render, "fov", "vertical field of view, degrees (default 30)");
  rf.text(render, "ortho", "parallel projection of this half height");
  rf.text(render, "tf", "transfer function: JSON file (clvr points or a ParaView colour-map export), inline JSON points, "
          "or preset " + presetNameList());
  rf.text(render, "step", "sample distance, world units (default half the smallest spacing)");
  rf.text(render, "ert", "early ray termination opacity in (0, 1] (default 1: only when opaque)");
  rf.text(render, "device-mem", "device memory budget, e.g. 512M (default: half the device's)");
  rf.text(render, "host-mem", "host brick cache budget (default 1G)");
  rf.text(render, "storage", "block storage on the device: image|buffer|auto (default auto)");
  rf.text(render, "filter", "image interpolation: hardware|manual (default hardware)");
  rf.text(render, "classify",
          "post (the transfer function at each sample, default) or preintegrated (each segment "
          "between samples integrated, Engel et al. 2001)");
  rf.text(render, "mode", "composite (default), mip, minip, average or iso (with --iso)");
  rf.text(render, "iso", "isosurface value, in the data's units (--mode iso)");
  rf.text(render, "iso-color", "isosurface colour R,G,B in [0,1] (default: the transfer function's at --iso)");
  rf.flag(render, "shading", "gradient-shaded Blinn-Phong with a headlight");
  rf.text(render, "material", "shading KA,KD,KS,P (default 0.1,0.7,0.2,10, as VTK)");
  rf.text(render, "tf-name", "the entry of a ParaView colour-map file given to --tf");
  rf.text(render, "window",
          "LO,HI or auto (1st to 99th percentile of the value histogram): lay the transfer function over this value range");
  rf.text(render, "background", "background colour R,G,B in [0,1] (default 0,0,0)");
  render->add_option("--stats", rc.stats, "write render statistics as JSON to this file");
  rf.text(render, "device", "OpenCL device index (see 'clvr devices'; default: first GPU, else first)");
  rf.flag(render, "reference", "render with the C++ in-core reference renderer");
  rf.text(render, "lod", "pyramid level: 0 (full resolution, default), N, or auto (per block, see --lod-pixels)");
  rf.text(render, "lod-pixels", "auto LOD: largest projected voxel in pixels (default 1)");
  rf.text(render, "partition", "semi (default), octree or uniform:EDGE, to compare partitions");
  rf.flag(render, "skip-corrupt", "leave out blocks whose bricks fail their checksum (saying so) instead of stopping");
  rf.flag(render, "no-cull", "render every block and sample (no empty, frustum, occlusion or macro-cell culling)");
  rf.text(render, "kernel", "ray caster: auto (cpu on CPU devices, default), cpu (packets of 16 rays; buffers) or gpu");
  rf.text(render, "frames", "render a turntable of N frames (azimuth + k*360/N) as OUT_0000.EXT, OUT_0001.EXT, ...");
  rf.text(render, "composite", "under mpirun: binary-swap (a power of two ranks; the default there), radix-k (any count; the default otherwise) or direct-send");
  rf.text(render, "camera-path", "render the frames of a JSON camera path (keyframes, see README) as OUT_0000.EXT, ...");
  addRawFlags(render, rf);
  addVerbosity(render, rc.verbosity);

  ConvertCommand cc;
  FlagTexts& cf = cc.flags;
  CLI::App* convert = app.add_subcommand("convert", "divide a volume into a bricked store");
  convert->add_option("input", cc.input, "volume: .json sidecar, raw file (with --dims/--dtype), .nrrd/.nhdr, .nii[.gz], .mha/.mhd, .tif, or a folder/glob of slices")->required();
  convert->add_option("output", cc.output, "store directory to create")->required();
  cf.text(convert, "brick", "brick edge in samples (default 64)");
  cf.text(convert, "ghost", "ghost voxels on every inner face (default 2)");
  cf.text(convert, "mem", "memory budget of the pass (default 256M)");
  cf.text(convert, "levels", "pyramid levels of half resolution: auto (until one brick holds a level) or N; 0 for none");
  addRawFlags(convert, cf);
  addVerbosity(convert, cc.verbosity);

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
  if (render->parsed()) return runRender(rc);
#ifdef CLVR_WITH_MPI
  // Under mpirun only render is distributed; the other commands run once, on rank 0.
  if (mpiActive() && worldRank() != 0) return 0;
#endif
  if (info->parsed()) return runInfo(info_path, info_raw, info_scan, info_json);
  if (verify->parsed()) return runVerify(verify_path);
  if (convert->parsed()) return runConvert(cc);
  const auto list = devices();
  if (list.empty()) throw InputError("no OpenCL device found: install an OpenCL driver (e.g. pocl-opencl-icd)");
  for (const auto& line : list) std::cout << line << "\n";
  return 0;
}

}  // namespace
}  // namespace clvr

int main(int argc, char** argv) {
#ifdef CLVR_WITH_MPI
  // MPI starts only under mpirun; a plain `clvr` never touches it.
  clvr::MpiSession mpi(&argc, &argv);
#endif
  try {
    return clvr::run(argc, argv);
#ifdef CLVR_WITH_MPI
  } catch (const clvr::RankFailure& e) {
    // Every rank throws this together (src/mpi/mpi_failure.h); rank 0 says it.
    if (e.report()) std::cerr << "clvr: error: " << e.what() << "\n";
    return 1;
#endif
  } catch (const cl::Error& e) {
    std::cerr << "clvr: error: " << clvr::describeClError(e) << "\n";
  } catch (const std::exception& e) {
    std::string msg = e.what();
    std::cerr << "clvr: error: " << msg << (msg.empty() || msg.back() != '\n' ? "\n" : "");
  }
#ifdef CLVR_WITH_MPI
  // An error outside the collective checks: the last resort ends every rank.
  if (clvr::mpiActive() && clvr::worldSize() > 1) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
  return 1;
}
