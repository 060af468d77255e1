// Reference ray casting on the host, one thread per core over image rows.
#include "render/check/reference_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "cache/block_assembly.h"
#include "cache/brick_cache.h"
#include "render/scene/preintegration.h"
#include "render/scene/projection.h"
#include "render/scene/shading.h"
#include "shared/projection.h"
#include "shared/sampling.h"
#include "shared/shading.h"
#include "util/error.h"

namespace clvr {
namespace {

template <typename T>
void widen(const std::byte* in, size_t n, float* out) {
  for (size_t i = 0; i < n; ++i) {
    T v;
    std::memcpy(&v, in + i * sizeof(T), sizeof(T));
    out[i] = float(v);
  }
}

}  // namespace

std::vector<float> readWholeVolume(const BrickSource& src, uint64_t host_mem, RenderStats* stats) {
  const VolumeInfo& v = src.info();
  uint64_t largest = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) largest = std::max(largest, src.brick(i).bytes);
  BrickCache cache(src, std::max(host_mem, largest));
  std::vector<std::byte> raw(v.bytes());
  assembleBlock(cache, src, Box3{{0, 0, 0}, v.dims}, raw.data());
  std::vector<float> out(size_t(v.voxelCount()));
  const size_t n = out.size();
  switch (v.dtype) {
    case DType::U8: widen<uint8_t>(raw.data(), n, out.data()); break;
    case DType::U16: widen<uint16_t>(raw.data(), n, out.data()); break;
    case DType::I16: widen<int16_t>(raw.data(), n, out.data()); break;
    case DType::F32: widen<float>(raw.data(), n, out.data()); break;
  }
  if (stats) {
    stats->bytes_read += cache.bytesRead();
    stats->io_s += cache.ioSeconds();
    stats->host_mem_peak = std::max(stats->host_mem_peak, cache.peakBytes());
  }
  return out;
}

ImageRGBA renderReference(const std::vector<float>& volume, const VolumeInfo& info, const RenderSettings& s,
                          RenderStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  CLVR_CHECK(int64_t(volume.size()) == info.voxelCount());
  checkIsoStep(s, info.spacing);
  const ResolvedCamera rc = resolveCamera(s.camera, info, s.width, s.height);
  const ClvrCamera cam = toDevice(rc, info);
  const float step = float(s.stepFor(info.spacing));
  const TfTable table = classificationTable(s, step);
  const float lo[3] = {0.0f, 0.0f, 0.0f};
  const float hi[3] = {float(info.dims[0] - 1), float(info.dims[1] - 1), float(info.dims[2] - 1)};
  const int closed[3] = {1, 1, 1};
  const int64_t nx = info.dims[0], ny = info.dims[1], nz = info.dims[2];
  const auto voxel = [&](int64_t x, int64_t y, int64_t z) {
    x = std::clamp<int64_t>(x, 0, nx - 1);
    y = std::clamp<int64_t>(y, 0, ny - 1);
    z = std::clamp<int64_t>(z, 0, nz - 1);
    return volume[size_t((z * ny + y) * nx + x)];
  };
  const auto value = [&](const float* x) {
    int i0[3];
    float f[3], c[8];
    clvr_trilinear_base(x, i0, f);
    for (int k = 0; k < 8; ++k) c[k] = voxel(i0[0] + (k & 1), i0[1] + ((k >> 1) & 1), i0[2] + (k >> 2));
    return clvr_trilinear(c, f);
  };
  // Projection modes: every owned sample's value into one accumulator
  // (kernels/shared/projection.h), no early termination; the pixel is its
  // value through the uncorrected table. Returns the samples taken.
  checkProjectionSettings(s);
  const int project = isProjection(s.mode) ? projectionKernelMode(s.mode) : 0;
  const auto projectRay = [&](const float* o, const float* d, float* rgba) {
    uint64_t looked = 0;
    float v = clvr_project_identity(project), count = 0.0f;
    int n0, n1;
    if (clvr_sample_range(o, d, lo, hi, step, 0x7fffff00, &n0, &n1))
      for (int n = n0; n <= n1; ++n) {
        float x[3];
        clvr_sample_position(o, d, n, step, x);
        if (!clvr_owns(x, lo, hi, closed)) continue;
        clvr_project_add(project, &v, &count, value(x));
        ++looked;
      }
    clvr_project_resolve(project, table.entries.data(), table.size, table.lo, table.scale, v, count, rgba);
    return looked;
  };

  const ClvrShade sh = shadeParams(s, info);
  const float iso = sh.iso;
  // The world-space gradient at x: central differences of the interpolant
  // one voxel either side, stencil points clamped to the box.
  const auto gradient = [&](const float* x, float* g) {
    float fp[3], fm[3], p[3];
    for (int a = 0; a < 3; ++a) {
      clvr_stencil_point(x, a, 1.0f, &sh, p);
      fp[a] = value(p);
      clvr_stencil_point(x, a, -1.0f, &sh, p);
      fm[a] = value(p);
    }
    clvr_gradient(fp, fm, &sh, g);
  };
  // Composite mode: a sample's (or segment's) premultiplied colour, shaded
  // at x when asked; only samples with opacity are shaded.
  const auto classifyAt = [&](const float* o, const float* d, int n, const float* x, float* rgba) {
    if (table.preintegrated) {
      // Segment n runs to sample n+1 (or 0.99 voxel along the ray for long
      // steps), exactly as the kernel takes it.
      float xb[3];
      clvr_segment_end(o, d, n, step, x, xb);
      clvr_classify_preint(table.entries.data(), table.size, table.lo, table.scale, value(x), value(xb), rgba);
    } else {
      clvr_classify(table.entries.data(), table.size, table.lo, table.scale, value(x), rgba);
    }
    if (s.shading && rgba[3] > 0.0f) {
      float g[3];
      gradient(x, g);
      clvr_shade(rgba, g, d, &sh);
    }
  };
  // Iso mode: the first segment with both samples in the box that brackets
  // the iso value, refined by bisection; the pixel is the shaded iso colour,
  // opaque. Returns the samples looked at.
  const auto isoRay = [&](const float* o, const float* d, int n0, int n1, float* acc) {
    uint64_t looked = 0;
    int prev = -2;
    float fprev = 0.0f;
    for (int n = n0; n <= n1; ++n) {
      float x[3];
      clvr_sample_position(o, d, n, step, x);
      if (!clvr_owns(x, lo, hi, closed)) continue;
      const float f = value(x);
      ++looked;
      if (prev == n - 1 && clvr_iso_brackets(fprev, f, iso)) {
        float ta = float(n - 1) * step, tb = float(n) * step, fa = fprev, xm[3];
        for (int k = 0; k < CLVR_ISO_STEPS; ++k) {
          const float tm = 0.5f * (ta + tb);
          for (int a = 0; a < 3; ++a) xm[a] = o[a] + tm * d[a];
          clvr_iso_bisect(&ta, &tb, &fa, tm, value(xm), iso);
        }
        const float th = 0.5f * (ta + tb);
        for (int a = 0; a < 3; ++a) xm[a] = o[a] + th * d[a];
        float g[3];
        gradient(xm, g);
        acc[0] = sh.iso_rgb.x, acc[1] = sh.iso_rgb.y, acc[2] = sh.iso_rgb.z, acc[3] = 1.0f;
        clvr_shade(acc, g, d, &sh);
        if (s.iso_out) clvr_iso_out(s.iso_out, th, g, acc);
        break;
      }
      prev = n;
      fprev = f;
    }
    return looked;
  };

  ImageRGBA img(s.width, s.height);
  std::atomic<uint64_t> samples{0};
  std::atomic<int> next_row{0};
  const auto worker = [&] {
    uint64_t taken = 0;
    for (int py = next_row++; py < s.height; py = next_row++) {
      for (int px = 0; px < s.width; ++px) {
        float o[3], d[3], acc[4] = {0, 0, 0, 0};
        clvr_pixel_ray(&cam, px, py, o, d);
        if (project) {
          taken += projectRay(o, d, img.at(px, py));
          continue;
        }
        int n0, n1;
        if (clvr_sample_range(o, d, lo, hi, step, 0x7fffff00, &n0, &n1)) {
          if (s.mode == RenderMode::Iso) {
            taken += isoRay(o, d, n0, n1, acc);
          } else {
            for (int n = n0; n <= n1; ++n) {
              float x[3];
              clvr_sample_position(o, d, n, step, x);
              if (!clvr_owns(x, lo, hi, closed)) continue;
              float rgba[4];
              classifyAt(o, d, n, x, rgba);
              clvr_under(acc, rgba);
              ++taken;
              if (acc[3] >= s.terminationOpacity()) break;
            }
          }
        }
        std::copy(acc, acc + 4, img.at(px, py));
      }
    }
    samples += taken;
  };
  const unsigned threads = std::max(1u, std::min(std::thread::hardware_concurrency(), 16u));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (stats) {
    stats->samples += samples;
    stats->kernel_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->device = "reference (C++ on the host)";
    stats->blocks_total = stats->blocks_rendered = 1;
  }
  return img;
}

ImageRGBA renderReference(const BrickSource& src, const RenderSettings& s, RenderStats* stats) {
  return renderReference(readWholeVolume(src, s.host_mem, stats), src.info(), s, stats);
}

}  // namespace clvr
