// Out-of-core equals in-core: the OpenCL path over many blocks of different
// sizes against the C++ reference, for every camera case where block
// renderers break, in both block representations.
#include <gtest/gtest.h>

#include <set>

#include "render/check/reference_renderer.h"
#include "support/scenes.h"
#include "support/test_device.h"
#include "util/error.h"

namespace clvr {
namespace {
// Its own namespace: the unity build (CLVR_UNITY) compiles this file with
// others that name their helpers alike.
namespace out_of_core_test {

constexpr int64_t kN = 128;

struct View {
  const char* name;
  CameraSpec camera;
  bool inside = false;  // the eye is inside the volume
};

using test::lookAt;

std::vector<View> views() {
  const double c = 0.5 * (kN - 1), r = c * std::sqrt(3.0);
  return {
      {"oblique_perspective", test::orbit(30, 20)},
      {"axis_perspective_x", lookAt({c + 3 * r, c, c}, {c, c, c}, {0, 0, 1})},
      {"axis_perspective_z", lookAt({c, c, c - 3 * r}, {c, c, c}, {0, 1, 0})},
      {"oblique_ortho", test::orbit(-60, 35, 3.0, r)},
      {"axis_ortho_y", lookAt({c, c - 3 * r, c}, {c, c, c}, {0, 0, 1}, 30, r)},
      // Bricks are 48 samples, so x = 48 lies on a block boundary plane.
      {"eye_inside_on_split_plane", lookAt({48, 60, 70}, {100, 90, 20}, {0, 0, 1}, 70), true},
      {"eye_inside_a_block", lookAt({20, 30, 100}, {90, 80, 40}, {0, 0, 1}, 80), true},
  };
}

struct Case {
  std::string field;
  StorageChoice storage;
  Filter filter;
  KernelChoice kernel = KernelChoice::Gpu;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.field << "/" << int(c.storage) << "/" << int(c.filter); }

std::string caseName(const testing::TestParamInfo<Case>& info) {
  std::string f = info.param.field == "marschner-lobb" ? "MarschnerLobb" : "Smooth";
  const char* s = info.param.storage == StorageChoice::Buffer
                      ? (info.param.kernel == KernelChoice::Cpu ? "BufferCpuKernel" : "BufferGpuKernel")
                  : info.param.filter == Filter::Hardware ? "ImageHardwareFilter"
                                                          : "ImageManualFilter";
  return f + s;
}

class OutOfCore : public testing::TestWithParam<Case> {};

TEST_P(OutOfCore, MatchesReferenceForEveryView) {
  const Case& k = GetParam();
  auto src = test::fieldVolume(k.field, kN, DType::U8, 48);
  RenderSettings s = test::baseSettings(160, 120);
  s.storage = k.storage;
  s.filter = k.filter;
  s.kernel = k.kernel;
  s.device_mem = test::budgetForBlocks(*src, s, 200000);

  // The budget must force a real partition: at least 8 blocks of 2+ sizes.
  const RenderPlan plan = planRender(*src, test::testDevice(), s, buildTfTable(s.tf, s.stepFor(src->info().spacing)));
  std::set<std::array<int64_t, 3>> sizes;
  for (const BspLeaf& l : plan.tree.leaves) sizes.insert({l.data.extent(0), l.data.extent(1), l.data.extent(2)});
  ASSERT_GE(plan.tree.leaves.size(), 8u);
  ASSERT_GE(sizes.size(), 2u);

  const std::vector<float> volume = readWholeVolume(*src, 1 << 30);
  for (const View& view : views()) {
    s.camera = view.camera;
    const ImageRGBA ref = renderReference(volume, src->info(), s);
    RenderStats stats;
    const float diff = test::renderAndCompare(*src, s, &stats, &ref);
    std::printf("  %-28s blocks %2d rendered %2d (%zu sizes)  max |diff| = %.3g (%.3f/255)  mean alpha %.3f\n",
                view.name, stats.blocks_total, stats.blocks_rendered, sizes.size(), diff, diff * 255,
                test::meanAlpha(ref));
    EXPECT_LE(diff, test::kOneLevel) << view.name;
    EXPECT_GT(test::meanAlpha(ref), view.inside ? 0.01 : 0.05) << view.name << ": the image is nearly empty";
    EXPECT_LE(stats.device_mem_peak, s.device_mem) << view.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, OutOfCore,
                         testing::Values(Case{"smooth", StorageChoice::Buffer, Filter::Manual, KernelChoice::Cpu},
                                         Case{"smooth", StorageChoice::Buffer, Filter::Manual},
                                         Case{"smooth", StorageChoice::Image, Filter::Hardware},
                                         Case{"smooth", StorageChoice::Image, Filter::Manual},
                                         Case{"marschner-lobb", StorageChoice::Buffer, Filter::Manual,
                                              KernelChoice::Cpu},
                                         Case{"marschner-lobb", StorageChoice::Buffer, Filter::Manual},
                                         Case{"marschner-lobb", StorageChoice::Image, Filter::Hardware},
                                         Case{"marschner-lobb", StorageChoice::Image, Filter::Manual}),
                         caseName);

TEST(OutOfCoreBudgets, OneBlockEightBlocksAndSmallestBlocksAgree) {
  auto src = test::fieldVolume("marschner-lobb", 96, DType::U8, 24);
  RenderSettings s = test::baseSettings(128, 128);
  s.camera = test::orbit(40, 25);
  const ImageRGBA ref = renderReference(*src, s);

  const uint64_t smallest_budget = minimumDeviceMemory(*src, s) - fixedDeviceBytes(*src, s);
  struct Budget {
    const char* name;
    uint64_t block_bytes;
    int64_t expected_blocks;
  };
  const Budget budgets[] = {{"one block", 4u << 20, 1},
                            {"eight blocks", 52 * 52 * 52 + 512, 8},
                            {"smallest blocks", smallest_budget, src->brickCount()}};
  std::vector<ImageRGBA> images;
  for (const Budget& b : budgets)
    for (const KernelChoice k : {KernelChoice::Cpu, KernelChoice::Gpu}) {
      s.device_mem = test::budgetForBlocks(*src, s, b.block_bytes);
      s.kernel = k;
      RenderStats stats;
      images.push_back(renderOpenCL(*src, test::testDevice(), s, &stats));
      const float diff = maxAbsDifference(images.back(), ref);
      std::printf("  %-16s %s %3d blocks  device peak %8llu of %8llu bytes  max |diff| vs reference %.3g\n", b.name,
                  stats.kernel.c_str(), stats.blocks_total, (unsigned long long)stats.device_mem_peak,
                  (unsigned long long)s.device_mem, diff);
      EXPECT_LE(diff, test::kOneLevel) << b.name;
      EXPECT_LE(stats.device_mem_peak, s.device_mem) << b.name;
      EXPECT_EQ(stats.blocks_total, b.expected_blocks) << b.name;
    }
  for (size_t i = 1; i < images.size(); ++i) EXPECT_LE(maxAbsDifference(images[0], images[i]), test::kOneLevel) << i;
  EXPECT_GT(test::meanAlpha(ref), 0.05);
}

TEST(OutOfCoreBudgets, BudgetBelowTheSmallestBlockIsAClearError) {
  auto src = test::fieldVolume("smooth", 64, DType::U8, 32);
  RenderSettings s = test::baseSettings(64, 64);
  s.device_mem = test::budgetForBlocks(*src, s, 1000);
  try {
    renderOpenCL(*src, test::testDevice(), s);
    FAIL() << "expected a BudgetError";
  } catch (const BudgetError& e) {
    EXPECT_NE(std::string(e.what()).find("too small"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("use at least"), std::string::npos) << e.what();
  }
}

TEST(OutOfCoreDtypes, SixteenBitAndFloatDataMatchTheReference) {
  for (DType t : {DType::U16, DType::I16, DType::F32}) {
    auto src = test::fieldVolume("smooth", 64, t, 20);
    const double lo = t == DType::I16 ? -32768 : 0, hi = t == DType::U16 ? 65535 : t == DType::I16 ? 32767 : 1;
    RenderSettings s = test::baseSettings(96, 80, lo, hi);
    s.camera = test::orbit(120, -30);
    s.device_mem = test::budgetForBlocks(*src, s, 24 * 24 * 24 * uint64_t(dtypeBytes(t)) * 3);
    for (StorageChoice st : {StorageChoice::Buffer, StorageChoice::Image})
      for (const KernelChoice k : {KernelChoice::Cpu, KernelChoice::Gpu}) {
        if (st == StorageChoice::Image && k == KernelChoice::Cpu) continue;  // the CPU variant reads buffers
        s.storage = st;
        s.kernel = k;
        RenderStats stats;
        const float diff = test::renderAndCompare(*src, s, &stats);
        std::printf("  %-8s %-6s %s %2d blocks  max |diff| = %.3g\n", dtypeName(t),
                    st == StorageChoice::Buffer ? "buffer" : "image", stats.kernel.c_str(), stats.blocks_total, diff);
        EXPECT_LE(diff, test::kOneLevel) << dtypeName(t);
        EXPECT_GE(stats.blocks_total, 4);
      }
  }
}

}  // namespace out_of_core_test
}  // namespace
}  // namespace clvr
