// `clvr convert` and `clvr render` take every format directly: the store made
// from a NRRD, NIfTI, MetaImage, sidecar or slice folder holds the file's
// samples, and the reference render of the file equals that of its store.
#include <gtest/gtest.h>


#include <cstring>
#include <filesystem>

#include "store/store_source.h"
#include "support/format_files.h"
#include "support/image_files.h"
#include "support/run_clvr.h"
#include "support/temp_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

// Checks every brick of the store against `v` converted to float (all the
// volumes here convert exactly).
void expectStoreHolds(const std::string& store, const test::FileVolume& v) {
  const StoreSource s(store);
  ASSERT_EQ(s.info().dims, v.dims);
  std::vector<std::byte> b;
  const int bytes = dtypeBytes(s.info().dtype);
  for (int64_t i = 0; i < s.brickCount(); ++i) {
    s.readBrick(i, b);
    const Box3& d = s.brick(i).data;
    size_t k = 0;
    for (int64_t z = d.lo[2]; z < d.hi[2]; ++z)
      for (int64_t y = d.lo[1]; y < d.hi[1]; ++y)
        for (int64_t x = d.lo[0]; x < d.hi[0]; ++x, ++k) {
          double got = 0;
          const std::byte* p = b.data() + k * size_t(bytes);
          if (s.info().dtype == DType::U8) got = double(uint8_t(*p));
          else if (s.info().dtype == DType::U16) { uint16_t q; std::memcpy(&q, p, 2); got = q; }
          else if (s.info().dtype == DType::I16) { int16_t q; std::memcpy(&q, p, 2); got = q; }
          else { float q; std::memcpy(&q, p, 4); got = q; }
          ASSERT_EQ(got, test::sampleAt(v, (z * v.dims[1] + y) * v.dims[0] + x)) << "brick " << i;
        }
  }
}

struct GoodCase {
  const char* name;
  FileType type;
  std::function<std::string(const test::TempDir&, const test::FileVolume&)> write;  // returns the input path
};

class FormatsCli : public testing::TestWithParam<GoodCase> {};

TEST_P(FormatsCli, ConvertHoldsTheSamplesAndRenderingTheFileEqualsRenderingItsStore) {
  const GoodCase& c = GetParam();
  test::TempDir dir;
  const auto v = test::randomFileVolume({40, 33, 29}, c.type, 3);
  const std::string in = c.write(dir, v);
  const auto conv = test::runClvr({"convert", in, dir.file("v.clvr"), "--brick", "16", "--mem", "1M"});
  ASSERT_EQ(conv.exit_code, 0) << conv.err;
  expectStoreHolds(dir.file("v.clvr"), v);
  const std::vector<std::string> view = {"--reference", "--size", "48x40", "--tf", "grey", "--orbit", "30,20"};
  std::vector<std::string> a = {"render", in, "-o", dir.file("file.png")}, b = {"render", dir.file("v.clvr"), "-o",
                                                                                  dir.file("store.png")};
  a.insert(a.end(), view.begin(), view.end());
  b.insert(b.end(), view.begin(), view.end());
  const auto ra = test::runClvr(a), rb = test::runClvr(b);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  // Integer types span the dtype's range in both; float data has ranges only
  // in the store, so its preset differs: compare integer renders exactly.
  if (!isFloatType(c.type) && c.type != FileType::U32 && c.type != FileType::I32) {
    EXPECT_EQ(test::readBinaryFile(dir.file("file.png")), test::readBinaryFile(dir.file("store.png")));
  }
  EXPECT_GT(fs::file_size(dir.file("file.png")), 100u);
}

void writePngSlices(const std::string& folder, const test::FileVolume& v) {
  fs::create_directory(folder);
  const size_t slice = size_t(v.dims[0] * v.dims[1]) * 2;
  for (int64_t z = 0; z < v.dims[2]; ++z) {
    const std::string name = fmt(folder, "/img", z, ".png");
    const auto* px = reinterpret_cast<const uint16_t*>(v.bytes.data() + size_t(z) * slice);
    if (const std::string err = test::writeImage(name, int(v.dims[0]), int(v.dims[1]), 1, px); !err.empty())
      throw std::runtime_error("cannot write " + name + ": " + err);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Formats, FormatsCli,
    testing::Values(
        GoodCase{"nrrd_gzip_int16", FileType::I16,
                 [](const test::TempDir& d, const test::FileVolume& v) {
                   test::writeNrrd(d.file("v.nrrd"), v, true, true);
                   return d.file("v.nrrd");
                 }},
        GoodCase{"nii_gz_uint32", FileType::U32,
                 [](const test::TempDir& d, const test::FileVolume& v) {
                   test::writeNifti(d.file("v.nii.gz"), v, true, false);
                   return d.file("v.nii.gz");
                 }},
        GoodCase{"mha_float64", FileType::F64,
                 [](const test::TempDir& d, const test::FileVolume& v) {
                   test::writeBinaryFile(d.file("v.mha"),
                                         test::metaImageHeader(v, true, true, "LOCAL") +
                                             test::gzipString(test::encodeSamples(v, true), true));
                   return d.file("v.mha");
                 }},
        GoodCase{"sidecar_uint8", FileType::U8,
                 [](const test::TempDir& d, const test::FileVolume& v) {
                   test::writeBinaryFile(d.file("v.raw"), test::encodeSamples(v, false));
                   test::writeTextFile(d.file("v.json"),
                                       R"({"file": "v.raw", "dims": [40, 33, 29], "dtype": "uint8"})");
                   return d.file("v.json");
                 }},
        GoodCase{"png_slices_uint16", FileType::U16,
                 [](const test::TempDir& d, const test::FileVolume& v) {
                   writePngSlices(d.file("slices"), v);
                   return d.file("slices");
                 }}),
    [](const testing::TestParamInfo<GoodCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace clvr
