// The image module (src/image/image_module_abi.h) is loaded only by what
// reads or writes an image: without it, commands that touch no image run,
// and a render that would write one fails before it starts, in one line,
// leaving nothing behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/run_clvr.h"
#include "support/scoped_env.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

TEST(ImageModule, CommandsThatTouchNoImageRunWithoutItAndARenderFailsBeforeItStarts) {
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

  const test::CommandResult render = test::runClvr({"render", store, "-o", dir.file("out.png"), "--quiet"});
  EXPECT_NE(render.exit_code, 0);
  EXPECT_NE(render.err.find("cannot load clvr's image module"), std::string::npos) << render.err;
  EXPECT_NE(render.err.find("missing/libclvr_image.so"), std::string::npos) << render.err;
  EXPECT_EQ(render.err.find('\n'), render.err.size() - 1) << "one line: " << render.err;
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_NE(e.path().extension(), ".png") << "left behind: " << e.path();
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
