// The public C++ API on the device: a memory view renders as the same
// samples read from a raw file, a sequence equals its frames rendered one by
// one with progress per frame, and failures are clvr::Error with the CLI's
// message and kind.
#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>

#include "clvr/clvr.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

namespace clvr {
namespace {

float maxDiff(const Image& a, const Image& b) {
  EXPECT_EQ(a.rgba.size(), b.rgba.size());
  float d = 0;
  for (size_t i = 0; i < std::min(a.rgba.size(), b.rgba.size()); ++i) d = std::max(d, std::abs(a.rgba[i] - b.rgba[i]));
  return d;
}

TEST(Api, AViewRendersAsTheRawFileOfItsSamples) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(50, 40, 30, DType::U16);
  const std::vector<std::byte> data = test::randomVolume(v, 11);
  test::writeRawFile(dir.file("v.raw"), data, DType::U16);
  const Volume view = Volume::view(data.data(), SampleType::UInt16, {50, 40, 30}, {1, 1, 2});
  EXPECT_EQ(view.samples(), data.data());
  const Volume file = Volume::open(dir.file("v.raw"), {{"dims", "50,40,30"}, {"dtype", "uint16"}, {"spacing", "1,1,2"}});
  EXPECT_EQ(file.samples(), nullptr);
  EXPECT_EQ(file.description().dims, (std::array<int64_t, 3>{50, 40, 30}));
  const Options settings{{"size", "40x32"}, {"orbit", "20,30"}, {"tf", "fire"}, {"device-mem", "190K"}};
  Stats stats;
  const Image a = render(view, settings, &stats);
  const Image b = render(file, settings);
  EXPECT_GT(stats.blocks_total, 1);  // several blocks (the front ones may occlude the rest)
  EXPECT_GT(*std::max_element(a.rgba.begin(), a.rgba.end()), 0.1f);
  // Same bricks and kernels; the partition may differ, since every frame
  // refines the device's cost model, so the blocks' seams move by float
  // rounding at most.
  EXPECT_LE(maxDiff(a, b), 1e-5f);
}

TEST(Api, FramesEqualSingleRendersWithProgressPerFrame) {
  const Volume demo = Volume::demo();
  const std::vector<Options> frames{{{"size", "32x24"}, {"orbit", "0,20"}}, {{"size", "32x24"}, {"orbit", "90,20"}}};
  std::vector<Progress> seen;
  std::vector<Stats> stats;
  const std::vector<Image> images = renderFrames(demo, frames, &stats, [&](const Progress& p) { seen.push_back(p); });
  ASSERT_EQ(images.size(), 2u);
  ASSERT_EQ(stats.size(), 2u);
  // The frames of a sequence share the first frame's partition; a single
  // render plans its own for its view (the cost model depends on the view),
  // so the images agree to float rounding, not always to the bit.
  const float d0 = maxDiff(images[0], render(demo, frames[0])), d1 = maxDiff(images[1], render(demo, frames[1]));
  std::cout << "renderFrames against single renders: max |diff| " << d0 << ", " << d1 << "\n";
  EXPECT_LE(d0, 1e-6f);
  EXPECT_LE(d1, 1e-6f);
  EXPECT_GT(maxDiff(images[0], images[1]), 0.05f);  // two different views
  ASSERT_FALSE(seen.empty());
  for (const Progress& p : seen) EXPECT_EQ(p.frames, 2);
  EXPECT_EQ(seen.front().frame, 1);
  EXPECT_EQ(seen.back().frame, 2);
  EXPECT_EQ(seen.back().done, seen.back().total);
  // Progress counts the blocks left after frustum and empty-space culling.
  EXPECT_LE(seen.back().total, uint64_t(stats[1].blocks_total));
  EXPECT_GE(seen.back().total, uint64_t(stats[1].blocks_rendered));
}

TEST(Api, ErrorsCarryTheCliMessageAndKind) {
  try {
    render(Volume::demo(), {{"device-mem", "10K"}});
    FAIL() << "a 10K budget rendered";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::Budget);
    EXPECT_NE(std::string(e.what()).find("--device-mem"), std::string::npos) << e.what();
  }
  try {
    Volume::open("/nonexistent/volume.nrrd");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::Input);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/volume.nrrd"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace clvr
