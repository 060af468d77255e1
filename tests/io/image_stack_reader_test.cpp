// Image slices through OpenImageIO: a multi-page TIFF and a folder or glob of
// PNG slices read back exactly; slices of another size or type are refused
// with the slice named; NIfTI rescaling and NRRD rotations through files.
#include "io/image_stack_reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "io/open_volume.h"
#include "support/expect_throw.h"
#include "support/format_files.h"
#include "support/image_files.h"
#include "support/temp_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

using test::messageOf;

// Writes slices z0..z1 of v (uint16) as one multi-page TIFF or one PNG each.
void writeSlices(const test::FileVolume& v, const std::string& path_or_pattern, bool multipage) {
  const int w = int(v.dims[0]), h = int(v.dims[1]);
  const size_t slice = size_t(w) * size_t(h) * 2;
  const auto* px = reinterpret_cast<const uint16_t*>(v.bytes.data());
  if (multipage) {
    ASSERT_EQ(test::writeImage(path_or_pattern, w, h, 1, px, int(v.dims[2])), "");
    return;
  }
  for (int64_t z = 0; z < v.dims[2]; ++z) {
    const std::string name = fmt(path_or_pattern, z, ".png");  // slice0 ... slice11: natural order matters
    ASSERT_EQ(test::writeImage(name, w, h, 1, px + size_t(z) * slice / 2), "");
  }
}

void expectVolume(const RegionReader& r, const test::FileVolume& v) {
  ASSERT_EQ(r.info().dims, v.dims);
  ASSERT_EQ(r.info().dtype, DType::U16);
  std::vector<std::byte> out(v.bytes.size());
  r.readBox(Box3{{0, 0, 0}, v.dims}, out.data());
  EXPECT_TRUE(out == v.bytes);
  // A sub-box: rows and columns from the middle of some slices.
  const Box3 b{{3, 2, 4}, {9, 7, 11}};
  std::vector<uint16_t> part(size_t(b.count()));
  r.readBox(b, reinterpret_cast<std::byte*>(part.data()));
  size_t k = 0;
  for (int64_t z = b.lo[2]; z < b.hi[2]; ++z)
    for (int64_t y = b.lo[1]; y < b.hi[1]; ++y)
      for (int64_t x = b.lo[0]; x < b.hi[0]; ++x, ++k)
        ASSERT_EQ(part[k], uint16_t(test::sampleAt(v, (z * v.dims[1] + y) * v.dims[0] + x)));
}

TEST(ImageStack, MultiPageTiffReadsBackExactly) {
  test::TempDir dir;
  const auto v = test::randomFileVolume({13, 9, 12}, FileType::U16, 4);
  writeSlices(v, dir.file("v.tif"), true);
  expectVolume(*openVolume(dir.file("v.tif"), RawFlags{}), v);
}

TEST(ImageStack, FolderAndGlobOfPngSlicesInNaturalOrder) {
  test::TempDir dir;
  const auto v = test::randomFileVolume({13, 9, 12}, FileType::U16, 5);
  std::filesystem::create_directory(dir.file("png"));
  writeSlices(v, dir.file("png/slice"), false);
  expectVolume(*openVolume(dir.file("png"), RawFlags{}), v);
  expectVolume(*openVolume(dir.file("png/slice*.png"), RawFlags{}), v);
  RawFlags f;
  f.spacing = "0.5,0.5,2";
  EXPECT_EQ(openVolume(dir.file("png"), f)->info().spacing, glm::dvec3(0.5, 0.5, 2));
}

TEST(ImageStack, ASliceOfAnotherSizeOrTypeIsNamed) {
  test::TempDir dir;
  const auto v = test::randomFileVolume({8, 8, 3}, FileType::U16, 6);
  std::filesystem::create_directory(dir.file("s"));
  writeSlices(v, dir.file("s/a"), false);
  {
    ASSERT_EQ(test::writeImage(dir.file("s/a3.png"), 8, 7, 1, reinterpret_cast<const uint16_t*>(v.bytes.data())), "");
  }
  std::string msg = messageOf<InputError>([&] { openVolume(dir.file("s"), RawFlags{}); });
  EXPECT_NE(msg.find("a3.png: slice is 8x7 but slice 0 is 8x8"), std::string::npos) << msg;
  {
    ASSERT_EQ(test::writeImage(dir.file("s/a3.png"), 8, 8, 1, reinterpret_cast<const uint8_t*>(v.bytes.data())), "");
  }
  msg = messageOf<InputError>([&] { openVolume(dir.file("s"), RawFlags{}); });
  EXPECT_NE(msg.find("a3.png: slice has 1 channels of uint8 but slice 0 has 1 of uint16"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(ImageStack, DicomSupportIsReportedByOpenImageIO) {
  // Debian 12's OIIO is built with DCMTK, so DICOM slices go the same way.
  EXPECT_TRUE(imageFormatAvailable("tiff"));
  EXPECT_TRUE(imageFormatAvailable("png"));
  EXPECT_FALSE(imageFormatAvailable("no-such-format"));
  std::printf("OpenImageIO DICOM reader: %s\n", imageFormatAvailable("dicom") ? "yes" : "no");
}

TEST(NiftiFile, SlopeAndInterceptAreAppliedFromTheFile) {
  test::TempDir dir;
  const auto v = test::randomFileVolume({5, 4, 3}, FileType::I16, 2);
  test::writeNifti(dir.file("v.nii.gz"), v, true, true, 2.0f, -1024.0f);
  const auto r = openVolume(dir.file("v.nii.gz"), RawFlags{});
  ASSERT_EQ(r->info().dtype, DType::F32);
  std::vector<float> out(60);
  r->readBox(Box3{{0, 0, 0}, {5, 4, 3}}, reinterpret_cast<std::byte*>(out.data()));
  for (int64_t i = 0; i < 60; ++i) ASSERT_EQ(out[size_t(i)], float(test::sampleAt(v, i) * 2.0 - 1024.0)) << i;
}

TEST(NrrdFile, RotatedSpaceDirectionsAreRefusedAndFlipsKeepTheirLength) {
  test::TempDir dir;
  const auto v = test::randomFileVolume({4, 4, 4}, FileType::U8, 2);
  const std::string data = test::encodeSamples(v, false);
  test::writeBinaryFile(dir.file("r.nrrd"),
                        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nspace: RAS\n"
                        "space directions: (0.7,0.7,0) (-0.7,0.7,0) (0,0,1)\n\n" + data);
  const std::string msg = messageOf<InputError>([&] { openVolume(dir.file("r.nrrd"), RawFlags{}); });
  EXPECT_NE(msg.find("r.nrrd: field 'space directions' is not diagonal"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rotated"), std::string::npos) << msg;
  test::writeBinaryFile(dir.file("f.nrrd"),
                        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nspace: LPS\n"
                        "space directions: (-0.5, 0, 0) (0,-0.5,0)   (0,0,3)\nspace origin: (10,20,30)\n\n" + data);
  const auto r = openVolume(dir.file("f.nrrd"), RawFlags{});
  EXPECT_EQ(r->info().spacing, glm::dvec3(0.5, 0.5, 3));
  EXPECT_EQ(r->info().origin, glm::dvec3(10, 20, 30));
}

}  // namespace
}  // namespace clvr
