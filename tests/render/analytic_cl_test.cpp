// The OpenCL path on an analytic scene: a constant-density box cut into 27
// blocks matches Beer-Lambert in closed form with exactly the discrete
// renderer's predicted first-order error.
#include <gtest/gtest.h>

#include <cmath>

#include "render/check/reference_renderer.h"
#include "support/scenes.h"
#include "support/test_device.h"

namespace clvr {
namespace {

TEST(AnalyticOpenCL, ConstantBoxOverManyBlocksMatchesBeerLambert) {
  // 9x17x17 (extents 8, 16, 16; bounding radius 12) in 4-sample bricks (the smallest budget gives 27 blocks),
  // seen along +x by 16x16 orthographic rays that all cross L = 8.
  auto src = test::indexVolume({9, 17, 17}, DType::U8, 4, [](int64_t, int64_t, int64_t) { return 100.0; });
  RenderSettings s;
  s.block_cost_s = 1e-4;  // a fixed cost model: partitions independent of machine load
  s.width = s.height = 16;
  s.camera.eye = glm::dvec3(-100, 8, 8);
  s.camera.center = glm::dvec3(4, 8, 8);
  s.camera.up = glm::dvec3(0, 0, 1);
  s.camera.ortho_half_height = 8.0;
  const double a = 0.3, L = 8.0, sigma = -std::log(1.0 - a);
  s.tf.points = {{0, 1, 1, 1, a}, {255, 1, 1, 1, a}};
  uint64_t brick = 0;
  for (int64_t i = 0; i < src->brickCount(); ++i) brick = std::max(brick, src->brick(i).bytes);
  for (const KernelChoice kernel : {KernelChoice::Cpu, KernelChoice::Gpu})
    for (const Classify method : {Classify::Post, Classify::Preintegrated}) {
      for (const double step : {0.5, 0.125}) {
        s.step = step;
        s.classify = method;
        s.kernel = kernel;
        s.device_mem = test::budgetForBlocks(*src, s, brick);
        RenderStats stats;
        const ImageRGBA img = renderOpenCL(*src, test::testDevice(), s, &stats);
        const double exact = 1.0 - std::exp(-sigma * L);
        const double predicted = std::exp(-sigma * L) * (1.0 - std::exp(-sigma * step));  // one extra step
        double worst = 0.0;
        for (size_t i = 0; i < img.rgba.size(); ++i)
          worst = std::max(worst, std::fabs(img.rgba[i] - exact - predicted));
        std::printf("  %s %-13s step %-6g %2d blocks: |error - predicted error %.4g| <= %.3g\n", stats.kernel.c_str(),
                    method == Classify::Post ? "post" : "preintegrated", step, stats.blocks_total, predicted, worst);
        EXPECT_GE(stats.blocks_total, 20);
        EXPECT_LE(worst, 2e-5);
      }
    }
}

}  // namespace
}  // namespace clvr
