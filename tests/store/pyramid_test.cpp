// Pyramid levels hold the tent-filtered half-resolution volume, are built by
// convert in bounded memory, and are discovered when a store is opened.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/memory_region_reader.h"
#include "store/pyramid.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

namespace clvr {
namespace {

TEST(Pyramid, LevelGridsHalveAndKeepTheBox) {
  VolumeInfo v;
  v.dims = {129, 64, 1};
  v.spacing = {1.0, 0.5, 2.0};
  const VolumeInfo l1 = levelInfo(v, 1), l3 = levelInfo(v, 3);
  EXPECT_EQ(l1.dims, (Index3{65, 32, 1}));
  EXPECT_EQ(l3.dims, (Index3{17, 8, 1}));
  EXPECT_DOUBLE_EQ(l1.boxHi().x, v.boxHi().x);  // (dims-1) even: same box
  EXPECT_DOUBLE_EQ(l3.spacing.y, 4.0);
  EXPECT_EQ(autoLevels(v, 32), 3);  // 129 -> 65 -> 33 -> 17: the first level within one 32-brick is 3
}

TEST(Pyramid, LevelOneIsTheTentFilteredVolume) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(37, 22, 19, DType::U16);
  const auto data = test::randomVolume(v, 5);
  convertToStore(MemoryRegionReader(data, v), dir.file("s"), ConvertOptions{8, 2, 1u << 20});
  EXPECT_EQ(buildPyramid(dir.file("s"), 0, ConvertOptions{8, 2, 1u << 20}), autoLevels(v, 8));
  const auto levels = openPyramid(dir.file("s"));
  ASSERT_EQ(int(levels.size()), autoLevels(v, 8) + 1);
  const VolumeInfo& l1 = levels[1]->info();
  EXPECT_EQ(l1.dims, (Index3{19, 11, 10}));
  const auto at = [&](int64_t x, int64_t y, int64_t z) {
    x = std::clamp<int64_t>(x, 0, 36), y = std::clamp<int64_t>(y, 0, 21), z = std::clamp<int64_t>(z, 0, 18);
    uint16_t s;
    std::memcpy(&s, &data[size_t(((z * 22 + y) * 37 + x) * 2)], 2);
    return double(s);
  };
  const double w[3] = {0.25, 0.5, 0.25};
  for (int64_t i = 0; i < levels[1]->brickCount(); ++i) {
    const BrickInfo& b = levels[1]->brick(i);
    std::vector<std::byte> got;
    levels[1]->readBrick(i, got);
    size_t k = 0;
    for (int64_t z = b.data.lo[2]; z < b.data.hi[2]; ++z)
      for (int64_t y = b.data.lo[1]; y < b.data.hi[1]; ++y)
        for (int64_t x = b.data.lo[0]; x < b.data.hi[0]; ++x, k += 2) {
          double sum = 0;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx)
                sum += w[dz + 1] * w[dy + 1] * w[dx + 1] * at(2 * x + dx, 2 * y + dy, 2 * z + dz);
          uint16_t s;
          std::memcpy(&s, &got[k], 2);
          ASSERT_EQ(s, uint16_t(std::lround(sum))) << x << "," << y << "," << z;
        }
  }
}

}  // namespace
}  // namespace clvr
