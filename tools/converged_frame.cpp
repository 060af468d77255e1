// The C++ side of the peer benchmark (tools/peer_bench.py): writes clvr's
// converged reference of one frame, a volume's samples as the store holds
// them, a procedural volume, or an image's floats, as raw files that the
// Python side (numpy, VTK) reads without an image library.
//
//   converged_frame field NAME N OUT.raw                 N^3 uint8 samples of a procedural field
//   converged_frame volume INPUT OUT.raw                 level-0 samples in the input's dtype
//   converged_frame reference INPUT OUT.raw --size WxH --orbit AZ,EL,DIST --fov DEG --tf FILE
//                   [--tolerance T] [--max-halvings N]   converged reference, float32 RGB over black
//   converged_frame image IN.(exr|png|tif) OUT.raw       an image's RGB as float32
//
// Raw images are float32 RGB, rows top to bottom, pixels left to right. The
// subcommands print one JSON object on stdout (dims and dtype, or the
// reference's step and convergence).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "image/image_files.h"
#include "image/image_writer.h"
#include "io/header_text.h"
#include "io/open_volume.h"
#include "io/procedural.h"
#include "render/check/converged_reference.h"
#include "render/check/reference_renderer.h"
#include "store/region_source.h"
#include "store/store_source.h"
#include "util/error.h"
#include "util/image_size.h"
#include "tool_args.h"

using namespace clvr;

namespace {

void writeRaw(const std::string& path, const void* data, size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), std::streamsize(bytes));
  if (!out) throw InputError(clvr::fmt("cannot write '", path, "'"));
}

std::unique_ptr<BrickSource> openInput(const std::string& path) {
  if (isStore(path)) return std::make_unique<StoreSource>(path);
  return std::make_unique<RegionSource>(openVolume(path, RawFlags{}), 32, 2);
}

nlohmann::json describe(const VolumeInfo& v) {
  return {{"dims", {v.dims[0], v.dims[1], v.dims[2]}},
          {"dtype", dtypeName(v.dtype)},
          {"spacing", {v.spacing.x, v.spacing.y, v.spacing.z}},
          {"origin", {v.origin.x, v.origin.y, v.origin.z}}};
}

int field(const std::string& name, int64_t n, const std::string& out) {
  if (n < 2 || n > 2048) throw InputError(clvr::fmt("field size ", n, ": expected 2..2048"));
  VolumeInfo v;
  v.dims = {n, n, n};
  v.dtype = DType::U8;
  const std::vector<std::byte> data = sampleField(v, namedField(name));
  writeRaw(out, data.data(), data.size());
  std::cout << describe(v).dump() << "\n";
  return 0;
}

// The samples as floats (what every clvr path interpolates), written back in
// the store's dtype, exactly, so VTK sees the same numbers.
int volume(const std::string& in, const std::string& out) {
  const auto src = openInput(in);
  const VolumeInfo& v = src->info();
  const std::vector<float> f = readWholeVolume(*src, 8ull << 30);
  const auto cast = [&](auto zero) {
    std::vector<decltype(zero)> d(f.size());
    for (size_t i = 0; i < f.size(); ++i) d[i] = static_cast<decltype(zero)>(f[i]);
    writeRaw(out, d.data(), d.size() * sizeof(zero));
  };
  switch (v.dtype) {
    case DType::U8: cast(uint8_t{}); break;
    case DType::U16: cast(uint16_t{}); break;
    case DType::I16: cast(int16_t{}); break;
    default: writeRaw(out, f.data(), f.size() * sizeof(float)); break;
  }
  nlohmann::json j = describe(v);
  if (v.dtype != DType::U8 && v.dtype != DType::U16 && v.dtype != DType::I16) j["dtype"] = "float32";
  std::cout << j.dump() << "\n";
  return 0;
}

/// The reference subcommand's options, as the command line gave them.
struct ReferenceArgs {
  std::string size, orbit, tf = "grey";
  double fov = 0.0, tolerance = 1e-4;
  int max_halvings = 8;
};

int reference(const std::string& in, const std::string& out, const ReferenceArgs& a) {
  RenderSettings s;
  if (!a.size.empty()) parseImageSize(a.size, "--size", s.width, s.height);
  if (!a.orbit.empty()) {
    const glm::dvec3 o = parseVec3(a.orbit, "--orbit");
    s.camera.azimuth = o.x, s.camera.elevation = o.y, s.camera.distance = o.z;
  }
  if (a.fov > 0.0) s.camera.fov = a.fov;
  const std::string& tf = a.tf;
  const double tolerance = a.tolerance;
  const int max_halvings = a.max_halvings;
  const auto src = openInput(in);
  s.tf = loadTransferFunction(tf, 0.0, 255.0);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<float> vol = readWholeVolume(*src, 8ull << 30);
  const ConvergedReference r = convergedReference(vol, src->info(), s, tolerance, max_halvings);
  const std::vector<float> rgb = compositeOverBackground(r.image, s.background);
  writeRaw(out, rgb.data(), rgb.size() * sizeof(float));
  std::cout << nlohmann::json{{"step", r.step},
                              {"halvings", r.halvings},
                              {"last_change", r.last_change},
                              {"converged", r.converged},
                              {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}}
                   .dump()
            << "\n";
  return 0;
}

int image(const std::string& in, const std::string& out) {
  std::string error;
  const auto inp = ImageFile::open(in, error);
  if (!inp) throw InputError(clvr::fmt("cannot read image '", in, "': ", error));
  ImageFileSpec spec;
  std::vector<float> px;
  if (!readAllAs(*inp, px, spec, error)) throw InputError(clvr::fmt("cannot read image '", in, "': ", error));
  if (spec.channels < 3) throw InputError(clvr::fmt("image '", in, "': expected RGB"));
  std::vector<float> rgb(size_t(spec.width) * size_t(spec.height) * 3);
  for (size_t i = 0; i < rgb.size() / 3; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + size_t(c)] = px[i * size_t(spec.channels) + size_t(c)];
  writeRaw(out, rgb.data(), rgb.size() * sizeof(float));
  std::cout << nlohmann::json{{"width", spec.width}, {"height", spec.height}}.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app("The C++ side of the peer benchmark: clvr's converged reference of a frame, a volume's samples, a "
                 "procedural field or an image's floats, as raw files.",
                 "converged_frame");
    app.require_subcommand(1);
    std::string name, in, out;
    int64_t n = 0;
    ReferenceArgs ra;
    CLI::App* f = app.add_subcommand("field", "N^3 uint8 samples of a procedural field");
    f->add_option("name", name, "the field (io/procedural.h)")->required();
    f->add_option("n", n, "samples per axis")->required()->check(CLI::Range(int64_t(2), int64_t(2048)));
    f->add_option("out", out, "the raw file")->required();
    CLI::App* v = app.add_subcommand("volume", "level-0 samples in the input's dtype");
    v->add_option("input", in, "store or volume file")->required();
    v->add_option("out", out, "the raw file")->required();
    CLI::App* im = app.add_subcommand("image", "an image's RGB as float32");
    im->add_option("input", in, "an .exr, .png or .tif image")->required();
    im->add_option("out", out, "the raw file")->required();
    CLI::App* r = app.add_subcommand("reference", "the converged reference, float32 RGB over black");
    r->add_option("input", in, "store or volume file")->required();
    r->add_option("out", out, "the raw file")->required();
    r->add_option("--size", ra.size, "image size WxH");
    r->add_option("--orbit", ra.orbit, "camera AZ,EL,DIST");
    r->add_option("--fov", ra.fov, "vertical field of view in degrees")->check(CLI::Range(1.0, 179.0));
    r->add_option("--tf", ra.tf, "transfer function: preset name or JSON file (default grey)");
    r->add_option("--tolerance", ra.tolerance, "convergence tolerance (default 1e-4)")->check(CLI::Range(1e-9, 1.0));
    r->add_option("--max-halvings", ra.max_halvings, "step halvings at most (default 8)")->check(CLI::Range(0, 16));
    if (const auto stop = clvr::parseToolArgs(app, argc, argv)) return *stop;
    if (f->parsed()) return field(name, n, out);
    if (v->parsed()) return volume(in, out);
    if (im->parsed()) return image(in, out);
    return reference(in, out, ra);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "converged_frame: error: %s\n", e.what());
    return 1;
  }
}
