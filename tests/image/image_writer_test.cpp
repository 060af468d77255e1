// writeImage: PNG is exact to the 8-bit rounding rule, JPEG (.jpg/.jpeg)
// stays within JPEG's error of it, and a failed write leaves nothing behind.
#include <gtest/gtest.h>


#include <cmath>

#include "image/image_writer.h"
#include "support/image_files.h"
#include "support/temp_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

/// A smooth premultiplied test image: colour ramps and a radial opacity.
ImageRGBA testImage(int w, int h) {
  ImageRGBA img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = img.at(x, y);
      const float a = std::exp(-float((x - w / 2) * (x - w / 2) + (y - h / 2) * (y - h / 2)) / float(w * h / 4));
      p[0] = a * float(x) / float(w), p[1] = a * float(y) / float(h), p[2] = a * 0.5f, p[3] = a;
    }
  return img;
}

std::vector<uint8_t> readBack(const std::string& path, int& w, int& h) {
  ImageFileSpec spec;
  std::vector<uint8_t> px = test::readImage<uint8_t>(path, &spec);
  EXPECT_FALSE(px.empty()) << path;
  w = spec.width, h = spec.height;
  EXPECT_EQ(spec.channels, 3);
  return px;
}

TEST(ImageWriter, JpegStaysWithinJpegErrorOfTheExactEightBitImage) {
  test::TempDir dir;
  const ImageRGBA img = testImage(96, 64);
  const glm::dvec3 bg(0.1, 0.2, 0.3);
  writeImage(dir.file("a.png"), img, bg);
  writeImage(dir.file("a.jpg"), img, bg);
  writeImage(dir.file("b.JPEG"), img, bg);
  int w = 0, h = 0;
  const std::vector<uint8_t> png = readBack(dir.file("a.png"), w, h);
  ASSERT_EQ(w, 96);
  ASSERT_EQ(h, 64);
  // PNG: exactly round(clamp(C + (1 - A) * bg) * 255).
  const std::vector<float> rgb = compositeOverBackground(img, bg);
  for (size_t i = 0; i < rgb.size(); ++i) ASSERT_EQ(png[i], uint8_t(std::lround(rgb[i] * 255.0f))) << i;
  for (const char* name : {"a.jpg", "b.JPEG"}) {
    const std::vector<uint8_t> jpg = readBack(dir.file(name), w, h);
    ASSERT_EQ(jpg.size(), png.size());
    double sum = 0.0;
    int worst = 0;
    for (size_t i = 0; i < png.size(); ++i) {
      const int d = std::abs(int(jpg[i]) - int(png[i]));
      sum += d;
      worst = std::max(worst, d);
    }
    const double mean = sum / double(png.size());
    std::cout << name << ": mean |jpeg - png| " << mean << ", max " << worst << " (of 255)\n";
    EXPECT_LT(mean, 1.5);
    EXPECT_LE(worst, 12);
  }
}

TEST(ImageWriter, RejectsUnknownExtensionsBeforeWriting) {
  test::TempDir dir;
  EXPECT_THROW(checkImagePath(dir.file("a.gif")), InputError);
  EXPECT_NO_THROW(checkImagePath(dir.file("a.jpeg")));
  EXPECT_THROW(writeImage(dir.file("no/such/dir/a.jpg"), testImage(8, 8), glm::dvec3(0.0)), InputError);
  EXPECT_EQ(test::listDir(dir.path()), "");
}

}  // namespace
}  // namespace clvr
