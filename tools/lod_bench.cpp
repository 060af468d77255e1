// Benchmark: level of detail on a volume much larger than the image. Builds
// a store with its pyramid straight from a procedural reader (no raw file),
// then renders it at full resolution (--lod 0) and with --lod auto, side by
// side, and prints bytes read, render time, blocks per level and the PSNR of
// the LOD image against the full-resolution one; then sweeps --lod-pixels
// and writes one CSV row per setting (for tools/plot_lod.py).
//   lod_bench [--size N] [--image W] [--device-mem MiB] [--dir DIR] [--csv FILE] [--keep]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cl/device_context.h"
#include "render/opencl/cl_renderer.h"
#include "store/pyramid.h"
#include "store/volume_divider.h"
#include "tool_args.h"

using namespace clvr;

namespace {

// A separable smooth field, cheap enough for billions of samples: the
// product of three 1D profiles of soft bumps, quantized to uint8.
class SeparableReader : public RegionReader {
 public:
  explicit SeparableReader(int64_t n) {
    info_.dims = {n, n, n};
    for (int a = 0; a < 3; ++a) {
      profile_[a].resize(size_t(n));
      for (int64_t i = 0; i < n; ++i) {
        const double x = -1.0 + 2.0 * double(i) / double(n - 1);
        // Low and high frequencies, so coarse levels lose something.
        profile_[a][size_t(i)] = float(0.5 + 0.35 * std::cos(3.0 * M_PI * x * (1.0 + 0.3 * a)) * std::exp(-x * x) +
                                       0.15 * std::cos(40.0 * M_PI * x));
      }
    }
  }
  const VolumeInfo& info() const override { return info_; }
  void readBox(const Box3& b, std::byte* out) const override {
    size_t o = 0;
    for (int64_t z = b.lo[2]; z < b.hi[2]; ++z)
      for (int64_t y = b.lo[1]; y < b.hi[1]; ++y) {
        const float yz = profile_[1][size_t(y)] * profile_[2][size_t(z)];
        for (int64_t x = b.lo[0]; x < b.hi[0]; ++x)
          out[o++] = std::byte(uint8_t(std::lround(255.0f * profile_[0][size_t(x)] * yz)));
      }
  }
  std::string describe() const override { return "separable procedural volume"; }

 private:
  VolumeInfo info_;
  std::vector<float> profile_[3];
};

double psnr(const ImageRGBA& a, const ImageRGBA& b) {
  double se = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) se += double(a.rgba[i] - b.rgba[i]) * double(a.rgba[i] - b.rgba[i]);
  return se > 0 ? 10.0 * std::log10(double(a.rgba.size()) / se) : INFINITY;
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  int64_t n = 1024;
  int image = 256;
  std::string dir = "/tmp/clvr-lod-bench";
  bool keep = false;
  std::string csv;
  uint64_t device_mib = 128;
  // A mistyped option must not start a run of many minutes (parseToolArgs).
  CLI::App app("Pyramid levels against level 0: a store of N^3 samples zoomed out, each level's time, bytes and "
               "PSNR.",
               "lod_bench");
  app.add_option("--size", n, "volume edge in samples (default 1024)")->check(CLI::Range(int64_t(64), int64_t(65536)));
  app.add_option("--image", image, "image edge in pixels (default 256)")->check(CLI::Range(8, 8192));
  app.add_option("--device-mem", device_mib, "device budget in MiB (default 128)")->check(CLI::Range(uint64_t(1), uint64_t(1) << 20));
  app.add_option("--dir", dir, "where the store is written (kept with --keep; default /tmp/clvr-lod-bench)");
  app.add_option("--csv", csv, "write the table as CSV");
  app.add_flag("--keep", keep, "keep the store for the next run");
  if (const auto stop = parseToolArgs(app, argc, argv)) return *stop;
  const std::string store = dir + "/volume.clvr";
  if (!std::filesystem::exists(store)) {
    std::filesystem::create_directories(dir);
    const SeparableReader reader(n);
    const ConvertOptions opt{64, 2, 512ull << 20};
    auto t = std::chrono::steady_clock::now();
    const ConvertReport r = convertToStore(reader, store, opt);
    const double t0 = since(t);
    t = std::chrono::steady_clock::now();
    const int levels = buildPyramid(store, 0, opt);
    std::printf("built %lld^3 uint8 store: %.1f GiB level 0 in %.1f s, %d pyramid levels in %.1f s\n", (long long)n,
                double(r.bytes_written) / (1ull << 30), t0, levels, since(t));
  }
  const auto levels = openPyramid(store);
  std::vector<const BrickSource*> ptrs;
  for (const auto& l : levels) ptrs.push_back(l.get());
  DeviceContext dev;
  RenderSettings s;
  s.width = s.height = image;
  s.tf = loadTransferFunction("fire", 0, 255);
  s.tf.unit_distance = double(n) / 64.0;
  s.device_mem = device_mib << 20;
  s.host_mem = 2ull << 30;
  RenderStats full, lod;
  const ImageRGBA a = renderOpenCL(ptrs, dev, s, &full);
  s.lod = -1;
  const ImageRGBA b = renderOpenCL(ptrs, dev, s, &lod);
  std::printf("%lld^3 into %dx%d on %s, --device-mem %llu MiB\n", (long long)n, image, image,
              dev.limits().name.c_str(), (unsigned long long)device_mib);
  std::printf("  --lod 0:    %14llu bytes read, %8.2f s, %d blocks\n", (unsigned long long)full.bytes_read,
              full.total_s, full.blocks_rendered);
  std::printf("  --lod auto: %14llu bytes read, %8.2f s, blocks per level:", (unsigned long long)lod.bytes_read,
              lod.total_s);
  for (const auto& [l, c] : lod.blocks_by_lod) std::printf(" L%d=%d", l, c);
  std::printf("\n  %.1fx fewer bytes, %.1fx faster, PSNR %.1f dB against full resolution\n",
              double(full.bytes_read) / double(lod.bytes_read), full.total_s / lod.total_s, psnr(a, b));
  if (!csv.empty()) {
    FILE* f = std::fopen(csv.c_str(), "w");
    std::fprintf(f, "size,image,lod_pixels,bytes_read,time_s,psnr_db,blocks\n");
    std::fprintf(f, "%lld,%d,0,%llu,%.4f,inf,%d\n", (long long)n, image, (unsigned long long)full.bytes_read, full.total_s,
                 full.blocks_rendered);
    for (const double px : {0.5, 1.0, 2.0, 4.0, 8.0, 16.0}) {
      s.lod_pixels = px;
      RenderStats st;
      const ImageRGBA c = renderOpenCL(ptrs, dev, s, &st);
      std::printf("  --lod-pixels %5.1f: %14llu bytes, %7.2f s, PSNR %6.1f dB\n", px, (unsigned long long)st.bytes_read,
                  st.total_s, psnr(a, c));
      std::fprintf(f, "%lld,%d,%g,%llu,%.4f,%.3f,%d\n", (long long)n, image, px, (unsigned long long)st.bytes_read,
                   st.total_s, psnr(a, c), st.blocks_rendered);
    }
    std::fclose(f);
  }
  if (!keep) std::filesystem::remove_all(dir);
  return 0;
}
