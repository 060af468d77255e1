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

int reference(const std::string& in, const std::string& out, const std::vector<std::string>& args) {
  RenderSettings s;
  std::string tf = "grey";
  double tolerance = 1e-4;
  int max_halvings = 8;
  for (size_t i = 0; i + 1 < args.size(); i += 2) {
    const std::string& k = args[i];
    const std::string& val = args[i + 1];
    if (k == "--size") {
      if (std::sscanf(val.c_str(), "%dx%d", &s.width, &s.height) != 2 || s.width <= 0 || s.height <= 0)
        throw InputError(clvr::fmt("--size '", val, "': expected WxH"));
    } else if (k == "--orbit") {
      const glm::dvec3 a = parseVec3(val, "--orbit");
      s.camera.azimuth = a.x, s.camera.elevation = a.y, s.camera.distance = a.z;
    } else if (k == "--fov") {
      s.camera.fov = std::stod(val);
    } else if (k == "--tf") {
      tf = val;
    } else if (k == "--tolerance") {
      tolerance = std::stod(val);
    } else if (k == "--max-halvings") {
      max_halvings = std::stoi(val);
    } else {
      throw InputError(clvr::fmt("reference: unknown option '", k, "'"));
    }
  }
  if (args.size() % 2) throw InputError(clvr::fmt("reference: option '", args.back(), "' needs a value"));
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
    const std::vector<std::string> a(argv + 1, argv + argc);
    if (a.size() == 4 && a[0] == "field") return field(a[1], std::stoll(a[2]), a[3]);
    if (a.size() == 3 && a[0] == "volume") return volume(a[1], a[2]);
    if (a.size() >= 3 && a[0] == "reference") return reference(a[1], a[2], {a.begin() + 3, a.end()});
    if (a.size() == 3 && a[0] == "image") return image(a[1], a[2]);
    std::fprintf(stderr,
                 "usage: converged_frame field NAME N OUT.raw | volume INPUT OUT.raw | image IN OUT.raw |\n"
                 "       reference INPUT OUT.raw --size WxH --orbit AZ,EL,DIST --fov DEG --tf FILE "
                 "[--tolerance T] [--max-halvings N]\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "converged_frame: error: %s\n", e.what());
    return 1;
  }
}
