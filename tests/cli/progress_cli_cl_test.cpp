// Render progress on a (pseudo-)terminal: blocks done of the frame's blocks.
#include <gtest/gtest.h>

#include "support/run_clvr.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

TEST(ProgressCli, RenderDrawsBlocksOnATerminal) {
  test::TempDir dir;
  // A 100K device budget splits the demo into many blocks.
  const auto r = test::runClvrOnPty(
      {"render", "--demo", "--size", "48x48", "--device-mem", "200K", "-o", dir.file("d.png")});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\rrender ["), std::string::npos) << r.out;
  const size_t end = r.out.rfind("100% ");
  ASSERT_NE(end, std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" blocks", end), std::string::npos) << r.out;

  const auto file = test::runClvr({"render", "--demo", "--size", "48x48", "-o", dir.file("e.png")});
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(file.err.find("render "), std::string::npos) << file.err;
}

}  // namespace
}  // namespace clvr
