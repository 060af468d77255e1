// Every input format round-trips known samples: NRRD (attached, detached,
// gzip), NIfTI-1 (.nii, .nii.gz), MetaImage (.mha, .mhd, compressed) and raw
// sidecars, in every file type and both byte orders, read box by box through
// openVolume and compared with the written values converted by the documented
// rule (file_dtype.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/open_volume.h"
#include "support/expect_throw.h"
#include "support/format_files.h"
#include "support/temp_dir.h"
#include "util/error.h"

namespace clvr {
namespace {

using test::FileVolume;

enum class Fmt { Nrrd, NrrdGzip, Nhdr, NhdrGzip, Nii, NiiGz, Mha, MhaZlib, Mhd, Sidecar };

const char* fmtName(Fmt f) {
  switch (f) {
    case Fmt::Nrrd: return "nrrd";
    case Fmt::NrrdGzip: return "nrrd_gzip";
    case Fmt::Nhdr: return "nhdr";
    case Fmt::NhdrGzip: return "nhdr_gzip";
    case Fmt::Nii: return "nii";
    case Fmt::NiiGz: return "nii_gz";
    case Fmt::Mha: return "mha";
    case Fmt::MhaZlib: return "mha_zlib";
    case Fmt::Mhd: return "mhd";
    case Fmt::Sidecar: return "sidecar";
  }
  return "?";
}

[[maybe_unused]] void PrintTo(Fmt f, std::ostream* os) { *os << fmtName(f); }

// Writes `v` in format `f` under `dir` and returns the path to open.
std::string writeVolume(const test::TempDir& dir, Fmt f, const FileVolume& v, bool big) {
  const std::string data = test::encodeSamples(v, big);
  switch (f) {
    case Fmt::Nrrd: test::writeNrrd(dir.file("v.nrrd"), v, false, big); return dir.file("v.nrrd");
    case Fmt::NrrdGzip: test::writeNrrd(dir.file("v.nrrd"), v, true, big); return dir.file("v.nrrd");
    case Fmt::Nhdr:
    case Fmt::NhdrGzip: {
      const bool gz = f == Fmt::NhdrGzip;
      test::writeBinaryFile(dir.file("v.data"), gz ? test::gzipString(data) : data);
      std::string h = test::nrrdHeader(v, gz, big, "data file: v.data\n");
      test::writeBinaryFile(dir.file("v.nhdr"), h.substr(0, h.size() - 1));  // no blank line needed
      return dir.file("v.nhdr");
    }
    case Fmt::Nii: test::writeNifti(dir.file("v.nii"), v, false, big); return dir.file("v.nii");
    case Fmt::NiiGz: test::writeNifti(dir.file("v.nii.gz"), v, true, big); return dir.file("v.nii.gz");
    case Fmt::Mha:
      test::writeBinaryFile(dir.file("v.mha"), test::metaImageHeader(v, false, big, "LOCAL") + data);
      return dir.file("v.mha");
    case Fmt::MhaZlib:
      test::writeBinaryFile(dir.file("v.mha"),
                            test::metaImageHeader(v, true, big, "LOCAL") + test::gzipString(data, true));
      return dir.file("v.mha");
    case Fmt::Mhd:
      test::writeBinaryFile(dir.file("v.raw"), data);
      test::writeBinaryFile(dir.file("v.mhd"), test::metaImageHeader(v, false, big, "v.raw"));
      return dir.file("v.mhd");
    case Fmt::Sidecar:
      test::writeBinaryFile(dir.file("v.raw"), std::string(16, 'h') + data);
      test::writeTextFile(dir.file("v.json"),
                          fmt("{\"file\": \"v.raw\", \"dims\": [", v.dims[0], ",", v.dims[1], ",", v.dims[2],
                              "], \"dtype\": \"", fileTypeName(v.type), "\", \"spacing\": [", v.spacing.x, ",",
                              v.spacing.y, ",", v.spacing.z, "], \"origin\": [", v.origin.x, ",", v.origin.y, ",",
                              v.origin.z, "], \"header_bytes\": 16, \"byte_order\": \"", big ? "big" : "little",
                              "\"}"));
      return dir.file("v.json");
  }
  return {};
}

// Checks `box` read through `r` against `v`, sample by sample, as device values.
void expectBoxMatches(const RegionReader& r, const FileVolume& v, const Box3& box) {
  const DType t = r.info().dtype;
  std::vector<std::byte> out(size_t(box.count()) * size_t(dtypeBytes(t)));
  r.readBox(box, out.data());
  size_t k = 0;
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
    for (int64_t y = box.lo[1]; y < box.hi[1]; ++y)
      for (int64_t x = box.lo[0]; x < box.hi[0]; ++x, ++k) {
        const double want = test::sampleAt(v, (z * v.dims[1] + y) * v.dims[0] + x);
        double got = 0;
        const std::byte* p = out.data() + k * size_t(dtypeBytes(t));
        if (t == DType::U8) got = double(uint8_t(*p));
        else if (t == DType::U16) { uint16_t q; std::memcpy(&q, p, 2); got = q; }
        else if (t == DType::I16) { int16_t q; std::memcpy(&q, p, 2); got = q; }
        else { float q; std::memcpy(&q, p, 4); got = q; }
        ASSERT_EQ(got, want) << "sample (" << x << ", " << y << ", " << z << ")";
      }
}

// One test per format, looping over types and byte orders inside: each ctest
// entry is a process start (~0.5 s with OpenImageIO's libraries), so 160
// separate cases would cost more than the reads they check.
class FormatRoundTrip : public testing::TestWithParam<Fmt> {};

TEST_P(FormatRoundTrip, BoxesEqualTheWrittenSamplesForEveryTypeAndByteOrder) {
  const Fmt f = GetParam();
  for (FileType t : {FileType::U8, FileType::I8, FileType::U16, FileType::I16, FileType::U32, FileType::I32,
                     FileType::F32, FileType::F64})
    for (bool big : {false, true}) {
      SCOPED_TRACE(fmt(fmtName(f), " ", fileTypeName(t), big ? " big-endian" : " little-endian"));
      test::TempDir dir;
      FileVolume v = test::randomFileVolume({23, 17, 11}, t, 7 + uint64_t(t));
      v.spacing = {0.5, 0.75, 2.0};
      // NIfTI-1 stores no origin here (qform is not applied), so it stays 0.
      if (f != Fmt::Nii && f != Fmt::NiiGz) v.origin = {-3.5, 1.25, 8};
      const std::string path = writeVolume(dir, f, v, big);
      const std::string before = test::readBinaryFile(path);
      const auto r = openVolume(path, RawFlags{});
      EXPECT_EQ(r->info().dims, v.dims);
      EXPECT_EQ(r->info().dtype, deviceTypeFor(t, false));
      EXPECT_EQ(r->info().spacing, v.spacing);
      EXPECT_EQ(r->info().origin, v.origin);
      // Out of order on purpose: a later box, then an earlier one (gzip restarts).
      expectBoxMatches(*r, v, Box3{{3, 5, 6}, {20, 16, 11}});
      expectBoxMatches(*r, v, Box3{{0, 0, 0}, {23, 17, 11}});
      expectBoxMatches(*r, v, Box3{{22, 0, 2}, {23, 17, 3}});
      expectBoxMatches(*r, v, Box3{{0, 4, 1}, {23, 9, 9}});
      EXPECT_EQ(test::readBinaryFile(path), before);
    }
}

INSTANTIATE_TEST_SUITE_P(Formats, FormatRoundTrip,
                         testing::Values(Fmt::Nrrd, Fmt::NrrdGzip, Fmt::Nhdr, Fmt::NhdrGzip, Fmt::Nii, Fmt::NiiGz,
                                         Fmt::Mha, Fmt::MhaZlib, Fmt::Mhd, Fmt::Sidecar),
                         [](const auto& p) { return std::string(fmtName(p.param)); });

TEST(FormatDetection, ByExtensionAndByMagic) {
  test::TempDir dir;
  const FileVolume v = test::randomFileVolume({4, 3, 2}, FileType::I16, 1);
  test::writeNrrd(dir.file("a.bin"), v, false, false);
  test::writeNifti(dir.file("b.bin"), v, false, false);
  test::writeBinaryFile(dir.file("c.bin"), test::metaImageHeader(v, false, false, "LOCAL") +
                                               test::encodeSamples(v, false));
  EXPECT_EQ(detectFormat(dir.file("a.bin")), VolumeFormat::Nrrd);
  EXPECT_EQ(detectFormat(dir.file("b.bin")), VolumeFormat::Nifti);
  EXPECT_EQ(detectFormat(dir.file("c.bin")), VolumeFormat::MetaImage);
  EXPECT_EQ(detectFormat(dir.file("x.nii.gz")), VolumeFormat::Nifti);
  EXPECT_EQ(detectFormat(dir.file("x.nhdr")), VolumeFormat::Nrrd);
  EXPECT_EQ(detectFormat(dir.file("x.mhd")), VolumeFormat::MetaImage);
  EXPECT_EQ(detectFormat(dir.file("x.json")), VolumeFormat::Sidecar);
  EXPECT_EQ(detectFormat(dir.path()), VolumeFormat::ImageStack);
  EXPECT_EQ(detectFormat(dir.file("s_*.png")), VolumeFormat::ImageStack);
  EXPECT_EQ(detectFormat(dir.file("x.tiff")), VolumeFormat::Image);
  test::writeBinaryFile(dir.file("d.raw"), std::string(24, '\0'));
  EXPECT_EQ(detectFormat(dir.file("d.raw")), VolumeFormat::Raw);
  for (const char* name : {"a.bin", "b.bin", "c.bin"})
    expectBoxMatches(*openVolume(dir.file(name), RawFlags{}), v, Box3{{0, 0, 0}, {4, 3, 2}});
}

TEST(FormatFlags, RawFlagsAreRejectedForHeaderFormatsAndSpacingOverrides) {
  test::TempDir dir;
  const FileVolume v = test::randomFileVolume({4, 3, 2}, FileType::U8, 1);
  test::writeNrrd(dir.file("a.nrrd"), v, false, false);
  RawFlags f;
  f.dims = "4,3,2";
  const std::string msg = test::messageOf<InputError>([&] { openVolume(dir.file("a.nrrd"), f); });
  EXPECT_NE(msg.find("describe raw files only"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NRRD"), std::string::npos) << msg;
  RawFlags s;
  s.spacing = "2,3,4";
  s.origin = "1,1,1";
  const auto r = openVolume(dir.file("a.nrrd"), s);
  EXPECT_EQ(r->info().spacing, glm::dvec3(2, 3, 4));
  EXPECT_EQ(r->info().origin, glm::dvec3(1, 1, 1));
  expectBoxMatches(*r, v, Box3{{0, 0, 0}, {4, 3, 2}});
}

TEST(FormatFlags, RawFlagsReadWiderTypes) {
  test::TempDir dir;
  const FileVolume v = test::randomFileVolume({9, 7, 5}, FileType::F64, 3);
  test::writeBinaryFile(dir.file("v.raw"), std::string(8, 'x') + test::encodeSamples(v, true));
  RawFlags f;
  f.dims = "9,7,5";
  f.dtype = "float64";
  f.header_bytes = 8;
  f.big_endian = true;
  const auto r = openVolume(dir.file("v.raw"), f);
  EXPECT_EQ(r->info().dtype, DType::F32);
  expectBoxMatches(*r, v, Box3{{0, 0, 0}, {9, 7, 5}});
  expectBoxMatches(*r, v, Box3{{2, 1, 1}, {5, 6, 4}});
}

}  // namespace
}  // namespace clvr
