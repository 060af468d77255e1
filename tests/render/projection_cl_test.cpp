// The projection modes (--mode mip|minip|average): out of core over many
// blocks against the C++ reference on the stability scenes, for both ray
// casters; analytic images of one bright (dark) voxel and of a constant
// volume; the value culling reads fewer bytes and leaves the image as it is.
// Every measured difference is printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/check/image_metrics.h"
#include "render/check/reference_renderer.h"
#include "render/opencl/renderer.h"
#include "render/scene/projection.h"
#include "shared/sampling.h"
#include "support/scenes.h"
#include "support/stability_scenes.h"
#include "support/test_device.h"
#include "util/error.h"

namespace clvr {
namespace {

/// Stability scenes that stress the sampling (the eye inside the volume,
/// rays in block faces, one-voxel blocks, NaN and infinite data, a
/// transparent transfer function that must cull nothing, ...).
const char* const kScenes[] = {"rays_parallel_to_block_faces",
                               "eye_on_split_plane",
                               "eye_inside_a_block",
                               "near_plane_cuts_the_volume",
                               "one_voxel_thin_blocks",
                               "anisotropic_spacing_1_1_10",
                               "values_change_every_voxel_across_faces",
                               "binary_0_or_max",
                               "float_with_nan_and_inf",
                               "smallest_legal_budget",
                               "step_larger_than_a_voxel",
                               "grazing_view_across_many_blocks",
                               "int16_full_range",
                               "tf_fully_transparent"};

struct Param {
  const char* scene;
  RenderMode mode;
  KernelChoice kernel;
  StorageChoice storage = StorageChoice::Buffer;  ///< images: the GPU variant
  Filter filter = Filter::Manual;
};

class ProjectionScenes : public testing::TestWithParam<Param> {};

TEST_P(ProjectionScenes, OutOfCoreMatchesTheReference) {
  test::SceneSetup k = test::stabilityScene(GetParam().scene).build();
  k.s.mode = GetParam().mode;
  // A transfer function that shows every value over the scene's range (the
  // scenes' own are transparent at the low values a minimum projects),
  // except where the scene tests a transparent one.
  const double lo = k.s.tf.lo(), hi = k.s.tf.hi();
  if (!k.empty_image)
    k.s.tf.points = {{lo, 0.1, 0.2, 0.8, 0.3}, {0.5 * (lo + hi), 1.0, 0.6, 0.1, 0.7}, {hi, 1, 1, 1, 1}};
  k.s.kernel = GetParam().kernel;
  k.s.storage = GetParam().storage;
  k.s.filter = GetParam().filter;
  k.s.block_cost_s = 1e-4;  // a fixed cost model: partitions independent of machine load
  k.s.device_mem = test::budgetForBlocks(*k.src, k.s, k.block_bytes ? k.block_bytes : test::brickBytes(*k.src));

  const ImageRGBA ref = renderReference(readWholeVolume(*k.src, 1ull << 30), k.src->info(), k.s);
  RenderStats stats;
  const ImageRGBA img = renderOpenCL(*k.src, test::testDevice(), k.s, &stats);
  const ErrorMetrics m = computeErrorMetrics(img, ref);
  std::string culled;
  for (const auto& [why, n] : stats.blocks_culled) culled += fmt(" ", why, " ", n);
  const bool exact = k.s.storage == StorageChoice::Buffer || k.s.filter == Filter::Manual;
  std::printf("  %-40s %-7s %-7s %3d blocks (%3d rendered;%s)  %s  mean alpha %.3f\n", GetParam().scene,
              projectionName(k.s.mode), k.s.storage == StorageChoice::Buffer ? stats.kernel.c_str()
                                        : exact                                ? "image"
                                                                               : "imageHW",
              stats.blocks_total, stats.blocks_rendered,
              culled.c_str(), m.summary().c_str(), test::meanAlpha(ref));
  EXPECT_LE(m.maxAbs(), test::kOneLevel);
  // Buffers and manual filtering do the reference's float operations; only
  // a mean's sum is taken in another order (per block), so anything above
  // rounding is a regression long before it reaches 1/255. The image
  // sampler's filter is only held to 1/255.
  if (exact) {
    EXPECT_LE(m.maxAbs(), 1e-4);
  }
  EXPECT_GE(stats.blocks_total, k.min_blocks);
  EXPECT_LE(stats.device_mem_peak, k.s.device_mem);
  EXPECT_EQ(stats.blocks_culled.count("empty"), 0u) << "the transfer function culls nothing in a projection";
  EXPECT_EQ(stats.blocks_culled.count("occluded"), 0u);
  if (k.empty_image) {
    // A transparent transfer function: every pixel is 0, but each sample
    // still counts (its value is the maximum), so blocks are cast.
    EXPECT_EQ(test::meanAlpha(ref), 0.0);
    EXPECT_GT(stats.blocks_rendered, 0);
    EXPECT_GE(stats.blocks_total, 8);
  } else {
    EXPECT_GT(test::meanAlpha(ref), 0.01) << "the image is nearly empty: the scene proves nothing";
  }
}

std::vector<Param> params() {
  // Each scene in each mode once, the two ray casters (and, on images, the
  // two filters) taken in turn: every scene meets both casters, and every
  // mode every caster on seven scenes, in half the renders and kernel
  // builds of the full product.
  const RenderMode modes[] = {RenderMode::Mip, RenderMode::Minip, RenderMode::Average};
  std::vector<Param> p;
  size_t turn = 0;
  for (const char* scene : kScenes) {
    // Three modes a scene: the next scene starts on the other caster.
    for (RenderMode m : modes) p.push_back({scene, m, turn++ % 2 ? KernelChoice::Gpu : KernelChoice::Cpu});
  }
  // The GPU variant on images, manual and the sampler's filter, on a few scenes.
  turn = 0;
  for (const char* scene : {"rays_parallel_to_block_faces", "eye_inside_a_block", "one_voxel_thin_blocks",
                            "int16_full_range"}) {
    for (RenderMode m : modes)
      p.push_back({scene, m, KernelChoice::Gpu, StorageChoice::Image, turn++ % 2 ? Filter::Hardware : Filter::Manual});
  }
  return p;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ProjectionScenes, testing::ValuesIn(params()),
                         [](const testing::TestParamInfo<Param>& p) {
                           return std::string(p.param.scene) + "_" + projectionName(p.param.mode) +
                                  (p.param.storage == StorageChoice::Image
                                       ? (p.param.filter == Filter::Manual ? "_image_manual" : "_image_hardware")
                                   : p.param.kernel == KernelChoice::Cpu ? "_buffer_cpu"
                                                                         : "_buffer_gpu");
                         });

/// A grey ramp, opaque everywhere: a pixel with a sample is (v/255, v/255,
/// v/255, 1) for the value v its ray projects, a pixel without one is 0.
RenderSettings rampSettings(int w, int h) {
  RenderSettings s = test::baseSettings(w, h);
  s.tf.points = {{0, 0, 0, 0, 1}, {255, 1, 1, 1, 1}};
  s.block_cost_s = 1e-4;
  return s;
}

/// The analytic image of a projection of one voxel at `p` of value `peak`
/// in a volume of `background` everywhere else: the trilinear interpolant
/// is background + (peak - background) * tent(x - p) with tent the product
/// of max(0, 1 - |d|) per axis; each pixel is its extreme (mip: max, minip:
/// min) over the ray's sample positions (CONVENTIONS.md's lattice, in
/// double), the value through the ramp.
ImageRGBA analyticVoxel(const VolumeInfo& v, const RenderSettings& s, const glm::dvec3& p, double peak,
                        double background) {
  const ClvrCamera cam = toDevice(resolveCamera(s.camera, v, s.width, s.height), v);
  const float step = float(s.stepFor(v.spacing));
  const float lo[3] = {0, 0, 0};
  const float hi[3] = {float(v.dims[0] - 1), float(v.dims[1] - 1), float(v.dims[2] - 1)};
  const int closed[3] = {1, 1, 1};
  ImageRGBA img(s.width, s.height);
  for (int py = 0; py < s.height; ++py)
    for (int px = 0; px < s.width; ++px) {
      float o[3], d[3];
      clvr_pixel_ray(&cam, px, py, o, d);
      int n0, n1;
      bool any = false;
      double best = background;
      if (clvr_sample_range(o, d, lo, hi, step, 0x7fffff00, &n0, &n1))
        for (int n = n0; n <= n1; ++n) {
          float x[3];
          clvr_sample_position(o, d, n, step, x);
          if (!clvr_owns(x, lo, hi, closed)) continue;
          any = true;
          double tent = 1.0;
          for (int a = 0; a < 3; ++a) tent *= std::max(0.0, 1.0 - std::abs(double(x[a]) - p[a]));
          const double value = background + (peak - background) * tent;
          best = peak > background ? std::max(best, value) : std::min(best, value);
        }
      float* out = img.at(px, py);
      const float g = any ? float(best / 255.0) : 0.0f;
      out[0] = out[1] = out[2] = g;
      out[3] = any ? 1.0f : 0.0f;
    }
  return img;
}

struct VoxelCase {
  RenderMode mode;
  double peak, background;
};

class ProjectionAnalytic : public testing::TestWithParam<VoxelCase> {};

TEST_P(ProjectionAnalytic, OneVoxelProjectsItsTrilinearTent) {
  // 13x5x4 samples: box extents (12, 4, 3), bounding radius 6.5, so an
  // orthographic view along +z starts its rays on z = 1.5 - 6.5 = -5 and
  // the centre pixel's ray (13 x 5 pixels over half height 2.5: pixel
  // centres on integer x and y) takes a sample exactly at z = 2 (n = 14 at
  // step 0.5): there the projection is the voxel's own value.
  const VoxelCase c = GetParam();
  const glm::dvec3 p{6, 2, 2};
  const auto src = test::indexVolume({13, 5, 4}, DType::U8, 2, [&](int64_t i, int64_t j, int64_t l) {
    return i == 6 && j == 2 && l == 2 ? c.peak : c.background;
  });
  RenderSettings s = rampSettings(13, 5);
  s.mode = c.mode;
  s.camera = test::lookAt({6, 2, -20}, {6, 2, 1.5}, {0, 1, 0}, 30, 2.5);
  s.partition = "uniform:4";  // 8 blocks of up to 4^3, the last on x and y one voxel thick
  const ImageRGBA expect = analyticVoxel(src->info(), s, p, c.peak, c.background);
  RenderStats stats;
  const ImageRGBA img = renderOpenCL(*src, test::testDevice(), s, &stats);
  const ImageRGBA ref = renderReference(*src, s);
  const float d_cl = maxAbsDifference(img, expect), d_ref = maxAbsDifference(ref, expect);
  std::printf("  %s of one voxel %g in %g: %d blocks, max |diff| against the analytic image: opencl %.3g, "
              "reference %.3g; centre pixel %.6f (voxel %.6f)\n",
              projectionName(c.mode), c.peak, c.background, stats.blocks_total, d_cl, d_ref, img.at(6, 2)[0] * 255.0,
              c.peak);
  EXPECT_GE(stats.blocks_total, 8);
  EXPECT_LE(d_cl, 1e-5);
  EXPECT_LE(d_ref, 1e-5);
  EXPECT_FLOAT_EQ(img.at(6, 2)[0] * 255.0f, float(c.peak));
  EXPECT_EQ(img.at(6, 2)[3], 1.0f);
  // Any view: a perspective orbit from outside and an eye inside the volume.
  for (const CameraSpec& cam : {test::lookAt({-10, -8, 9}, {6, 2, 1.5}, {0, 0, 1}, 40),
                                test::lookAt({3, 1.5, 1.2}, {9, 3, 2.5}, {0, 0, 1}, 90)}) {
    s.camera = cam;
    s.width = s.height = 32;
    const ImageRGBA e = analyticVoxel(src->info(), s, p, c.peak, c.background);
    const float d = maxAbsDifference(renderOpenCL(*src, test::testDevice(), s), e);
    std::printf("  %s, perspective view: max |diff| against the analytic image %.3g, mean alpha %.3f\n",
                projectionName(c.mode), d, test::meanAlpha(e));
    EXPECT_LE(d, 1e-5);
    EXPECT_GT(test::meanAlpha(e), 0.2);
    float seen = 0.0f;  // the voxel shows: some ray passes near its sample point
    for (int i = 0; i < s.width * s.height; ++i)
      seen = std::max(seen, std::abs(e.rgba[size_t(i) * 4] * 255.0f - float(c.background)));
    EXPECT_GT(seen, 0.3 * std::abs(c.peak - c.background));
  }
}

INSTANTIATE_TEST_SUITE_P(Voxel, ProjectionAnalytic,
                         testing::Values(VoxelCase{RenderMode::Mip, 200, 0}, VoxelCase{RenderMode::Minip, 30, 180}),
                         [](const testing::TestParamInfo<VoxelCase>& p) { return projectionName(p.param.mode); });

TEST(ProjectionAnalytic, AverageOfAConstantVolumeIsItsValue) {
  // Every sample is 150, so the mean is 150 exactly (a sum of integers below
  // 2^24 divided by its count) whatever the blocks: pixels are TF(150) where
  // a ray has a sample and 0 where it has none.
  const auto src = test::indexVolume({24, 20, 18}, DType::U8, 4, [](int64_t, int64_t, int64_t) { return 150.0; });
  RenderSettings s = rampSettings(48, 40);
  s.mode = RenderMode::Average;
  s.camera.azimuth = 40, s.camera.elevation = 25, s.camera.distance = 3.0;
  s.device_mem = test::budgetForBlocks(*src, s, test::brickBytes(*src));
  RenderStats stats;
  const ImageRGBA img = renderOpenCL(*src, test::testDevice(), s, &stats);
  const ImageRGBA ref = renderReference(*src, s);
  int hit = 0, miss = 0;
  for (int py = 0; py < s.height; ++py)
    for (int px = 0; px < s.width; ++px) {
      const float* a = img.at(px, py);
      const float* r = ref.at(px, py);
      ASSERT_EQ(a[3], r[3]) << px << "," << py;
      if (a[3] == 1.0f) {
        ++hit;
        EXPECT_FLOAT_EQ(a[0] * 255.0f, 150.0f) << px << "," << py;
      } else {
        ++miss;
        EXPECT_EQ(a[0], 0.0f);
        EXPECT_EQ(a[3], 0.0f);
      }
    }
  std::printf("  average of 150: %d blocks, %d pixels with samples, %d without, max |diff| to reference %.3g\n",
              stats.blocks_total, hit, miss, maxAbsDifference(img, ref));
  EXPECT_GE(stats.blocks_total, 8);
  EXPECT_GT(hit, 100);
  EXPECT_GT(miss, 100);
}

/// A sparse scene: three bright blobs in one corner of a 64^3 volume of
/// zeros, or (`dark`) dark blobs in 255.
std::unique_ptr<MemorySource> sparseVolume(bool dark) {
  return test::indexVolume({64, 64, 64}, DType::U8, 8, [dark](int64_t i, int64_t j, int64_t l) {
    const double c[3][3] = {{12, 14, 10}, {20, 9, 16}, {10, 22, 12}};
    double f = 0.0;
    for (const auto& p : c) {
      const double r2 = (double(i) - p[0]) * (double(i) - p[0]) + (double(j) - p[1]) * (double(j) - p[1]) +
                        (double(l) - p[2]) * (double(l) - p[2]);
      f = std::max(f, 250.0 * std::exp(-r2 / 20.0));
    }
    f = f < 10.0 ? 0.0 : f;
    return dark ? 255.0 - f : f;
  });
}

class ProjectionCulling : public testing::TestWithParam<RenderMode> {};

TEST_P(ProjectionCulling, UploadsFewerBytesAndKeepsTheImage) {
  const auto src = sparseVolume(GetParam() == RenderMode::Minip);
  RenderSettings s = test::baseSettings(64, 64);
  s.mode = GetParam();
  s.tf = loadTransferFunction("fire", 0, 255);
  if (s.mode == RenderMode::Minip) s.tf.points = {{0, 1, 1, 0.8, 0.9}, {128, 1, 0.5, 0, 0.4}, {255, 0, 0, 0, 0}};
  s.camera.azimuth = 30, s.camera.elevation = 20, s.camera.distance = 2.0;
  s.block_cost_s = 1e-4;
  s.device_mem = test::budgetForBlocks(*src, s, 3 * 20 * 20 * 20);
  const auto [on_img, off_img, on_st, off_st] = test::renderCulledAndNot(*src, s);
  const ImageRGBA ref = renderReference(*src, s);
  const std::string why = GetParam() == RenderMode::Mip ? "mip_below" : "minip_above";
  const int value_culled = on_st.blocks_culled.count(why) ? on_st.blocks_culled.at(why) : 0;
  std::printf("  %s: %d blocks; culled %s %d; bytes uploaded %llu culled, %llu with --no-cull (%.2fx); samples %llu / "
              "%llu; max |diff| culled vs not %.3g, vs reference %.3g\n",
              projectionName(s.mode), on_st.blocks_total, why.c_str(), value_culled,
              (unsigned long long)on_st.bytes_uploaded, (unsigned long long)off_st.bytes_uploaded,
              double(off_st.bytes_uploaded) / double(std::max<uint64_t>(on_st.bytes_uploaded, 1)),
              (unsigned long long)on_st.samples, (unsigned long long)off_st.samples,
              maxAbsDifference(on_img, off_img), maxAbsDifference(on_img, ref));
  EXPECT_GE(on_st.blocks_total, 8);
  EXPECT_GT(value_culled, 0);
  // Culled blocks never reach the device. Those culled here hold only the
  // background, whose constant bricks are filled, not read, so they would
  // have cost no reads either: reads may not grow.
  EXPECT_LT(on_st.bytes_uploaded, off_st.bytes_uploaded);
  EXPECT_LE(on_st.bytes_read, off_st.bytes_read);
  // Max and min do not depend on the order the blocks merge in: culling
  // changes the order and leaves out blocks, and the image stays the same.
  EXPECT_EQ(maxAbsDifference(on_img, off_img), 0.0f);
  EXPECT_LE(maxAbsDifference(on_img, ref), 1e-5f);
  EXPECT_GT(test::meanAlpha(ref), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Modes, ProjectionCulling, testing::Values(RenderMode::Mip, RenderMode::Minip),
                         [](const testing::TestParamInfo<RenderMode>& p) { return projectionName(p.param); });

TEST(ProjectionCullingNaN, BlocksOfOnlyNaNAreNotRead) {
  // Float data, NaN wherever x < 24: the blocks there take no sample (every
  // base voxel is NaN), so no mode reads them, and the image is unchanged.
  const auto src = test::indexVolume({48, 32, 32}, DType::F32, 8, [](int64_t i, int64_t j, int64_t k) {
    return i < 24 ? std::numeric_limits<double>::quiet_NaN() : double((i * 7 + j * 3 + k * 5) % 50);
  });
  for (const RenderMode m : {RenderMode::Mip, RenderMode::Minip, RenderMode::Average}) {
    RenderSettings s = test::baseSettings(48, 48, 0, 50);
    s.tf.points = {{0, 0.1, 0.2, 0.8, 0.3}, {25, 1, 0.6, 0.1, 0.7}, {50, 1, 1, 1, 1}};
    s.mode = m;
    s.block_cost_s = 1e-4;
    s.device_mem = test::budgetForBlocks(*src, s, 4 * 12 * 12 * 12 * 4);
    const auto [on_img, off_img, on_st, off_st] = test::renderCulledAndNot(*src, s);
    const float diff = maxAbsDifference(on_img, renderReference(*src, s));
    const int nan = on_st.blocks_culled.count("nan") ? on_st.blocks_culled.at("nan") : 0;
    std::printf("  %-7s %d blocks, %d culled as all NaN; bytes read %llu, %llu with --no-cull; max |diff| to the "
                "reference %.3g\n",
                projectionName(m), on_st.blocks_total, nan, (unsigned long long)on_st.bytes_read,
                (unsigned long long)off_st.bytes_read, diff);
    EXPECT_GE(on_st.blocks_total, 8);
    EXPECT_GT(nan, 0);
    EXPECT_LT(on_st.bytes_read, off_st.bytes_read);
    EXPECT_LE(diff, 1e-5f);
    EXPECT_GT(test::meanAlpha(on_img), 0.05);
  }
}

struct CellCase {
  RenderMode mode;
  KernelChoice kernel;
  StorageChoice storage;
};

class ProjectionCellSkipping : public testing::TestWithParam<CellCase> {};

TEST_P(ProjectionCellSkipping, OneBlockSkipsTheCellsItsRaysHaveSettled) {
  // One block: a shell two voxels thick round an interior of 0-99, at 200
  // (mip) on the three faces the camera sees and 150 on the others, and one
  // voxel of 255 in the far corner, so the block's bound is 255 and only the
  // rays through that voxel stop at it. Every other ray holds 200 once
  // through the front shell, which no cell behind it can pass (interior
  // cells reach 99, the back shell's 150): it skips them all. Minip mirrors
  // it (shells 55 and 105, interior 156-255, one voxel of 0).
  const bool mip = GetParam().mode == RenderMode::Mip;
  const auto src = test::indexVolume({64, 64, 64}, DType::U8, 32, [mip](int64_t i, int64_t j, int64_t k) {
    const bool front = i < 2 || j < 2 || k > 61, back = i > 61 || j > 61 || k < 2;
    const double v = i == 62 && j == 62 && k == 1 ? 255.0
                     : front                      ? 200.0
                     : back                       ? 150.0
                                                  : double((i * 7 + j * 13 + k * 29) % 100);
    return mip ? v : 255.0 - v;
  });
  RenderSettings s = test::baseSettings(48, 48);
  s.mode = GetParam().mode;
  s.kernel = GetParam().kernel;
  s.storage = GetParam().storage;
  s.filter = Filter::Manual;
  s.tf.points = {{0, 0.1, 0.2, 0.8, 0.3}, {128, 1, 0.6, 0.1, 0.7}, {255, 1, 1, 1, 1}};
  s.camera.azimuth = 200, s.camera.elevation = 35;
  s.block_cost_s = 1e-4;  // blocks alone: the whole volume is one block
  const auto [on_img, off_img, on_st, off_st] = test::renderCulledAndNot(*src, s);
  const ImageRGBA ref = renderReference(*src, s);
  std::printf("  %s %s: %d block(s); samples %llu against %llu with --no-cull (%.1fx fewer); max |diff| to --no-cull "
              "%.3g, to the reference %.3g\n",
              projectionName(s.mode), on_st.kernel.c_str(), on_st.blocks_rendered,
              (unsigned long long)on_st.samples, (unsigned long long)off_st.samples,
              double(off_st.samples) / double(std::max<uint64_t>(on_st.samples, 1)), maxAbsDifference(on_img, off_img),
              maxAbsDifference(on_img, ref));
  ASSERT_EQ(on_st.blocks_rendered, 1) << "one block, or block culling could explain the samples saved";
  // Only the front shell's cells are sampled: a ray crosses 8 cells of the
  // 64^3 interior, and takes samples in at most the one or two it enters by.
  EXPECT_LT(on_st.samples * 3, off_st.samples);
  EXPECT_EQ(maxAbsDifference(on_img, off_img), 0.0f);
  EXPECT_LE(maxAbsDifference(on_img, ref), 1e-5f);
  EXPECT_GT(test::meanAlpha(ref), 0.2);
}

INSTANTIATE_TEST_SUITE_P(Kernels, ProjectionCellSkipping,
                         testing::Values(CellCase{RenderMode::Mip, KernelChoice::Cpu, StorageChoice::Buffer},
                                         CellCase{RenderMode::Minip, KernelChoice::Cpu, StorageChoice::Buffer},
                                         CellCase{RenderMode::Mip, KernelChoice::Gpu, StorageChoice::Buffer},
                                         CellCase{RenderMode::Minip, KernelChoice::Gpu, StorageChoice::Buffer},
                                         // PoCL converts a CL_UNORM_INT8 texel as c * (1 / 255), which
                                         // fetched_bound takes for mip's bound: the shells' ties skip.
                                         CellCase{RenderMode::Mip, KernelChoice::Gpu, StorageChoice::Image}),
                         [](const testing::TestParamInfo<CellCase>& p) {
                           return std::string(projectionName(p.param.mode)) +
                                  (p.param.kernel == KernelChoice::Cpu           ? "_cpu"
                                   : p.param.storage == StorageChoice::Image ? "_gpu_image"
                                                                             : "_gpu_buffer");
                         });

TEST(ProjectionFrames, EachFrameOfATurntableEqualsAFreshRender) {
  // A Renderer keeps its slots, caches and frame buffers across frames: each
  // frame must start from the empty accumulator, and blocks resident from
  // the last frame (not value-tested) must still merge exactly.
  const auto src = sparseVolume(false);
  RenderSettings s = test::baseSettings(48, 48);
  s.mode = RenderMode::Mip;
  s.tf = loadTransferFunction("fire", 0, 255);
  s.block_cost_s = 1e-4;
  s.device_mem = test::budgetForBlocks(*src, s, 3 * 20 * 20 * 20);
  Renderer renderer({src.get()}, test::testDevice(), s);
  for (int k = 0; k < 3; ++k) {
    CameraSpec cam;
    cam.azimuth = 30 + 120 * k, cam.elevation = 20, cam.distance = 2.0;
    RenderStats st;
    const ImageRGBA frame = renderer.render(cam, &st);
    RenderSettings one = s;
    one.camera = cam;
    const float diff = maxAbsDifference(frame, renderOpenCL(*src, test::testDevice(), one));
    std::printf("  frame %d: %d blocks rendered, %llu bytes read; max |diff| to a fresh render %.3g\n", k,
                st.blocks_rendered, (unsigned long long)st.bytes_read, diff);
    EXPECT_EQ(diff, 0.0f);
    EXPECT_GT(test::meanAlpha(frame), 0.01);
  }
}

TEST(ProjectionSettings, RefusePreintegrationAndShading) {
  const auto src = test::fieldVolume("smooth", 16, DType::U8, 8);
  RenderSettings s = test::baseSettings(8, 8);
  s.mode = RenderMode::Mip;
  s.classify = Classify::Preintegrated;
  EXPECT_THROW(renderOpenCL(*src, test::testDevice(), s), InputError);
  EXPECT_THROW(renderReference(*src, s), InputError);
  s.classify = Classify::Post;
  s.shading = true;
  EXPECT_THROW(renderOpenCL(*src, test::testDevice(), s), InputError);
}

}  // namespace
}  // namespace clvr
