// The image module (src/image/image_module_abi.h) is loaded only by what
// reads an image or writes one other than PNG (libpng writes those): without
// it, convert, info, verify and a render to PNG run, and a render to EXR
// fails before it starts, in one line, leaving nothing behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/run_clvr.h"
#include "support/scoped_env.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

TEST(ImageModule, CommandsThatReadOrWriteNoImageFileOfItsKindRunWithoutIt) {
  test::TempDir dir;
  const VolumeInfo info = test::makeInfo(24, 20, 16, DType::U8);
  test::writeRawFile(dir.file("v.raw"), test::randomVolume(info, 5), DType::U8);
  const std::string store = dir.file("v.clvr");
  const test::ScopedEnv none("CLVR_IMAGE_MODULE", dir.file("missing/libclvr_image.so").c_str());
  const test::CommandResult convert =
      test::runClvr({"convert", dir.file("v.raw"), store, "--dims", "24,20,16", "--dtype", "uint8"});
  ASSERT_EQ(convert.exit_code, 0) << convert.err;
  const test::CommandResult info_run = test::runClvr({"info", store});
  EXPECT_EQ(info_run.exit_code, 0) << info_run.err;
  const test::CommandResult verify = test::runClvr({"verify", store});
  EXPECT_EQ(verify.exit_code, 0) << verify.err;

  // PNG is written by libpng, without the module.
  const test::CommandResult png = test::runClvr({"render", store, "-o", dir.file("out.png"), "--quiet"});
  EXPECT_EQ(png.exit_code, 0) << png.err;
  EXPECT_TRUE(fs::exists(dir.file("out.png")));
  // EXR needs the module: the render fails before it starts.
  const test::CommandResult exr = test::runClvr({"render", store, "-o", dir.file("out.exr"), "--quiet"});
  EXPECT_NE(exr.exit_code, 0);
  EXPECT_NE(exr.err.find("cannot load clvr's image module"), std::string::npos) << exr.err;
  EXPECT_NE(exr.err.find("missing/libclvr_image.so"), std::string::npos) << exr.err;
  EXPECT_EQ(exr.err.find('\n'), exr.err.size() - 1) << "one line: " << exr.err;
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_NE(e.path().extension(), ".exr") << "left behind: " << e.path();
}

TEST(ImageModule, IsFoundBesideTheBuildTreesCli) {
  test::TempDir dir;
  const test::ScopedEnv unset("CLVR_IMAGE_MODULE", nullptr);
  const test::CommandResult r =
      test::runClvr({"render", "--demo", "--size", "48x32", "-o", dir.file("demo.png"), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(dir.file("demo.png")), 100u);
}

}  // namespace
}  // namespace clvr
