// Benchmark of speed against accuracy: sweeps step size, classification
// (post, pre-integrated), early ray termination and device budget (blocks)
// over several scenes on an OpenCL device, and writes one CSV row per
// setting: its parameters, the median render time of repeated runs and every
// error metric against the scene's converged reference.
//
//   accuracy_sweep OUT.csv [--quick] [--repeats N] [--size N] [--device N]
//
// Scenes (64^3 uint8, bricks of 16, 128x128 images): Marschner-Lobb with the
// fire preset, a smooth field with a transfer function of narrow spikes, and
// the demo volume with its preset. Rows with ert = 1 and budget "many"
// (about 64 blocks) sweep the step; the others vary one knob at step 0.5.
// tools/plot_accuracy.py draws the charts from the CSV.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "io/procedural.h"
#include "render/opencl/cl_renderer.h"
#include "render/check/converged_reference.h"
#include "render/check/image_metrics.h"
#include "render/scene/preintegration.h"
#include "render/check/reference_renderer.h"
#include "store/memory_source.h"
#include "util/error.h"
#include "tool_args.h"

using namespace clvr;

namespace {

struct Scene {
  std::string name;
  std::unique_ptr<MemorySource> src;
  TransferFunction tf;
  CameraSpec camera;
};

std::unique_ptr<MemorySource> fieldSource(const std::string& field, int64_t n) {
  VolumeInfo v;
  v.dims = {n, n, n};
  v.dtype = DType::U8;
  return std::make_unique<MemorySource>(sampleField(v, namedField(field)), v, 16, 2);
}

/// A transfer function of narrow opaque spikes every 24 values: what
/// post-classification at a coarse step misses.
TransferFunction spikes() {
  TransferFunction tf;
  tf.points.push_back({0, 0, 0, 0, 0});
  int k = 0;
  for (double v = 30; v < 250; v += 24, ++k) {
    tf.points.push_back({v - 2, 0, 0, 0, 0});
    tf.points.push_back({v, k % 2 ? 1.0 : 0.3, 0.7, k % 2 ? 0.2 : 1.0, 0.5});
    tf.points.push_back({v + 2, 0, 0, 0, 0});
  }
  tf.points.push_back({255, 0, 0, 0, 0});
  tf.unit_distance = 4.0;
  return tf;
}

std::vector<Scene> makeScenes(int64_t n) {
  std::vector<Scene> s;
  Scene ml{"marschner-lobb/fire", fieldSource("marschner-lobb", n), loadTransferFunction("fire", 0, 255), {}};
  ml.tf.unit_distance = 4.0;
  s.push_back(std::move(ml));
  Scene sp{"smooth/spikes", fieldSource("smooth", n), spikes(), {}};
  sp.camera.azimuth = 60;
  s.push_back(std::move(sp));
  Scene demo{"demo/demo", fieldSource("demo", n), loadTransferFunction("demo", 0, 255), {}};
  demo.tf.unit_distance = 4.0;
  demo.camera.azimuth = -40;
  demo.camera.elevation = 30;
  s.push_back(std::move(demo));
  return s;
}

struct Setting {
  Classify classify;
  double step_voxels;
  float ert;
  const char* budget;  ///< "one", "few", "many" blocks
};

// Device memory for one, few or many blocks: the fixed buffers plus a block
// budget, never below the smallest legal one (a brick and its macro-cells).
uint64_t deviceBudget(const char* budget, const BrickSource& src, const RenderSettings& s) {
  const uint64_t bytes = src.info().bytes();
  const uint64_t fixed = fixedDeviceBytes(src, s);
  const uint64_t smallest = minimumDeviceMemory(src, s) - fixed;
  uint64_t block = smallest;
  if (!std::strcmp(budget, "one")) block = bytes * 4;
  else if (!std::strcmp(budget, "few")) block = std::max(smallest, bytes / 5);
  else block = std::max(smallest, bytes / 40);
  return fixed + block;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string out_path;
    bool quick = false;
    int repeats = 5, size = 128, device = -1;
    CLI::App app("Speed against accuracy: each setting's frame time and its error against the converged reference.",
                 "accuracy_sweep");
    app.add_option("out", out_path, "the CSV to write")->required();
    app.add_flag("--quick", quick, "CI's quick mode: one 32^3 scene, 32x32, one round");
    app.add_option("--repeats", repeats, "rounds (default 5)")->check(CLI::Range(1, 1000));
    app.add_option("--size", size, "image edge in pixels (default 128)")->check(CLI::Range(8, 4096));
    app.add_option("--device", device, "OpenCL device index (default: the first)")->check(CLI::Range(0, 255));
    if (const auto stop = parseToolArgs(app, argc, argv)) return *stop;
    DeviceContext dev(device);
    std::vector<Scene> scenes = makeScenes(quick ? 32 : 64);
    if (quick) scenes.resize(1), size = 32, repeats = 1;

    std::vector<Setting> settings;
    // Steps in voxels: 2 down to 1/16 in factors of sqrt(2).
    std::vector<double> steps;
    for (int k = -2; k <= (quick ? 0 : 8); ++k) steps.push_back(std::pow(2.0, -0.5 * k));
    for (const Classify c : {Classify::Post, Classify::Preintegrated}) {
      for (const double st : steps) settings.push_back({c, st, 1.0f, "many"});
      for (const float e : {0.99f, 0.95f, 0.9f}) settings.push_back({c, 0.5, e, "many"});
      for (const char* b : {"one", "few"}) settings.push_back({c, 0.5, 1.0f, b});
    }

    std::ofstream csv(out_path);
    if (!csv) throw InputError(fmt("cannot write '", out_path, "'"));
    csv << "scene,classify,step_voxels,ert,budget,blocks,time_median_s,time_min_s,samples,max_abs_r,max_abs_g,"
           "max_abs_b,max_abs_a,max_abs,rmse,psnr_db,frac_over_1_255,converged_step,converged_change\n";
    std::fprintf(stderr, "device: %s\n", dev.limits().name.c_str());
    for (Scene& sc : scenes) {
      RenderSettings base;
      base.width = base.height = size;
      base.camera = sc.camera;
      base.tf = sc.tf;
      {
        const auto tb = std::chrono::steady_clock::now();
        const TfTable t = buildPreintTable(base.tf, 0.5, base.preint_table_size);
        std::fprintf(stderr, "%s: pre-integrated %dx%d table built in %.3f s\n", sc.name.c_str(), t.size, t.size,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count());
      }
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<float> volume = readWholeVolume(*sc.src, 1ull << 30);
      const ConvergedReference conv = convergedReference(volume, sc.src->info(), base, 1e-4, quick ? 3 : 9);
      std::fprintf(stderr, "%s: converged reference at step %.5g (%d halvings, last change %.2g, %s) in %.1f s\n",
                   sc.name.c_str(), conv.step, conv.halvings, conv.last_change,
                   conv.converged ? "converged" : "NOT converged",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      for (const Setting& st : settings) {
        RenderSettings s = base;
        s.classify = st.classify;
        s.step = st.step_voxels * std::min({sc.src->info().spacing.x, sc.src->info().spacing.y,
                                            sc.src->info().spacing.z});
        s.ert = st.ert;
        s.device_mem = deviceBudget(st.budget, *sc.src, s);
        std::vector<double> times;
        ImageRGBA img;
        RenderStats stats;
        for (int r = 0; r < repeats + 1; ++r) {  // the first run warms the program cache
          img = renderOpenCL(*sc.src, dev, s, &stats);
          if (r > 0 || repeats == 0) times.push_back(stats.total_s);
        }
        std::sort(times.begin(), times.end());
        const ErrorMetrics m = computeErrorMetrics(img, conv.image);
        const char* method = st.classify == Classify::Post ? "post" : "preintegrated";
        char row[512];
        std::snprintf(row, sizeof row, "%s,%s,%.6g,%g,%s,%d,%.6g,%.6g,%llu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4f,%.6g,%.6g,%.3g\n",
                      sc.name.c_str(), method, st.step_voxels, double(st.ert), st.budget, stats.blocks_total,
                      times[times.size() / 2], times.front(), (unsigned long long)stats.samples, m.max_abs[0],
                      m.max_abs[1], m.max_abs[2], m.max_abs[3], m.maxAbs(), m.rmse, m.psnr_db, m.frac_over_1_255,
                      conv.step, conv.last_change);
        csv << row << std::flush;
        std::fprintf(stderr, "  %-14s step %-6g ert %.2f %-4s %3d blocks  %.4f s  %s\n", method, st.step_voxels,
                     double(st.ert), st.budget, stats.blocks_total, times[times.size() / 2], m.summary().c_str());
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "accuracy_sweep: error: %s\n", e.what());
    return 1;
  }
}
