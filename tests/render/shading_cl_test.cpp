// Shading and iso mode against closed forms, out of core over many blocks:
// a linear ramp's constant gradient gives every shaded sample the same
// Blinn-Phong factor; a sphere's distance field puts the isosurface hit at the
// root of the trilinear interpolant along the ray with a radial normal; iso
// culling reads fewer bytes for the same image; and iso rays jump over the
// macro-cells that exclude the value, for the same image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "render/check/image_metrics.h"
#include "render/check/reference_renderer.h"
#include "shared/sampling.h"
#include "support/scenes.h"
#include "support/test_device.h"

namespace clvr {
namespace {

uint64_t largestBrick(const BrickSource& src) {
  uint64_t b = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) b = std::max(b, src.brick(i).bytes);
  return b;
}

/// Renders `s` with the reference and both ray casters over the smallest
/// budget (one brick per block); calls check(name, image, stats).
template <typename Check>
void renderAllPaths(const BrickSource& src, RenderSettings s, const Check& check) {
  s.block_cost_s = 1e-4;  // a fixed cost model: partitions independent of machine load
  RenderStats ref_stats;
  check("reference", renderReference(readWholeVolume(src, 1ull << 30), src.info(), s), ref_stats);
  for (const KernelChoice kernel : {KernelChoice::Cpu, KernelChoice::Gpu}) {
    s.kernel = kernel;
    s.device_mem = test::budgetForBlocks(src, s, largestBrick(src));
    RenderStats stats;
    const ImageRGBA img = renderOpenCL(src, test::testDevice(), s, &stats);
    check(kernel == KernelChoice::Cpu ? "cpu" : "gpu", img, stats);
  }
}

TEST(ShadingOpenCL, LinearRampShadesAsItsConstantGradient) {
  // f = 10 i on x only, spacing (2, 1, 1.5): the gradient is (5, 0, 0) per
  // world unit everywhere the transfer function is opaque (its stencil stays
  // off the box faces), so with a white transfer function every pixel's
  // rgb / alpha is ka + kd |n.l| + ks |n.l|^p with n = +x and l = -view.
  auto src = test::indexVolume({25, 17, 17}, DType::U8, 8, [](int64_t i, int64_t, int64_t) { return 10.0 * double(i); },
                               {2.0, 1.0, 1.5});
  RenderSettings s = test::baseSettings(24, 24);
  const glm::dvec3 centre(24, 8, 12), eye = centre + 150.0 * glm::normalize(glm::dvec3(-0.6, -0.5, 0.62));
  s.camera = test::lookAt(eye, centre, {0, 0, 1}, 30, 20);
  s.tf.points = {{0, 1, 1, 1, 0},     {25, 1, 1, 1, 0},    {35, 1, 1, 1, 0.3},
                 {205, 1, 1, 1, 0.3}, {215, 1, 1, 1, 0},   {240, 1, 1, 1, 0}};
  s.shading = true;
  s.material = {0.2f, 0.5f, 0.3f, 8.0f};
  const double cosine = std::fabs(glm::normalize(centre - eye).x);
  const double expected = 0.2 + 0.5 * cosine + 0.3 * std::pow(cosine, 8.0);
  for (const Classify method : {Classify::Post, Classify::Preintegrated}) {
    s.classify = method;
    renderAllPaths(*src, s, [&](const char* path, const ImageRGBA& img, const RenderStats& stats) {
      double worst = 0.0;
      int lit = 0;
      for (size_t p = 0; p < img.rgba.size() / 4; ++p) {
        const float* px = &img.rgba[p * 4];
        if (px[3] < 0.01f) continue;
        ++lit;
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(double(px[c]) / double(px[3]) - expected));
      }
      std::printf("  %-9s %-13s %3d blocks: rgb/alpha = %.6f (closed form), max |error| %.3g over %d pixels\n", path,
                  method == Classify::Post ? "post" : "preintegrated", stats.blocks_total, expected, worst, lit);
      EXPECT_GT(lit, 200) << path;
      EXPECT_LE(worst, method == Classify::Post ? 1e-5 : 1e-4) << path;
      if (std::string(path) != "reference") {
        EXPECT_GE(stats.blocks_total, 8) << path;
      }
    });
  }
}

/// The trilinear interpolant of `vol` at x (voxel coordinates), in double.
double trilinear(const std::vector<float>& vol, const Index3& dims, const glm::dvec3& x) {
  const auto at = [&](int64_t i, int64_t j, int64_t k) {
    i = std::clamp<int64_t>(i, 0, dims[0] - 1);
    j = std::clamp<int64_t>(j, 0, dims[1] - 1);
    k = std::clamp<int64_t>(k, 0, dims[2] - 1);
    return double(vol[size_t((k * dims[1] + j) * dims[0] + i)]);
  };
  const glm::dvec3 b = glm::floor(x), f = x - b;
  const int64_t i = int64_t(b.x), j = int64_t(b.y), k = int64_t(b.z);
  double v = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
    v += at(i + dx, j + dy, k + dz) * (dx ? f.x : 1 - f.x) * (dy ? f.y : 1 - f.y) * (dz ? f.z : 1 - f.z);
  }
  return v;
}

TEST(ShadingOpenCL, SphereIsoHitsTheInterpolantsRootWithARadialNormal) {
  // f = |x - c|, iso r: along each central ray (closest approach under 0.7 r,
  // so the first root is a clean crossing) the hit is the first root of the
  // trilinear interpolant, refined in double; 8 bisections of a half-voxel
  // step leave at most 0.5 / 512 voxel. The normal is the central-difference
  // gradient of the interpolant, which for r = 12 stays within a degree of
  // the radial direction.
  const glm::dvec3 c(19.3, 20.1, 19.7);
  const double r = 12.0;
  const Index3 dims{40, 40, 40};
  auto src = test::indexVolume(dims, DType::F32, 8, [&](int64_t i, int64_t j, int64_t k) {
    return glm::length(glm::dvec3(double(i), double(j), double(k)) - c);
  });
  const std::vector<float> vol = readWholeVolume(*src, 1ull << 30);
  RenderSettings s = test::baseSettings(32, 32, 0.0, 40.0);
  s.camera = test::lookAt({-40, 8, 34}, c, {0, 0, 1}, 36);
  s.mode = RenderMode::Iso;
  s.iso = r;
  const ClvrCamera cam = toDevice(resolveCamera(s.camera, src->info(), s.width, s.height), src->info());
  for (const int out : {1, 2}) {
    s.iso_out = out;
    renderAllPaths(*src, s, [&](const char* path, const ImageRGBA& img, const RenderStats& stats) {
      double worst = 0.0;
      int checked = 0;
      for (int py = 0; py < s.height; ++py)
        for (int px = 0; px < s.width; ++px) {
          float o[3], d[3];
          clvr_pixel_ray(&cam, px, py, o, d);
          const glm::dvec3 od(o[0], o[1], o[2]), dd(d[0], d[1], d[2]);
          const double t_close = glm::dot(c - od, dd) / glm::dot(dd, dd);
          if (glm::length(od + t_close * dd - c) > 0.7 * r) continue;
          const float* p = img.at(px, py);
          EXPECT_EQ(p[3], 1.0f) << path << " pixel " << px << "," << py << " missed the sphere";
          // The first crossing of the interpolant: march to it, then bisect.
          double ta = 0.0, tb = 0.0;
          for (double t = 0.0; t < t_close; t += 0.05) {
            if (trilinear(vol, dims, od + (t + 0.05) * dd) <= r) {
              ta = t, tb = t + 0.05;
              break;
            }
          }
          for (int k = 0; k < 60; ++k) {
            const double tm = 0.5 * (ta + tb);
            (trilinear(vol, dims, od + tm * dd) > r ? ta : tb) = tm;
          }
          const glm::dvec3 hit = od + ta * dd;
          if (out == 1) {
            worst = std::max(worst, std::fabs(double(p[0]) - ta) * glm::length(dd));  // voxels
          } else {
            const glm::dvec3 n(p[0], p[1], p[2]);
            const double cosine = glm::dot(glm::normalize(n), glm::normalize(hit - c));
            worst = std::max(worst, std::acos(std::min(1.0, cosine)) * 180.0 / M_PI);
          }
          ++checked;
        }
      std::printf("  %-9s %3d blocks (%2d culled iso_range): %s max %.3g %s over %d pixels\n", path,
                  stats.blocks_total, stats.blocks_culled.count("iso_range") ? stats.blocks_culled.at("iso_range") : 0,
                  out == 1 ? "hit distance from the root" : "normal from radial", worst,
                  out == 1 ? "voxel" : "degrees", checked);
      EXPECT_GT(checked, 100) << path;
      EXPECT_LE(worst, out == 1 ? 1e-3 : 1.0) << path;
    });
  }
}

TEST(ShadingOpenCL, IsoCullingReadsFewerBytesForTheSameImage) {
  // A small ball in a 64^3 volume of 16^3 bricks: only the bricks whose range
  // (ghosts included) holds the iso value are read. The transfer function is
  // transparent everywhere, which must not cull anything in iso mode.
  const glm::dvec3 c(20.5, 40.2, 30.7);
  auto src = test::indexVolume({64, 64, 64}, DType::U8, 16, [&](int64_t i, int64_t j, int64_t k) {
    // 0 or 1 outside the ball, so no brick is constant (those are filled, not read).
    return std::max(double((i + j + k) & 1),
                    255.0 * (1.0 - glm::length(glm::dvec3(double(i), double(j), double(k)) - c) / 20.0));
  });
  RenderSettings s = test::baseSettings(48, 48);
  s.tf.points = {{0, 1, 0.5, 0.2, 0}, {255, 1, 0.5, 0.2, 0}};
  s.mode = RenderMode::Iso;
  s.iso = 128.0;
  s.block_cost_s = 1e-4;
  s.device_mem = test::budgetForBlocks(*src, s, largestBrick(*src));
  for (const KernelChoice kernel : {KernelChoice::Cpu, KernelChoice::Gpu}) {
    s.kernel = kernel;
    const auto [a, b, culled, full] = test::renderCulledAndNot(*src, s);
    const int by_iso = culled.blocks_culled.count("iso_range") ? culled.blocks_culled.at("iso_range") : 0;
    const float diff = computeErrorMetrics(a, b).maxAbs();
    std::printf("  %s: %llu bytes read culled (%d blocks culled iso_range), %llu with --no-cull; max difference %g\n",
                culled.kernel.c_str(), (unsigned long long)culled.bytes_read, by_iso,
                (unsigned long long)full.bytes_read, double(diff));
    EXPECT_EQ(diff, 0.0f);
    EXPECT_GT(test::meanAlpha(a), 0.02);
    EXPECT_GT(by_iso, 0);
    EXPECT_EQ(culled.blocks_culled.count("empty"), 0u) << "the transfer function culls nothing in iso mode";
    EXPECT_LT(double(culled.bytes_read), 0.25 * double(full.bytes_read));
  }
}

TEST(ShadingOpenCL, IsoRaysJumpOverTheCellsThatExcludeTheValue) {
  // One block of 64^3 (a single brick, so no brick is culled and nothing
  // but the rays' own jumps saves samples): a ball of radius 18 whose
  // values fall 6 per voxel from 255 at the centre, and a noisy 0-40
  // around it. Only the cells round its surface hold 128: a ray crosses the
  // others with a range lookup each (and a sample next to a cell that may
  // hold the value), through the margin to the ball or past it, and its hit
  // is the same, found in the same segment. (It still takes every sample of
  // the cells it meets the surface in, up to 8 voxels deep.)
  const glm::dvec3 c(33.2, 30.7, 31.9);
  auto src = test::indexVolume({64, 64, 64}, DType::U8, 64, [&](int64_t i, int64_t j, int64_t k) {
    const double r = glm::length(glm::dvec3(double(i), double(j), double(k)) - c);
    const double noise = double((i * 7 + j * 13 + k * 29) % 41);
    return std::clamp(128.0 + 6.0 * (18.0 - r), noise, 255.0);
  });
  RenderSettings s = test::baseSettings(48, 48);
  s.tf.points = {{0, 1, 0.5, 0.2, 0}, {255, 1, 0.5, 0.2, 0}};
  s.mode = RenderMode::Iso;
  s.iso = 128.0;
  s.camera.distance = 2.0;
  s.block_cost_s = 1e-4;
  const ImageRGBA ref = renderReference(*src, s);
  for (const KernelChoice kernel : {KernelChoice::Cpu, KernelChoice::Gpu}) {
    s.kernel = kernel;
    const auto [a, b, culled, full] = test::renderCulledAndNot(*src, s);
    std::printf("  %s: %d block(s), %llu samples, %llu with --no-cull (%.1fx fewer); max difference to --no-cull %g, "
                "to the reference %g\n",
                culled.kernel.c_str(), culled.blocks_rendered, (unsigned long long)culled.samples,
                (unsigned long long)full.samples, double(full.samples) / double(std::max<uint64_t>(culled.samples, 1)),
                double(maxAbsDifference(a, b)), double(maxAbsDifference(a, ref)));
    ASSERT_EQ(culled.blocks_rendered, 1);
    EXPECT_EQ(maxAbsDifference(a, b), 0.0f);
    EXPECT_LE(maxAbsDifference(a, ref), 1e-5f);
    EXPECT_GT(test::meanAlpha(a), 0.1);
    EXPECT_LT(culled.samples * 2, full.samples);
  }
}

TEST(ShadingOpenCL, IsoRaysTakeAnEmptyCellsSampleWhereASegmentOutOfOrIntoItNeedsIt) {
  // A wall: 0 up to x = 24, 255 from x = 25, iso 128, so the surface lies at
  // x ~ 24.5, in the cells [24, 32) that may hold the value, next to cells
  // on either side that exclude it (voxels 16..24 all 0, 32..40 all 255).
  // At a step of 0.95 voxel a ray's bracketing segment runs from a sample in
  // an excluded cell to one past the surface, or from a sample before it
  // into the excluded cell beyond: the rays jump over excluded cells and
  // take their samples only where such a segment needs one, and the hit
  // must be the reference's. From both sides, in one block and in many.
  for (const int64_t brick : {int64_t(64), int64_t(16)}) {
    auto src = test::indexVolume({64, 64, 64}, DType::U8, brick, [](int64_t i, int64_t j, int64_t k) {
      return i <= 24 ? double((j + k) & 1) : 255.0 - double((j * 3 + k) & 3);
    });
    for (const double az : {20.0, 200.0}) {
      RenderSettings s = test::baseSettings(40, 40);
      s.tf.points = {{0, 1, 0.5, 0.2, 0}, {255, 1, 0.5, 0.2, 0}};
      s.mode = RenderMode::Iso;
      s.iso = 128.0;
      s.step = 0.95;
      s.camera = test::orbit(az, 25.0, 2.2);
      ImageRGBA ref;
      renderAllPaths(*src, s, [&](const char* name, const ImageRGBA& img, const RenderStats& st) {
        if (std::string(name) == "reference") {
          ref = img;
          EXPECT_GT(test::meanAlpha(img), 0.2) << "the wall fills much of the image";
          return;
        }
        EXPECT_LE(maxAbsDifference(img, ref), 1e-5f) << name << ", bricks of " << brick << ", azimuth " << az;
        std::printf("  %s, bricks of %lld, azimuth %g: %llu samples\n", name, (long long)brick, az,
                    (unsigned long long)st.samples);
      });
    }
  }
}

}  // namespace
}  // namespace clvr
