// The CPU and GPU ray casters take the same samples and give the same images:
// each scene is rendered over many blocks (buffers) by both, and the images,
// the sample counts and the reference are compared.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "render/check/reference_renderer.h"
#include "support/scenes.h"
#include "support/test_device.h"

namespace clvr {
namespace {

struct VariantScene {
  const char* name;
  std::function<void(std::unique_ptr<MemorySource>&, RenderSettings&)> build;
};

std::vector<VariantScene> scenes() {
  return {
      {"culled_macro_cells",
       [](auto& src, RenderSettings& s) {
         // A sparse field: most macro-cells are empty under the window.
         src = test::indexVolume({80, 72, 64}, DType::U8, 16, [](int64_t x, int64_t y, int64_t z) {
           const double d = std::hypot(std::hypot(x - 30.0, y - 40.0), z - 20.0);
           return d < 18 ? 255.0 * (1.0 - d / 18) : 0.0;
         });
         s.tf.points = {{0, 0, 0, 0, 0}, {60, 0, 0, 0, 0}, {200, 1, 0.5, 0.2, 0.4}, {255, 1, 1, 1, 0.8}};
       }},
      {"not_culled",
       [](auto& src, RenderSettings& s) {
         src = test::fieldVolume("marschner-lobb", 64, DType::U8, 16);
         s.cull = false;
       }},
      {"ert_0_9",
       [](auto& src, RenderSettings& s) {
         src = test::fieldVolume("smooth", 64, DType::U8, 16);
         s.ert = 0.9f;
         s.tf.unit_distance = 0.25;
       }},
      {"preintegrated",
       [](auto& src, RenderSettings& s) {
         src = test::fieldVolume("marschner-lobb", 64, DType::U8, 16);
         s.classify = Classify::Preintegrated;
       }},
      {"preintegrated_long_step",
       [](auto& src, RenderSettings& s) {
         src = test::fieldVolume("smooth", 64, DType::U16, 16);
         s.classify = Classify::Preintegrated;
         s.step = 2.5;
         s.tf = loadTransferFunction("fire", 0, 65535);
       }},
      {"float_nan_inf",
       [](auto& src, RenderSettings& s) {
         src = test::indexVolume({48, 40, 44}, DType::F32, 16, [](int64_t x, int64_t y, int64_t z) {
           if ((x * 7 + y * 3 + z) % 97 == 0) return std::numeric_limits<double>::quiet_NaN();
           if ((x + y * 5 + z * 11) % 89 == 0) return std::numeric_limits<double>::infinity();
           if ((x * 3 + y + z * 7) % 83 == 0) return -std::numeric_limits<double>::infinity();
           return 0.5 + 0.4 * std::sin(0.2 * x) * std::cos(0.15 * y + 0.1 * z);
         });
         s.tf = loadTransferFunction("fire", 0, 1);
       }},
      {"int16_eye_inside",
       [](auto& src, RenderSettings& s) {
         src = test::fieldVolume("smooth", 64, DType::I16, 16);
         s.tf = loadTransferFunction("bone", -32768, 32767);
         s.camera = test::lookAt({20, 28, 33}, {60, 50, 10}, {0, 0, 1}, 80);
       }},
      {"ortho_rays_in_block_faces",
       [](auto& src, RenderSettings& s) {
         // 65 pixels over half height 32.5: rays at integer x, y along z,
         // inside the block faces at multiples of 16.
         src = test::fieldVolume("marschner-lobb", 65, DType::U8, 16);
         s.width = s.height = 65;
         s.camera = test::lookAt({32, 32, -200}, {32, 32, 32}, {0, 1, 0}, 30, 32.5);
       }},
      {"odd_image_size",
       [](auto& src, RenderSettings& s) {
         src = test::fieldVolume("smooth", 64, DType::U8, 16);
         s.width = 37;
         s.height = 23;  // footprints that end inside a 4x4 packet
         s.camera = test::orbit(-70, 40, 2.0);
       }},
  };
}

class KernelVariants : public testing::TestWithParam<int> {};

TEST_P(KernelVariants, SameSamplesAndSameImage) {
  const VariantScene scene = scenes()[size_t(GetParam())];
  std::unique_ptr<MemorySource> src;
  RenderSettings s = test::baseSettings(56, 48);
  s.camera = test::orbit(35, 25);
  scene.build(src, s);
  s.storage = StorageChoice::Buffer;
  s.device_mem = test::budgetForBlocks(*src, s, 30 * 30 * 30 * uint64_t(dtypeBytes(src->info().dtype)));
  RenderStats cpu_stats, gpu_stats;
  s.kernel = KernelChoice::Cpu;
  const ImageRGBA cpu = renderOpenCL(*src, test::testDevice(), s, &cpu_stats);
  s.kernel = KernelChoice::Gpu;
  const ImageRGBA gpu = renderOpenCL(*src, test::testDevice(), s, &gpu_stats);
  const ImageRGBA ref = renderReference(*src, s);
  const float diff = maxAbsDifference(cpu, gpu), diff_ref = maxAbsDifference(cpu, ref);
  std::printf("  %-26s %3d blocks  samples cpu %8llu gpu %8llu  max |cpu - gpu| %.3g  |cpu - reference| %.3g\n",
              scene.name, cpu_stats.blocks_rendered, (unsigned long long)cpu_stats.samples,
              (unsigned long long)gpu_stats.samples, diff, diff_ref);
  EXPECT_EQ(cpu_stats.kernel, "cpu");
  EXPECT_EQ(gpu_stats.kernel, "gpu");
  EXPECT_GE(cpu_stats.blocks_rendered, 4) << "the scene must cut several blocks";
  EXPECT_EQ(cpu_stats.samples, gpu_stats.samples);
  EXPECT_GT(cpu_stats.samples, 0u);
  EXPECT_LE(diff, 1e-6f);
  EXPECT_LE(diff_ref, 1e-4f);
  EXPECT_GT(test::meanAlpha(ref), 0.01) << "the image is nearly empty";
}

INSTANTIATE_TEST_SUITE_P(Scenes, KernelVariants, testing::Range(0, int(scenes().size())),
                         [](const testing::TestParamInfo<int>& p) {
                           return std::string(scenes()[size_t(p.param)].name);
                         });

}  // namespace
}  // namespace clvr
