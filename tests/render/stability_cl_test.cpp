// Where bricked volume renderers are known to break: the named scenes of
// support/stability_scenes.h, each rendered out of core over many blocks (buffers by both ray casters,
// images with manual filtering; pre-integrated scenes also with the image
// sampler's filter) and compared with the C++ reference, every measured
// error printed. Every scene is also rendered gradient-shaded, and (where
// its step allows) in iso mode, whose gradient stencil and segments reach
// furthest across block faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/check/image_metrics.h"
#include "render/check/reference_renderer.h"
#include "support/scenes.h"
#include "support/stability_scenes.h"
#include "support/test_device.h"

namespace clvr {
namespace {
// Its own namespace: the unity build (CLVR_UNITY) compiles this file with
// others that name their helpers alike.
namespace stability_test {

using test::brickBytes;
using test::Scene;
using test::SceneSetup;

std::vector<Scene> scenes() { return test::stabilityScenes(); }

/// What the rays compute: the scene as given, gradient-shaded, or its
/// isosurface.
enum class Look { Plain, Shaded, Iso };

struct Param {
  size_t scene;
  StorageChoice storage;
  Filter filter = Filter::Manual;
  KernelChoice kernel = KernelChoice::Gpu;  ///< buffers run both variants; images the GPU one
  Look look = Look::Plain;
};

/// Applies `look` to a scene's settings (an iso value inside the data).
void applyLook(Look look, SceneSetup& k) {
  if (look == Look::Shaded) k.s.shading = true;
  if (look != Look::Iso) return;
  k.s.mode = RenderMode::Iso;
  k.s.iso = std::isnan(k.iso) ? 0.5 * (k.s.tf.lo() + k.s.tf.hi()) : k.iso;
  k.empty_image = false;  // a transparent transfer function hides no isosurface
  k.ert_free_bound = -1;  // a hit is opaque: no ert makes it lossy
}

/// Iso mode needs a step of at most 0.99 voxel (checked by IsoStepTooLarge).
bool isoAllowed(const Scene& scene) {
  SceneSetup k = scene.build();
  return k.s.stepFor(k.src->info().spacing) <= 0.99 * std::min({k.src->info().spacing.x, k.src->info().spacing.y,
                                                                  k.src->info().spacing.z});
}

class Stability : public testing::TestWithParam<Param> {};

TEST_P(Stability, OutOfCoreMatchesTheReference) {
  const Scene scene = scenes()[GetParam().scene];
  SceneSetup k = scene.build();
  k.s.storage = GetParam().storage;
  k.s.block_cost_s = 1e-4;  // a fixed cost model: partitions independent of machine load
  k.s.filter = GetParam().filter;
  k.s.kernel = GetParam().kernel;
  applyLook(GetParam().look, k);
  k.s.device_mem = test::budgetForBlocks(*k.src, k.s, k.block_bytes ? k.block_bytes : brickBytes(*k.src));

  const std::vector<float> volume = readWholeVolume(*k.src, 1ull << 30);
  const ImageRGBA ref = renderReference(volume, k.src->info(), k.s);
  RenderStats stats;
  const ImageRGBA img = renderOpenCL(*k.src, test::testDevice(), k.s, &stats);
  const ErrorMetrics m = computeErrorMetrics(img, ref);
  const Look look = GetParam().look;
  std::printf("  %-40s %-6s %-3s %-7s %3d blocks (%3d rendered)  %s  mean alpha %.3f\n", scene.name,
              look == Look::Plain ? "plain" : look == Look::Shaded ? "shaded" : "iso", stats.kernel.c_str(),
              GetParam().storage == StorageChoice::Buffer ? "buffer"
              : GetParam().filter == Filter::Manual       ? "image"
                                                          : "imageHW", stats.blocks_total,
              stats.blocks_rendered, m.summary().c_str(), test::meanAlpha(ref));
  EXPECT_LE(m.maxAbs(), test::kOneLevel);
  // Buffers and manual filtering do the reference's float operations, so
  // anything above rounding (measured <= 5.2e-6) is a regression long before
  // it reaches 1/255. The image sampler's filter is only held to 1/255.
  // In iso mode an image's normalized fetch (v / 255 * 255) may move a hit
  // by a bisection interval: those are held to 1/255 only (measured 8.3e-5).
  if (k.s.storage == StorageChoice::Buffer || (k.s.filter == Filter::Manual && look != Look::Iso)) {
    EXPECT_LE(m.maxAbs(), 1e-4);
  }
  // Iso culling merges the bricks it culls into larger leaves, so an iso
  // partition has fewer blocks (still at least 7 in every scene).
  EXPECT_GE(stats.blocks_total, look == Look::Iso ? std::min(k.min_blocks, 7) : k.min_blocks);
  // (One pixel's ray stops at its hit: the blocks behind it are culled.)
  if (look == Look::Iso && k.s.width * k.s.height > 1) {
    EXPECT_GE(stats.blocks_rendered, 4);
  }
  EXPECT_LE(stats.device_mem_peak, k.s.device_mem);
  if (k.empty_image) {
    EXPECT_EQ(test::meanAlpha(ref), 0.0);
    EXPECT_EQ(test::meanAlpha(img), 0.0);
    EXPECT_EQ(stats.blocks_rendered, 0) << "a transparent transfer function culls every block";
  } else {
    EXPECT_GT(test::meanAlpha(ref), 0.01) << "the image is nearly empty: the scene proves nothing";
  }
  if (k.ert_free_bound > 0) {
    RenderSettings full = k.s;
    full.ert = 1.0f;
    const ErrorMetrics lossy = computeErrorMetrics(img, renderReference(volume, k.src->info(), full));
    std::printf("  %-40s against the ert = 1 reference: %s (stated bound %g)\n", "", lossy.summary().c_str(),
                k.ert_free_bound);
    EXPECT_LE(lossy.maxAbs(), k.ert_free_bound);
    if (k.s.ert < 1.0f) {
      RenderStats full_stats;
      renderOpenCL(*k.src, test::testDevice(), full, &full_stats);
      std::printf("  %-40s samples %llu with ert %.2f, %llu without\n", "", (unsigned long long)stats.samples,
                  double(k.s.ert), (unsigned long long)full_stats.samples);
      EXPECT_LT(double(stats.samples), 0.9 * double(full_stats.samples)) << "early termination saves samples";
      // Across blocks: a block's rays start from the opacity in front, so
      // many blocks take (almost) the samples one block takes.
      RenderSettings one = k.s;
      one.device_mem = test::budgetForBlocks(*k.src, one, 64ull << 20);
      RenderStats one_stats;
      renderOpenCL(*k.src, test::testDevice(), one, &one_stats);
      std::printf("  %-40s samples %llu in one block\n", "", (unsigned long long)one_stats.samples);
      EXPECT_EQ(one_stats.blocks_total, 1);
      EXPECT_LE(double(stats.samples), 1.01 * double(one_stats.samples));
    }
  }
}

std::vector<Param> params() {
  // The three ways of casting: buffers by the CPU and the GPU variant, and
  // images with manual filtering.
  const Param ways[] = {{0, StorageChoice::Buffer, Filter::Manual, KernelChoice::Cpu},
                        {0, StorageChoice::Buffer, Filter::Manual, KernelChoice::Gpu},
                        {0, StorageChoice::Image, Filter::Manual, KernelChoice::Gpu}};
  const auto at = [](Param q, size_t scene, Look look) {
    q.scene = scene;
    q.look = look;
    return q;
  };
  std::vector<Param> p;
  for (size_t i = 0; i < scenes().size(); ++i)
    for (const Param& way : ways) {
      // The 4096x4096 image (half a minute a render here) on the GPU variant
      // once, on images: buffers change its fetch, not its launch.
      if (way.storage == StorageChoice::Buffer && way.kernel == KernelChoice::Gpu &&
          std::string(scenes()[i].name) == "image_4096x4096")
        continue;
      p.push_back(at(way, i, Look::Plain));
    }
  // The image sampler's filter where a pre-integrated segment ends past the
  // volume's faces (the slot is larger than most blocks).
  for (size_t i = 0; i < scenes().size(); ++i)
    if (std::string(scenes()[i].name).rfind("preintegrated", 0) == 0 ||
        std::string(scenes()[i].name).find("_preintegrated") != std::string::npos)
      p.push_back({i, StorageChoice::Image, Filter::Hardware});
  // Shaded and iso, each scene once per look on one of the three ways of
  // casting, taken in turn: every scene meets every look, and every look
  // every way of casting on about eight scenes, in a third of the renders
  // (and kernel builds) of the full product. The plain renders above keep
  // the full product. The 4096x4096 image costs seconds and adds no face.
  for (size_t i = 0; i < scenes().size(); ++i) {
    if (std::string(scenes()[i].name) == "image_4096x4096") continue;
    for (const Look look : {Look::Shaded, Look::Iso}) {
      if (look == Look::Iso && !isoAllowed(scenes()[i])) continue;
      p.push_back(at(ways[(i + (look == Look::Iso ? 1 : 0)) % 3], i, look));
    }
  }
  return p;
}

INSTANTIATE_TEST_SUITE_P(Scenes, Stability, testing::ValuesIn(params()), [](const testing::TestParamInfo<Param>& p) {
  return std::string(scenes()[p.param.scene].name) +
         (p.param.look == Look::Shaded ? "_shaded" : p.param.look == Look::Iso ? "_iso" : "") +
         (p.param.storage == StorageChoice::Buffer ? (p.param.kernel == KernelChoice::Cpu ? "_buffer_cpu" : "_buffer_gpu")
          : p.param.filter == Filter::Manual       ? "_image_manual"
                                                   : "_image_hardware");
});

TEST(StabilitySuite, HasAtLeastTwentyNamedScenes) { EXPECT_GE(scenes().size(), 20u); }

}  // namespace stability_test
}  // namespace
}  // namespace clvr
