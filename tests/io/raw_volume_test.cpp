// Tests of raw sidecars, raw file validation and box reads from raw files.
#include "io/raw_volume.h"

#include <gtest/gtest.h>

#include <random>

#include "io/memory_region_reader.h"
#include "io/raw_region_reader.h"
#include "support/expect_throw.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

using test::TempDir;

using test::messageOf;

std::string sidecarError(const TempDir& dir, const std::string& text) {
  const std::string path = dir.file("v.json");
  test::writeTextFile(path, text);
  return messageOf<InputError>([&] { readRawSidecar(path); });
}

TEST(RawSidecar, ReadsEveryFieldAndResolvesTheFileBesideIt) {
  TempDir dir;
  test::writeTextFile(dir.file("v.json"), R"({"file": "data.raw", "dims": [97, 61, 43], "dtype": "int16",
      "spacing": [0.5, 1, 2.5], "origin": [-1, 2, 3.25], "header_bytes": 352, "byte_order": "big"})");
  const RawDesc d = readRawSidecar(dir.file("v.json"));
  EXPECT_EQ(d.path, dir.file("data.raw"));
  EXPECT_EQ(d.info.dims, (Index3{97, 61, 43}));
  EXPECT_EQ(d.info.dtype, DType::I16);
  EXPECT_EQ(d.info.spacing, glm::dvec3(0.5, 1, 2.5));
  EXPECT_EQ(d.info.origin, glm::dvec3(-1, 2, 3.25));
  EXPECT_EQ(d.header_bytes, 352u);
  EXPECT_TRUE(d.big_endian);
}

TEST(RawSidecar, DefaultsSpacingOriginHeaderAndByteOrder) {
  TempDir dir;
  test::writeTextFile(dir.file("v.json"), R"({"file": "/abs/data.raw", "dims": [4, 5, 6], "dtype": "float32"})");
  const RawDesc d = readRawSidecar(dir.file("v.json"));
  EXPECT_EQ(d.path, "/abs/data.raw");  // absolute names are kept
  EXPECT_EQ(d.info.spacing, glm::dvec3(1, 1, 1));
  EXPECT_EQ(d.info.origin, glm::dvec3(0, 0, 0));
  EXPECT_EQ(d.header_bytes, 0u);
  EXPECT_FALSE(d.big_endian);
}

TEST(RawSidecar, RejectsMissingDimsNamingTheSidecarAndField) {
  TempDir dir;
  const std::string msg = sidecarError(dir, R"({"file": "d.raw", "dtype": "uint8"})");
  EXPECT_NE(msg.find(dir.file("v.json")), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing field 'dims'"), std::string::npos) << msg;
}

TEST(RawSidecar, RejectsFieldsOfTheWrongType) {
  TempDir dir;
  struct Case {
    std::string json, key;
  } cases[] = {
      {R"({"file": "d.raw", "dtype": "uint8", "dims": "64"})", "'dims'"},
      {R"({"file": "d.raw", "dtype": "uint8", "dims": [64, 64]})", "'dims'"},
      {R"({"file": "d.raw", "dtype": "uint8", "dims": [64, 64, 6.5]})", "'dims'"},
      {R"({"file": 7, "dtype": "uint8", "dims": [1, 1, 1]})", "'file'"},
      {R"({"file": "", "dtype": "uint8", "dims": [1, 1, 1]})", "'file'"},
      {R"({"file": "d.raw", "dtype": 8, "dims": [1, 1, 1]})", "'dtype'"},
      {R"({"file": "d.raw", "dtype": "uint8", "dims": [1, 1, 1], "spacing": [1, 1]})", "'spacing'"},
      {R"({"file": "d.raw", "dtype": "uint8", "dims": [1, 1, 1], "origin": ["a", 0, 0]})", "'origin'"},
      {R"({"file": "d.raw", "dtype": "uint8", "dims": [1, 1, 1], "header_bytes": -4})", "'header_bytes'"},
      {R"({"file": "d.raw", "dtype": "uint8", "dims": [1, 1, 1], "header_bytes": 1.5})", "'header_bytes'"},
      {R"({"file": "d.raw", "dtype": "uint8", "dims": [1, 1, 1], "byte_order": "middle"})", "'byte_order'"},
  };
  for (const Case& c : cases) {
    const std::string msg = sidecarError(dir, c.json);
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.json << " -> " << msg;
    EXPECT_NE(msg.find("v.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(RawSidecar, RejectsAnUnknownDtype) {
  TempDir dir;
  const std::string msg = sidecarError(dir, R"({"file": "d.raw", "dims": [2, 2, 2], "dtype": "uint32"})");
  EXPECT_NE(msg.find("unknown dtype 'uint32'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("uint8, uint16, int16 or float32"), std::string::npos) << msg;
}

TEST(RawSidecar, RejectsMalformedJson) {
  TempDir dir;
  const std::string msg = sidecarError(dir, R"({"file": "d.raw", "dims": [2, 2, 2],, })");
  EXPECT_NE(msg.find("v.json: malformed JSON"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_NE(sidecarError(dir, "[1, 2, 3]").find("expected a JSON object"), std::string::npos);
}

TEST(RawSidecar, RejectsAMisspeltField) {
  TempDir dir;
  const std::string msg = sidecarError(dir, R"({"file": "d.raw", "dims": [2, 2, 2], "dtype": "uint8", "spacings": [1, 1, 1]})");
  EXPECT_NE(msg.find("unknown field 'spacings'"), std::string::npos) << msg;
}

TEST(RawSidecar, RejectsZeroDims) {
  TempDir dir;
  const std::string msg = sidecarError(dir, R"({"file": "d.raw", "dims": [64, 0, 64], "dtype": "uint8"})");
  EXPECT_NE(msg.find("dims.y = 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive"), std::string::npos) << msg;
}

TEST(RawSidecar, RejectsHugeDimsWhoseProductOverflows) {
  TempDir dir;
  // Each axis within its limit, but the product is 2^72 samples.
  std::string msg = sidecarError(dir, R"({"file": "d.raw", "dims": [16777216, 16777216, 16777216], "dtype": "uint8"})");
  EXPECT_NE(msg.find("above the 1 PiB limit"), std::string::npos) << msg;
  msg = sidecarError(dir, R"({"file": "d.raw", "dims": [1099511627776, 1, 1], "dtype": "uint8"})");
  EXPECT_NE(msg.find("exceeds the limit"), std::string::npos) << msg;
  // Beyond int64: not silently wrapped to a small or negative size.
  msg = sidecarError(dir, R"({"file": "d.raw", "dims": [18446744073709551615, 1, 1], "dtype": "uint8"})");
  EXPECT_NE(msg.find("'dims'"), std::string::npos) << msg;
}

TEST(RawSidecar, RejectsAMissingSidecar) {
  TempDir dir;
  const std::string msg = messageOf<InputError>([&] { readRawSidecar(dir.file("none.json")); });
  EXPECT_NE(msg.find("none.json: cannot open"), std::string::npos) << msg;
}

TEST(RawFile, RejectsAMissingFile) {
  TempDir dir;
  RawDesc d{dir.file("x.raw"), test::makeInfo(4, 4, 4, DType::U8)};
  const std::string msg = messageOf<InputError>([&] { validateRawFile(d); });
  EXPECT_NE(msg.find("x.raw: cannot access the raw file: No such file"), std::string::npos) << msg;
}

TEST(RawFile, RejectsAFileSmallerThanItsDimsImply) {
  TempDir dir;
  test::writeTextFile(dir.file("x.raw"), std::string(1000, 'a'));
  RawDesc d{dir.file("x.raw"), test::makeInfo(64, 64, 64, DType::U16)};
  const std::string msg = messageOf<InputError>([&] { validateRawFile(d); });
  EXPECT_NE(msg.find("x.raw: file is 1000 bytes, but 64x64x64 uint16 after a 0-byte header needs 524288"),
            std::string::npos)
      << msg;
  d.info = test::makeInfo(10, 10, 10, DType::U8);
  d.header_bytes = 1;
  EXPECT_NE(messageOf<InputError>([&] { validateRawFile(d); }).find("after a 1-byte header needs 1001"),
            std::string::npos);
  d.header_bytes = 0;
  EXPECT_NO_THROW(validateRawFile(d));  // trailing bytes are allowed
}

TEST(RawFile, RejectsADirectoryAndInvalidDims) {
  TempDir dir;
  RawDesc d{dir.path(), test::makeInfo(1, 1, 1, DType::U8)};
  EXPECT_NE(messageOf<InputError>([&] { validateRawFile(d); }).find("not a regular file"), std::string::npos);
  test::writeTextFile(dir.file("x.raw"), "abc");
  d = RawDesc{dir.file("x.raw"), test::makeInfo(1, -3, 1, DType::U8)};
  EXPECT_NE(messageOf<InputError>([&] { validateRawFile(d); }).find("dims.y = -3"), std::string::npos);
}

// Boxes that take each read path: x-runs, whole rows, whole slabs, all.
std::vector<Box3> boxesFor(const VolumeInfo& v, uint64_t seed) {
  const Index3& n = v.dims;
  const Box3 all{{0, 0, 0}, n};
  std::vector<Box3> boxes = {all,
                             intersect(all, Box3{{0, 0, 3}, {n[0], n[1], 9}}),
                             intersect(all, Box3{{0, 5, 2}, {n[0], 17, 6}}),
                             Box3{{3, 4, 5}, {4, 5, 6}},
                             Box3{{n[0] - 1, n[1] - 1, n[2] - 1}, n}};
  for (const Box3& b : test::randomBoxes(n, seed, 20)) boxes.push_back(b);
  return boxes;
}

TEST(RawRegionReader, ReadsAnyBoxEqualToDirectExtraction) {
  TempDir dir;
  for (DType t : {DType::U8, DType::U16, DType::I16, DType::F32}) {
    const VolumeInfo v = test::makeInfo(37, 23, 19, t);
    const auto data = test::randomVolume(v, 7);
    test::writeRawFile(dir.file("x.raw"), data, t, 17);
    const RawRegionReader reader(RawDesc{dir.file("x.raw"), v, 17, false});
    for (const Box3& b : boxesFor(v, 3)) {
      std::vector<std::byte> got(size_t(b.count()) * size_t(dtypeBytes(t)));
      reader.readBox(b, got.data());
      EXPECT_TRUE(got == test::extractBox(data, v, b)) << dtypeName(t);
    }
  }
}

TEST(RawRegionReader, ReadsBigEndianSamplesAsNative) {
  TempDir dir;
  for (DType t : {DType::U16, DType::I16, DType::F32}) {
    const VolumeInfo v = test::makeInfo(29, 13, 11, t);
    const auto data = test::randomVolume(v, 11);
    test::writeRawFile(dir.file("be.raw"), data, t, 5, /*big_endian=*/true);
    const RawRegionReader reader(RawDesc{dir.file("be.raw"), v, 5, true});
    for (const Box3& b : boxesFor(v, 5)) {
      std::vector<std::byte> got(size_t(b.count()) * size_t(dtypeBytes(t)));
      reader.readBox(b, got.data());
      EXPECT_TRUE(got == test::extractBox(data, v, b)) << dtypeName(t);
    }
    // And read as little-endian, the same file gives swapped samples.
    const RawRegionReader wrong(RawDesc{dir.file("be.raw"), v, 5, false});
    std::vector<std::byte> got(data.size());
    wrong.readBox(Box3{{0, 0, 0}, v.dims}, got.data());
    EXPECT_FALSE(got == data);
  }
}

TEST(RawRegionReader, ReportsAFileTruncatedAfterOpening) {
  TempDir dir;
  const VolumeInfo v = test::makeInfo(8, 8, 8, DType::U8);
  test::writeRawFile(dir.file("x.raw"), test::randomVolume(v, 1), v.dtype);
  const RawRegionReader reader(RawDesc{dir.file("x.raw"), v});
  test::writeTextFile(dir.file("x.raw"), std::string(100, 'a'));
  std::vector<std::byte> out(v.bytes());
  const std::string msg = messageOf<InputError>([&] { reader.readBox(Box3{{0, 0, 0}, v.dims}, out.data()); });
  EXPECT_NE(msg.find("x.raw: file ended at byte 100"), std::string::npos) << msg;
}

TEST(MemoryRegionReader, ReadsBoxesAndRejectsABufferOfTheWrongSize) {
  const VolumeInfo v = test::makeInfo(9, 8, 7, DType::U16);
  const auto data = test::randomVolume(v, 2);
  const MemoryRegionReader reader(data, v);
  for (const Box3& b : boxesFor(v, 9)) {
    std::vector<std::byte> got(size_t(b.count()) * 2);
    reader.readBox(b, got.data());
    EXPECT_TRUE(got == test::extractBox(data, v, b));
  }
  const std::string msg = messageOf<InputError>([&] { MemoryRegionReader(std::vector<std::byte>(10), v); });
  EXPECT_NE(msg.find("buffer is 10 bytes, but 9x8x7 uint16 needs 1008"), std::string::npos) << msg;
}

}  // namespace
}  // namespace clvr
