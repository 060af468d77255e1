// Benchmark of the ray casters: dense Msamples/s (no culling, no skipping) of
// the CPU and GPU kernel variants and of the C++ reference renderer on all
// cores, measured side by side in one run (rounds interleave the three; the
// best round counts), then the rate with culling on for the demo volume and a
// partly empty scene (macro-cell skipping in both variants); each
// projection mode's dense rate per variant (--mode mip|minip|average), and
// MIP and MinIP with culling off and on (blocks culled by value, cells
// skipped by the rays' extremes) on a sparse, a dense and the demo field;
// iso mode with culling off and on (bricks and cells that exclude the
// value); and the dense rates of each variant shaded (--shading: every
// sample has opacity, so every sample is shaded, the worst case) and in iso
// mode beside unshaded.
//
//   kernel_bench [--quick] [--repeats N] [--image N] [--sizes 256,512] [--device N] [--profile cpu|gpu]
//
// --profile V renders only variant V's dense frames (for perf record).
//
// Volumes are uint8 N^3 (default 256^3 and 512^3) of a smooth procedural
// field, rendered into a 512x512 image with a faint transfer function so that
// no ray terminates early. Every line also checks that the variants took the
// same samples and gave the same image; --quick (64^3, 64x64, one round,
// run by ctest) exits 1 when they do not.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/procedural.h"
#include "render/opencl/cl_renderer.h"
#include "render/check/reference_renderer.h"
#include "render/scene/projection.h"
#include "store/memory_source.h"
#include "util/error.h"
#include "tool_args.h"

using namespace clvr;

namespace {

/// CPU seconds this process (all its threads, PoCL's included) has used: on
/// a machine shared with other jobs, samples per CPU second is the rate an
/// idle core would give, where wall-clock rates depend on the load.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Run {
  double kernel_s = 1e300, wall_s = 1e300, cpu_s = 1e300;
  uint64_t samples = 0;
  ImageRGBA image;
};

std::unique_ptr<MemorySource> volume(int64_t n, const std::function<double(double, double, double)>& f) {
  VolumeInfo v;
  v.dims = {n, n, n};
  v.dtype = DType::U8;
  return std::make_unique<MemorySource>(sampleField(v, f), v, 64, 2);
}

/// A smooth field filling the whole volume (no empty space to skip).
double denseField(double x, double y, double z) {
  return 0.5 + 0.25 * std::cos(3.0 * x) * std::cos(2.0 * y) + 0.2 * z * z;
}

/// A partly empty scene: three blobs in one octant, zero elsewhere.
double sparseField(double x, double y, double z) {
  double f = 0.0;
  const double c[3][3] = {{-0.6, -0.5, -0.55}, {-0.3, -0.7, -0.4}, {-0.5, -0.3, -0.7}};
  for (const auto& p : c) {
    const double r2 = (x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]) + (z - p[2]) * (z - p[2]);
    f = std::max(f, std::exp(-r2 / 0.02));
  }
  return f < 0.05 ? 0.0 : f;
}

RenderSettings settingsFor(int image, const TransferFunction& tf, bool cull) {
  RenderSettings s;
  s.width = s.height = image;
  s.tf = tf;
  s.camera.azimuth = 30;
  s.camera.elevation = 20;
  s.camera.distance = 2.0;
  s.cull = cull;
  s.block_cost_s = 1e-4;  // fixed, so the partition does not depend on the machine's load
  return s;
}

/// A grey ramp faint enough that no ray reaches opacity 1.
TransferFunction faint() {
  TransferFunction tf;
  tf.points = {{0, 0, 0, 0, 0}, {255, 1, 1, 1, 0.02}};
  tf.unit_distance = 8.0;
  return tf;
}

void keepBest(Run& best, const RenderStats& st, ImageRGBA img, double cpu_s) {
  best.cpu_s = std::min(best.cpu_s, cpu_s);
  if (st.kernel_s < best.kernel_s) {
    best.kernel_s = st.kernel_s;
    best.image = std::move(img);
  }
  best.wall_s = std::min(best.wall_s, st.total_s);
  best.samples = st.samples;
}

Run renderVariant(const BrickSource& src, DeviceContext& dev, RenderSettings s, KernelChoice k, Run best) {
  s.kernel = k;
  RenderStats st;
  const double cpu0 = cpuSeconds();
  ImageRGBA img = renderOpenCL(src, dev, s, &st);
  keepBest(best, st, std::move(img), cpuSeconds() - cpu0);
  return best;
}

/// Checks that the two variants agree; prints and returns false if not.
bool agree(const char* what, const Run& cpu, const Run& gpu) {
  const float diff = maxAbsDifference(cpu.image, gpu.image);
  const bool same = cpu.samples == gpu.samples && diff <= 1e-5f;
  std::printf("  %s: variants %s (samples cpu %llu gpu %llu, max |image diff| %.3g)\n", what,
              same ? "agree" : "DISAGREE", (unsigned long long)cpu.samples, (unsigned long long)gpu.samples, diff);
  return same;
}

double rate(const Run& r, double s) { return double(r.samples) / s * 1e-6; }

/// The CPU and GPU variants and the C++ reference on the same frame, each the
/// best of `repeats` after one untimed render per variant (which builds or
/// loads its kernel).
void timeVariantsAndReference(const BrickSource& src, const std::vector<float>& whole, DeviceContext& dev,
                              const RenderSettings& s, int repeats, Run& cpu, Run& gpu, Run& ref) {
  renderVariant(src, dev, s, KernelChoice::Cpu, Run{});
  renderVariant(src, dev, s, KernelChoice::Gpu, Run{});
  for (int r = 0; r < repeats; ++r) {
    cpu = renderVariant(src, dev, s, KernelChoice::Cpu, std::move(cpu));
    gpu = renderVariant(src, dev, s, KernelChoice::Gpu, std::move(gpu));
    RenderStats st;
    const double cpu0 = cpuSeconds();
    ImageRGBA img = renderReference(whole, src.info(), s, &st);
    st.total_s = st.kernel_s;
    keepBest(ref, st, std::move(img), cpuSeconds() - cpu0);
  }
}

bool dense(DeviceContext& dev, int64_t n, int image, int repeats) {
  const auto src = volume(n, denseField);
  const std::vector<float> whole = readWholeVolume(*src, 4ull << 30);
  const RenderSettings s = settingsFor(image, faint(), false);
  Run cpu, gpu, ref;
  timeVariantsAndReference(*src, whole, dev, s, repeats, cpu, gpu, ref);
  std::printf("dense %lld^3 uint8 into %dx%d (best of %d)\n", (long long)n, image, image, repeats);
  std::printf("  %-10s %12s %9s %9s %9s %11s %11s %11s %9s %9s\n", "variant", "samples", "kernel s", "wall s", "cpu s",
              "Ms/s kernel", "Ms/s wall", "Ms/cpu-s", "vs ref", "vs ref cpu");
  const auto line = [&](const char* name, const Run& r) {
    std::printf("  %-10s %12llu %9.4f %9.4f %9.4f %11.1f %11.1f %11.1f %8.2fx %8.2fx\n", name,
                (unsigned long long)r.samples, r.kernel_s, r.wall_s, r.cpu_s, rate(r, r.kernel_s), rate(r, r.wall_s),
                rate(r, r.cpu_s), rate(r, r.kernel_s) / rate(ref, ref.kernel_s),
                rate(r, r.cpu_s) / rate(ref, ref.cpu_s));
  };
  line("cpu", cpu);
  line("gpu", gpu);
  line("reference", ref);
  std::printf("  cpu/gpu %.2fx, cpu/reference %.2fx; reference max |diff| cpu %.3g\n", gpu.kernel_s / cpu.kernel_s,
              ref.kernel_s / cpu.kernel_s * double(cpu.samples) / double(ref.samples),
              maxAbsDifference(cpu.image, ref.image));
  return agree("dense", cpu, gpu) && cpu.samples == ref.samples;
}

bool culled(DeviceContext& dev, const char* name, int64_t n, int image, int repeats,
            const std::function<double(double, double, double)>& f, const TransferFunction& tf) {
  const auto src = volume(n, f);
  std::printf("%s %lld^3 uint8 into %dx%d, culling off and on (best of %d)\n", name, (long long)n, image, image,
              repeats);
  bool ok = true;
  for (const bool cull : {false, true}) {
    const RenderSettings s = settingsFor(image, tf, cull);
    Run cpu, gpu;
    renderVariant(*src, dev, s, KernelChoice::Cpu, Run{});
    for (int r = 0; r < repeats; ++r) {
      cpu = renderVariant(*src, dev, s, KernelChoice::Cpu, std::move(cpu));
      gpu = renderVariant(*src, dev, s, KernelChoice::Gpu, std::move(gpu));
    }
    std::printf("  cull %-3s cpu %10llu samples %8.4f s (%6.1f Msamples/s)   gpu %8.4f s (%6.1f Msamples/s)\n",
                cull ? "on" : "off", (unsigned long long)cpu.samples, cpu.kernel_s, rate(cpu, cpu.kernel_s),
                gpu.kernel_s, rate(gpu, gpu.kernel_s));
    ok = agree(cull ? "culled" : "not culled", cpu, gpu) && ok;
  }
  return ok;
}

/// Unshaded, shaded and iso rates of both variants on the dense volume,
/// rounds interleaved; shading's cost is its kernel time per sample over the
/// unshaded one's on the same variant.
bool looks(DeviceContext& dev, int64_t n, int image, int repeats) {
  const auto src = volume(n, denseField);
  std::printf("dense %lld^3 uint8 into %dx%d: unshaded, shaded (every sample) and iso 128 (best of %d)\n",
              (long long)n, image, image, repeats);
  RenderSettings plain = settingsFor(image, faint(), false), shaded = plain, iso = plain;
  shaded.shading = true;
  iso.mode = RenderMode::Iso;
  iso.iso = 128.0;
  const RenderSettings* all[3] = {&plain, &shaded, &iso};
  const char* names[3] = {"unshaded", "shaded", "iso"};
  Run runs[2][3];
  for (int v = 0; v < 2; ++v)
    for (int l = 0; l < 3; ++l)  // builds (or loads) each kernel
      renderVariant(*src, dev, *all[l], v == 0 ? KernelChoice::Cpu : KernelChoice::Gpu, Run{});
  for (int r = 0; r < repeats; ++r)
    for (int v = 0; v < 2; ++v)
      for (int l = 0; l < 3; ++l)
        runs[v][l] = renderVariant(*src, dev, *all[l], v == 0 ? KernelChoice::Cpu : KernelChoice::Gpu,
                                   std::move(runs[v][l]));
  std::printf("  %-8s %-9s %12s %9s %11s %11s %14s\n", "variant", "look", "samples", "kernel s", "Ms/s kernel",
              "Ms/cpu-s", "cost/unshaded");
  for (int v = 0; v < 2; ++v)
    for (int l = 0; l < 3; ++l) {
      const Run& r = runs[v][l];
      const double per = r.kernel_s / double(std::max<uint64_t>(r.samples, 1));
      const double base = runs[v][0].kernel_s / double(std::max<uint64_t>(runs[v][0].samples, 1));
      std::printf("  %-8s %-9s %12llu %9.4f %11.1f %11.1f %13.2fx\n", v == 0 ? "cpu" : "gpu", names[l],
                  (unsigned long long)r.samples, r.kernel_s, rate(r, r.kernel_s), rate(r, r.cpu_s), per / base);
    }
  bool ok = true;
  for (int l = 1; l < 3; ++l) ok = agree(names[l], runs[0][l], runs[1][l]) && ok;
  return ok;
}

/// The projection modes (--mode mip|minip|average) on the dense volume, no
/// culling: every owned sample is taken, so the rate is the projection
/// kernels' own, per variant and for the reference.
bool projectionRates(DeviceContext& dev, int64_t n, int image, int repeats) {
  const auto src = volume(n, denseField);
  const std::vector<float> whole = readWholeVolume(*src, 4ull << 30);
  std::printf("projection modes, dense %lld^3 uint8 into %dx%d, no culling (best of %d)\n", (long long)n, image,
              image, repeats);
  bool ok = true;
  for (const RenderMode m : {RenderMode::Mip, RenderMode::Minip, RenderMode::Average}) {
    RenderSettings s = settingsFor(image, loadTransferFunction("fire", 0, 255), false);
    s.mode = m;
    Run cpu, gpu, ref;
    timeVariantsAndReference(*src, whole, dev, s, repeats, cpu, gpu, ref);
    std::printf("  %-8s cpu %10llu samples %8.4f s (%7.1f Msamples/s, %7.1f per cpu-s)   gpu %8.4f s (%7.1f "
                "Msamples/s)   reference %8.4f s (%7.1f Msamples/s, %7.1f per cpu-s)\n",
                projectionName(m), (unsigned long long)cpu.samples, cpu.kernel_s, rate(cpu, cpu.kernel_s),
                rate(cpu, cpu.cpu_s), gpu.kernel_s, rate(gpu, gpu.kernel_s), ref.kernel_s, rate(ref, ref.kernel_s),
                rate(ref, ref.cpu_s));
    ok = agree(projectionName(m), cpu, gpu) && cpu.samples == ref.samples && ok;
  }
  return ok;
}

/// One scene rendered with culling off and on (`settings(cull)`): per
/// setting, the untimed first render's stats and the best of `repeats`
/// per variant.
struct CullingOffOn {
  Run runs[2][2];  ///< [cull][variant: cpu, gpu]
  RenderStats stats[2];
};
CullingOffOn timeCullingOffOn(DeviceContext& dev, const BrickSource& src,
                              const std::function<RenderSettings(bool)>& settings, int repeats) {
  CullingOffOn r;
  for (const bool cull : {false, true}) {
    const RenderSettings s = settings(cull);
    renderOpenCL(src, dev, s, &r.stats[cull]);
    for (int k = 0; k < repeats; ++k)
      for (const KernelChoice v : {KernelChoice::Cpu, KernelChoice::Gpu}) {
        Run& run = r.runs[cull][v == KernelChoice::Gpu];
        run = renderVariant(src, dev, s, v, std::move(run));
      }
  }
  return r;
}

/// Prints what culling saved in `r` (`what` names the scene), and returns
/// whether the variants agreed with each other and the images culled and
/// not are equal.
bool reportCullingOffOn(const char* what, const CullingOffOn& r) {
  bool ok = agree("not culled", r.runs[0][0], r.runs[0][1]);
  ok = agree("culled", r.runs[1][0], r.runs[1][1]) && ok;
  const float diff = maxAbsDifference(r.runs[0][0].image, r.runs[1][0].image);
  std::printf("  %s: %.1fx fewer samples, cpu %.2fx, gpu %.2fx faster; max |image diff| culled vs not %.3g\n", what,
              double(r.runs[0][0].samples) / double(std::max<uint64_t>(r.runs[1][0].samples, 1)),
              r.runs[0][0].kernel_s / r.runs[1][0].kernel_s, r.runs[0][1].kernel_s / r.runs[1][1].kernel_s, diff);
  return diff == 0.0f && ok;
}

/// MIP and MinIP culling, off and on, per variant: on the sparse scene (its
/// blocks of about 1/32 of the volume value-culled whole), and on the dense
/// field and the demo volume (one block of 256^3 or so: what saves samples
/// there is the rays' macro-cell skipping inside the block). MinIP on each
/// field's negative. Samples, bytes read, value-culled blocks and kernel
/// seconds (best of `repeats`); the images culled and not must be equal.
bool projectionCulling(DeviceContext& dev, int64_t n, int image, int repeats) {
  std::printf("projection culling, %lld^3 uint8 into %dx%d, culling off and on (best of %d)\n", (long long)n, image,
              image, repeats);
  struct Scene {
    const char* name;
    std::function<double(double, double, double)> f;
    int blocks;  ///< about how many blocks the device memory holds the volume in
  };
  const Scene scenes[] = {{"sparse", sparseField, 32}, {"dense", denseField, 1}, {"demo", demoField, 1}};
  bool ok = true;
  for (const Scene& sc : scenes)
    for (const RenderMode m : {RenderMode::Mip, RenderMode::Minip}) {
      const auto src = volume(n, [&sc, m](double x, double y, double z) {
        const double f = std::clamp(sc.f(x, y, z), 0.0, 1.0);
        return m == RenderMode::Minip ? 1.0 - f : f;
      });
      const CullingOffOn r = timeCullingOffOn(dev, *src, [&](bool cull) {
        RenderSettings s = settingsFor(image, loadTransferFunction("fire", 0, 255), cull);
        s.mode = m;
        s.device_mem = std::max(minimumDeviceMemory(*src, s),
                                fixedDeviceBytes(*src, s) + uint64_t(n * n * n) / uint64_t(sc.blocks) * 2);
        return s;
      }, repeats);
      for (const bool cull : {false, true}) {
        int culled = 0;
        for (const auto& [why, k] : r.stats[cull].blocks_culled) culled += why == "frustum" ? 0 : k;
        std::printf("  %-6s %-6s cull %-3s %11llu samples, cpu %8.4f s, gpu %8.4f s, %3d of %3d blocks value-culled, "
                    "%10llu bytes read\n",
                    sc.name, projectionName(m), cull ? "on" : "off", (unsigned long long)r.runs[cull][0].samples,
                    r.runs[cull][0].kernel_s, r.runs[cull][1].kernel_s, culled, r.stats[cull].blocks_total,
                    (unsigned long long)r.stats[cull].bytes_read);
      }
      ok = reportCullingOffOn(fmt(sc.name, " ", projectionName(m)).c_str(), r) && ok;
    }
  return ok;
}

/// Iso mode with culling off and on, per variant: bricks whose range
/// excludes the value are not read, and inside a block the rays jump over
/// the macro-cells that exclude it. The demo volume at 150 (its gallery
/// surface) and the dense field at 128; the images must be equal.
bool isoCulling(DeviceContext& dev, int64_t n, int image, int repeats) {
  std::printf("iso culling, %lld^3 uint8 into %dx%d, culling off and on (best of %d)\n", (long long)n, image, image,
              repeats);
  struct Scene {
    const char* name;
    std::function<double(double, double, double)> f;
    double iso;
  };
  const Scene scenes[] = {{"demo", demoField, 150.0}, {"dense", denseField, 128.0}};
  bool ok = true;
  for (const Scene& sc : scenes) {
    const auto src = volume(n, [&sc](double x, double y, double z) { return std::clamp(sc.f(x, y, z), 0.0, 1.0); });
    const CullingOffOn r = timeCullingOffOn(dev, *src, [&](bool cull) {
      RenderSettings s = settingsFor(image, loadTransferFunction("demo", 0, 255), cull);
      s.mode = RenderMode::Iso;
      s.iso = sc.iso;
      return s;
    }, repeats);
    for (const bool cull : {false, true}) {
      const RenderStats& st = r.stats[cull];
      const int by_range = st.blocks_culled.count("iso_range") ? st.blocks_culled.at("iso_range") : 0;
      std::printf("  %-6s iso %5.1f cull %-3s %11llu samples, cpu %8.4f s, gpu %8.4f s, %3d of %3d blocks culled "
                  "iso_range, %10llu bytes read\n",
                  sc.name, sc.iso, cull ? "on" : "off", (unsigned long long)r.runs[cull][0].samples,
                  r.runs[cull][0].kernel_s, r.runs[cull][1].kernel_s, by_range, st.blocks_total,
                  (unsigned long long)st.bytes_read);
    }
    ok = reportCullingOffOn(fmt(sc.name, " iso").c_str(), r) && ok;
  }
  return ok;
}

int profileVariant(DeviceContext& dev, KernelChoice k, int64_t n, int image, int repeats) {
  const auto src = volume(n, denseField);
  const RenderSettings s = settingsFor(image, faint(), false);
  for (int r = 0; r < repeats; ++r) {
    const Run run = renderVariant(*src, dev, s, k, Run{});
    std::printf("%llu samples, kernel %.4f s: %.1f Msamples/s, %.1f Msamples per CPU second\n",
                (unsigned long long)run.samples, run.kernel_s, rate(run, run.kernel_s), rate(run, run.cpu_s));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    bool quick = false;
    int repeats = 3, image = 512, device = -1;
    std::vector<int64_t> sizes = {256, 512};
    std::string profile;
    CLI::App app("The CPU and GPU ray casters side by side: rates, culling, and agreement with the reference.",
                 "kernel_bench");
    app.add_flag("--quick", quick, "CI's quick mode: a 64^3 volume, 64x64, one round");
    app.add_option("--repeats", repeats, "rounds (default 3)")->check(CLI::Range(1, 1000));
    app.add_option("--image", image, "image edge in pixels (default 512)")->check(CLI::Range(8, 8192));
    app.add_option("--sizes", sizes, "volume edges, comma-separated (default 256,512)")
        ->delimiter(',')
        ->check(CLI::Range(int64_t(8), int64_t(4096)));
    app.add_option("--device", device, "OpenCL device index (default: the first)")->check(CLI::Range(0, 255));
    app.add_option("--profile", profile, "profile one variant (cpu or gpu) on the first size instead");
    if (const auto stop = parseToolArgs(app, argc, argv)) return *stop;
    if (quick) sizes = {64}, image = 64, repeats = 1;
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines as they come, also into a file
    DeviceContext dev(device);
    std::printf("device: %s\n", dev.limits().name.c_str());
    if (!profile.empty()) return profileVariant(dev, parseKernelChoice(profile), sizes.front(), image, repeats);
    bool ok = true;
    for (const int64_t n : sizes) ok = dense(dev, n, image, repeats) && ok;
    ok = projectionRates(dev, sizes.front(), image, repeats) && ok;
    ok = projectionCulling(dev, sizes.front(), image, repeats) && ok;
    ok = isoCulling(dev, sizes.front(), image, repeats) && ok;
    TransferFunction demo_tf = loadTransferFunction("demo", 0, 255);
    ok = culled(dev, "demo", sizes.front(), image, repeats, demoField, demo_tf) && ok;
    ok = culled(dev, "sparse", sizes.front(), image, repeats, sparseField, loadTransferFunction("fire", 0, 255)) && ok;
    ok = looks(dev, sizes.front(), image, repeats) && ok;
    if (!ok) std::printf("FAIL: the kernel variants disagree\n");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kernel_bench: error: %s\n", e.what());
    return 2;
  }
}
