// Where bricked volume renderers are known to break: a table of named scenes,
// each rendered out of core over many blocks (buffers by both ray casters,
// images with manual filtering; pre-integrated scenes also with the image
// sampler's filter) and compared with the C++ reference, every measured
// error printed. Every scene is also rendered gradient-shaded, and (where
// its step allows) in iso mode, whose gradient stencil and segments reach
// furthest across block faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "io/procedural.h"
#include "render/check/image_metrics.h"
#include "render/check/reference_renderer.h"
#include "support/scenes.h"
#include "support/test_device.h"

namespace clvr {
namespace {

constexpr float kBound = 1.0f / 255.0f;

/// One scene: a volume, the render settings and the blocks it is cut into.
struct SceneSetup {
  std::unique_ptr<MemorySource> src;
  RenderSettings s;
  uint64_t block_bytes = 0;  ///< the device budget left for blocks; 0: the largest brick (smallest legal)
  int min_blocks = 8;
  bool empty_image = false;  ///< the image must be exactly transparent
  double ert_free_bound = -1;  ///< > 0: also compare with the ert = 1 reference under this (stated) bound
  double iso = std::numeric_limits<double>::quiet_NaN();  ///< iso mode's value; NaN: the middle of the tf's range
};

struct Scene {
  const char* name;
  std::function<SceneSetup()> build;
};

using test::lookAt;

CameraSpec orbit(double az, double el, double dist = 3.0) {
  CameraSpec c;
  c.azimuth = az;
  c.elevation = el;
  c.distance = dist;
  return c;
}

/// A named field over `dims` (any shape) in `dtype`'s full range.
std::unique_ptr<MemorySource> field(const std::string& name, const Index3& dims, DType t, int64_t brick,
                                    glm::dvec3 spacing = {1, 1, 1}) {
  VolumeInfo v;
  v.dims = dims;
  v.dtype = t;
  v.spacing = spacing;
  return std::make_unique<MemorySource>(sampleField(v, namedField(name)), v, brick, 2);
}

SceneSetup basic(std::unique_ptr<MemorySource> src, int w = 64, int h = 64, double vlo = 0, double vhi = 255) {
  SceneSetup k;
  k.src = std::move(src);
  k.s = test::baseSettings(w, h, vlo, vhi);
  k.s.camera = orbit(30, 20);
  return k;
}

uint64_t brickBytes(const BrickSource& src) {
  uint64_t largest = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) largest = std::max(largest, src.brick(i).bytes);
  return largest;
}

std::vector<Scene> scenes() {
  return {
      {"rays_parallel_to_block_faces",
       [] {
         // 65 pixels over half height 32.5: pixel rays run along z at integer
         // x and y, i.e. inside the block faces at multiples of 16.
         SceneSetup k = basic(field("marschner-lobb", {65, 65, 65}, DType::U8, 16), 65, 65);
         k.s.camera = lookAt({32, 32, -200}, {32, 32, 32}, {0, 1, 0}, 30, 32.5);
         k.block_bytes = 3 * 20 * 20 * 20;
         return k;
       }},
      {"eye_on_split_plane",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.camera = lookAt({32, 20, 30}, {50, 50, 40}, {0, 0, 1}, 70);
         k.block_bytes = 4 * 20 * 20 * 20;
         return k;
       }},
      {"eye_inside_a_block",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.camera = lookAt({10, 12, 40}, {50, 40, 30}, {0, 0, 1}, 80);
         k.block_bytes = 4 * 20 * 20 * 20;
         return k;
       }},
      {"near_plane_cuts_the_volume",
       [] {
         // The eye sits at the centre looking at a corner with a 120-degree
         // field: the rays' t >= 0 start cuts every block around the eye.
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.camera = lookAt({31.5, 31.5, 31.5}, {0, 0, 0}, {0, 0, 1}, 120);
         k.block_bytes = 4 * 20 * 20 * 20;
         return k;
       }},
      {"one_voxel_thin_blocks",
       [] {
         // 17 = 4*4 + 1: the last brick on each axis is one voxel thick.
         SceneSetup k = basic(field("marschner-lobb", {17, 17, 17}, DType::U8, 4));
         k.min_blocks = 48;
         return k;
       }},
      {"anisotropic_spacing_1_1_10",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 8}, DType::U8, 16, {1, 1, 10}));
         k.block_bytes = 2 * 20 * 20 * 8;
         return k;
       }},
      {"prime_dims_97x61x203",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {97, 61, 203}, DType::U8, 32));
         k.block_bytes = 2 * 36 * 36 * 36;
         return k;
       }},
      {"values_change_every_voxel_across_faces",
       [] {
         SceneSetup k = basic(test::indexVolume({32, 32, 32}, DType::U8, 8, [](int64_t i, int64_t j, int64_t l) {
           return ((i + j + l) & 1) ? 255.0 : 0.0;
         }));
         k.block_bytes = 3 * 12 * 12 * 12;
         return k;
       }},
      {"binary_0_or_max",
       [] {
         SceneSetup k = basic(test::indexVolume({40, 40, 40}, DType::U8, 8, [](int64_t i, int64_t j, int64_t l) {
           const uint64_t h = uint64_t(i / 3 * 73856093) ^ uint64_t(j / 3 * 19349663) ^ uint64_t(l / 3 * 83492791);
           return (h >> 3) % 3 == 0 ? 255.0 : 0.0;
         }));
         k.block_bytes = 3 * 12 * 12 * 12;
         return k;
       }},
      {"constant_volume",
       [] {
         SceneSetup k = basic(test::indexVolume({32, 32, 32}, DType::U8, 8, [](int64_t, int64_t, int64_t) { return 150.0; }));
         k.block_bytes = 3 * 12 * 12 * 12;
         k.iso = 150.0;  // f(n) = V everywhere: every segment brackets, the first one hits
         return k;
       }},
      {"float_with_nan_and_inf",
       [] {
         auto src = field("smooth", {33, 33, 33}, DType::F32, 8);
         std::vector<std::byte> data = src->data();
         float* f = reinterpret_cast<float*>(data.data());
         const float special[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::infinity()};
         for (size_t i = 0; i < data.size() / 4; i += 37) f[i] = special[(i / 37) % 3];
         SceneSetup k = basic(std::make_unique<MemorySource>(std::move(data), src->info(), 8, 2), 64, 64, 0.0, 1.0);
         k.block_bytes = 3 * 12 * 12 * 12 * 4;
         return k;
       }},
      {"smallest_legal_budget",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {48, 48, 48}, DType::U8, 12));
         k.block_bytes = 0;
         k.min_blocks = 64;
         return k;
       }},
      {"step_larger_than_a_voxel",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.step = 2.5;
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"step_larger_than_a_voxel_preintegrated",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.step = 2.5;
         k.s.classify = Classify::Preintegrated;
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"step_of_1_64_voxel",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {24, 24, 24}, DType::U8, 8), 32, 32);
         k.s.step = 1.0 / 64.0;
         k.block_bytes = 0;
         k.min_blocks = 27;
         return k;
       }},
      {"tf_saturates_within_one_step",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.tf.points = {{0, 0, 0, 0, 0}, {90, 0.2, 0.3, 0.9, 0}, {100, 1, 0.8, 0.2, 1}, {255, 1, 1, 1, 1}};
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"tf_fully_transparent",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.tf.points = {{0, 1, 1, 1, 0}, {255, 1, 1, 1, 0}};
         k.block_bytes = 3 * 16 * 16 * 16;
         k.empty_image = true;
         k.min_blocks = 1;  // the partition keeps a wholly transparent volume as one culled leaf
         return k;
       }},
      {"image_1x1",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12), 1, 1);
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"image_4096x4096",
       [] {
         SceneSetup k = basic(field("smooth", {8, 8, 8}, DType::U8, 4), 4096, 4096);
         k.s.camera = orbit(30, 20, 1.2);
         k.s.step = 1.0;
         k.min_blocks = 8;
         return k;
       }},
      {"grazing_view_across_many_blocks",
       [] {
         // A flat slab seen 3 degrees above its plane: each ray crosses a
         // row of 16 blocks.
         SceneSetup k = basic(field("marschner-lobb", {128, 128, 6}, DType::U8, 8), 96, 48);
         k.s.camera = orbit(15, 3, 1.5);
         k.min_blocks = 128;
         return k;
       }},
      {"uint16_full_range",
       [] {
         SceneSetup k = basic(test::indexVolume({40, 40, 40}, DType::U16, 10,
                                           [](int64_t i, int64_t j, int64_t l) {
                                             return 65535.0 * double((i + 2 * j + 3 * l) % 41) / 40.0;
                                           }),
                         64, 64, 0, 65535);
         k.block_bytes = 3 * 14 * 14 * 14 * 2;
         return k;
       }},
      {"int16_full_range",
       [] {
         SceneSetup k = basic(test::indexVolume({40, 40, 40}, DType::I16, 10,
                                           [](int64_t i, int64_t j, int64_t l) {
                                             return -32768.0 + 65535.0 * double((3 * i + j + 2 * l) % 37) / 36.0;
                                           }),
                         64, 64, -32768, 32767);
         k.block_bytes = 3 * 14 * 14 * 14 * 2;
         return k;
       }},
      {"early_termination_0_99_across_blocks",
       [] {
         // Lossy: against the ert = 1 reference the missing light is at most
         // the transmittance left, 1 - 0.99 (stated bound 0.01).
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.tf.points = {{0, 0, 0, 0, 0}, {60, 1, 0.5, 0.2, 0.5}, {255, 1, 1, 1, 0.9}};
         k.s.ert = 0.99f;
         k.block_bytes = 3 * 20 * 20 * 20;
         k.ert_free_bound = 0.01;
         return k;
       }},
      {"early_termination_1_is_lossless",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.tf.points = {{0, 0, 0, 0, 0}, {60, 1, 0.5, 0.2, 1}, {255, 1, 1, 1, 1}};
         k.s.ert = 1.0f;
         k.block_bytes = 3 * 20 * 20 * 20;
         return k;
       }},
      {"preintegrated_across_many_blocks",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {64, 64, 64}, DType::U8, 16));
         k.s.classify = Classify::Preintegrated;
         k.s.camera = orbit(-50, 35);
         k.block_bytes = 3 * 20 * 20 * 20;
         return k;
       }},
      {"preintegrated_step_of_one_voxel_on_axis",
       [] {
         // A step of exactly one voxel along x: the segment's back end is
         // pulled in to 0.99 voxel, inside the owning block's ghosts.
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.classify = Classify::Preintegrated;
         k.s.step = 1.0;
         k.s.camera = lookAt({-100, 23.5, 23.5}, {23.5, 23.5, 23.5}, {0, 0, 1}, 30, 24);
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
  };
}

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
  EXPECT_LE(m.maxAbs(), kBound);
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
  if (look == Look::Iso && k.s.width * k.s.height > 1) EXPECT_GE(stats.blocks_rendered, 4);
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
  std::vector<Param> p;
  for (size_t i = 0; i < scenes().size(); ++i)
    for (KernelChoice kc : {KernelChoice::Cpu, KernelChoice::Gpu, KernelChoice::Auto})
      p.push_back({i, kc == KernelChoice::Auto ? StorageChoice::Image : StorageChoice::Buffer, Filter::Manual,
                   kc == KernelChoice::Auto ? KernelChoice::Gpu : kc});
  // The image sampler's filter where a pre-integrated segment ends past the
  // volume's faces (the slot is larger than most blocks).
  for (size_t i = 0; i < scenes().size(); ++i)
    if (std::string(scenes()[i].name).rfind("preintegrated", 0) == 0 ||
        std::string(scenes()[i].name).find("_preintegrated") != std::string::npos)
      p.push_back({i, StorageChoice::Image, Filter::Hardware});
  // Shaded and iso: buffers by both variants and images with manual
  // filtering (the 4096x4096 image costs seconds and adds no face).
  for (size_t i = 0; i < scenes().size(); ++i) {
    if (std::string(scenes()[i].name) == "image_4096x4096") continue;
    for (const Look look : {Look::Shaded, Look::Iso}) {
      if (look == Look::Iso && !isoAllowed(scenes()[i])) continue;
      p.push_back({i, StorageChoice::Buffer, Filter::Manual, KernelChoice::Cpu, look});
      p.push_back({i, StorageChoice::Buffer, Filter::Manual, KernelChoice::Gpu, look});
      p.push_back({i, StorageChoice::Image, Filter::Manual, KernelChoice::Gpu, look});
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

}  // namespace
}  // namespace clvr
