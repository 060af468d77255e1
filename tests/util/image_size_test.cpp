#include "util/image_size.h"

#include <gtest/gtest.h>

#include "util/error.h"

namespace clvr {
namespace {

TEST(ImageSize, ParsesWidthByHeight) {
  int w = 0, h = 0;
  parseImageSize("640x480", "--size", w, h);
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 480);
  parseImageSize("1x16384", "--size", w, h);
  EXPECT_EQ(w, 1);
  EXPECT_EQ(h, 16384);
}

TEST(ImageSize, RejectsAnythingElseAndLeavesTheSidesAlone) {
  // sscanf("%dx%d") took "256x256junk" and "256x256x3"; every case here is
  // an error that names the flag, and the sides keep their values.
  for (const char* bad : {"640", "640x", "x480", "640x480junk", "640x480x3", "axb", "0x5", "5x0", "-1x5",
                          "16385x1", "99999999999x1", ""}) {
    int w = 7, h = 9;
    try {
      parseImageSize(bad, "--size", w, h);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--size '"), std::string::npos) << e.what();
    }
    EXPECT_EQ(w, 7) << bad;
    EXPECT_EQ(h, 9) << bad;
  }
}

}  // namespace
}  // namespace clvr
