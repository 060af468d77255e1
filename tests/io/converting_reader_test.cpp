// The value rules of ConvertingReader: exact conversion of wide integer and
// float64 samples, rounding above 2^24, rescaling, and the NaN/Inf rule with
// its counts; and the gzip reader's checkpoints (no restart from the start
// when the divider steps back by a ghost width).
#include "io/converting_reader.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/gzip_reader.h"
#include "io/open_volume.h"
#include "store/store_source.h"
#include "store/volume_divider.h"
#include "support/format_files.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

// A SampleReader over samples in memory, counting reads.
class MemorySamples : public SampleReader {
 public:
  MemorySamples(Index3 dims, FileType t, std::vector<std::byte> bytes) : dims_(dims), t_(t), bytes_(std::move(bytes)) {}
  const Index3& dims() const override { return dims_; }
  FileType type() const override { return t_; }
  std::string describe() const override { return "memory samples"; }
  void readBox(const Box3& box, std::byte* out) const override {
    ++reads;
    const size_t s = size_t(fileTypeBytes(t_));
    size_t k = 0;
    for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
      for (int64_t y = box.lo[1]; y < box.hi[1]; ++y)
        for (int64_t x = box.lo[0]; x < box.hi[0]; ++x, ++k)
          std::memcpy(out + k * s, bytes_.data() + size_t((z * dims_[1] + y) * dims_[0] + x) * s, s);
  }
  mutable int reads = 0;

 private:
  Index3 dims_;
  FileType t_;
  std::vector<std::byte> bytes_;
};

template <typename T>
std::vector<std::byte> bytesOf(const std::vector<T>& v) {
  std::vector<std::byte> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

std::vector<float> readAllFloats(const RegionReader& r) {
  const Box3 all{{0, 0, 0}, r.info().dims};
  std::vector<float> out(size_t(all.count()));
  r.readBox(all, reinterpret_cast<std::byte*>(out.data()));
  return out;
}

ConvertingReader converting(Index3 dims, FileType t, std::vector<std::byte> bytes, double slope = 1,
                            double inter = 0) {
  VolumeInfo v;
  v.dims = dims;
  v.dtype = deviceTypeFor(t, slope != 1 || inter != 0);
  return ConvertingReader(std::make_unique<MemorySamples>(dims, t, std::move(bytes)), v, slope, inter, "test");
}

TEST(ConvertingReader, Uint32AndInt32BecomeFloatExactlyUpTo2To24AndRoundedAbove) {
  const std::vector<uint32_t> u{0, 1, 65535, 65536, 16777216, 16777217, 4294967295u, 123456789};
  const auto r = converting({8, 1, 1}, FileType::U32, bytesOf(u));
  EXPECT_EQ(r.info().dtype, DType::F32);
  const auto f = readAllFloats(r);
  EXPECT_EQ(f, (std::vector<float>{0, 1, 65535, 65536, 16777216, 16777216, 4294967296.0f, 123456792}));
  const std::vector<int32_t> i{-2147483647 - 1, -16777217, -5, 0, 7, 16777215, 2147483647, -32768};
  const auto fi = readAllFloats(converting({8, 1, 1}, FileType::I32, bytesOf(i)));
  EXPECT_EQ(fi, (std::vector<float>{-2147483648.0f, -16777216, -5, 0, 7, 16777215, 2147483648.0f, -32768}));
}

TEST(ConvertingReader, Int8BecomesInt16AndFloat64BecomesFloat32Clamped) {
  const std::vector<int8_t> i8{-128, -1, 0, 127};
  const auto r8 = converting({4, 1, 1}, FileType::I8, bytesOf(i8));
  ASSERT_EQ(r8.info().dtype, DType::I16);
  std::vector<int16_t> got(4);
  r8.readBox(Box3{{0, 0, 0}, {4, 1, 1}}, reinterpret_cast<std::byte*>(got.data()));
  EXPECT_EQ(got, (std::vector<int16_t>{-128, -1, 0, 127}));
  const std::vector<double> d{0.1, -1e300, 1e300, 3.5, DBL_MIN};
  EXPECT_EQ(readAllFloats(converting({5, 1, 1}, FileType::F64, bytesOf(d))),
            (std::vector<float>{0.1f, -FLT_MAX, FLT_MAX, 3.5f, 0.0f}));
}

TEST(ConvertingReader, SlopeAndInterceptRescaleToFloat) {
  const std::vector<int16_t> v{-1024, 0, 1, 3071};
  const auto r = converting({4, 1, 1}, FileType::I16, bytesOf(v), 0.5, -10.0);
  EXPECT_EQ(r.info().dtype, DType::F32);
  EXPECT_EQ(readAllFloats(r), (std::vector<float>{-522, -10, -9.5f, 1525.5f}));
}

TEST(ConvertingReader, NanBecomesTheMinimumAndInfinitiesTheFiniteBoundsWithCounts) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> v{2, nan, -inf, 7, inf, -3, nan, 5};
  const auto r = converting({8, 1, 1}, FileType::F32, bytesOf(v));
  EXPECT_FALSE(r.nonFinite().scanned);
  // A box without non-finite samples triggers no pass.
  std::vector<float> first(1);
  r.readBox(Box3{{0, 0, 0}, {1, 1, 1}}, reinterpret_cast<std::byte*>(first.data()));
  EXPECT_FALSE(r.nonFinite().scanned);
  EXPECT_EQ(readAllFloats(r), (std::vector<float>{2, -3, -3, 7, 7, -3, -3, 5}));
  const NonFiniteReport n = r.nonFinite();
  EXPECT_TRUE(n.scanned);
  EXPECT_EQ(n.nan, 2u);
  EXPECT_EQ(n.pos_inf, 1u);
  EXPECT_EQ(n.neg_inf, 1u);
  EXPECT_EQ(n.min_finite, -3.0f);
  EXPECT_EQ(n.max_finite, 7.0f);
  // The same for float64, and a volume with no finite value at all becomes 0.
  const std::vector<double> d{1.5, std::nan(""), -HUGE_VAL, 4};
  EXPECT_EQ(readAllFloats(converting({4, 1, 1}, FileType::F64, bytesOf(d))), (std::vector<float>{1.5, 1.5, 1.5, 4}));
  const std::vector<float> all_nan{nan, inf};
  EXPECT_EQ(readAllFloats(converting({2, 1, 1}, FileType::F32, bytesOf(all_nan))), (std::vector<float>{0, 0}));
}

TEST(ConvertingReader, NoNanReachesAStoreAndTrilinearNeighboursStayFinite) {
  test::TempDir dir;
  test::FileVolume v = test::randomFileVolume({20, 20, 20}, FileType::F32, 9);
  float* f = reinterpret_cast<float*>(v.bytes.data());
  f[0] = NAN;
  f[4321] = INFINITY;
  f[7999] = -INFINITY;
  test::writeNrrd(dir.file("v.nrrd"), v, true, false);
  const auto r = openVolume(dir.file("v.nrrd"), RawFlags{});
  convertToStore(*r, dir.file("s"), ConvertOptions{8, 2, 1 << 20});
  const StoreSource s(dir.file("s"));
  std::vector<std::byte> b;
  float lo = INFINITY, hi = -INFINITY;
  for (int64_t i = 0; i < s.brickCount(); ++i) {
    s.readBrick(i, b);
    for (size_t k = 0; k < b.size() / 4; ++k) {
      float x;
      std::memcpy(&x, b.data() + 4 * k, 4);
      ASSERT_TRUE(std::isfinite(x)) << "brick " << i;
    }
    lo = std::min(lo, s.brick(i).vmin), hi = std::max(hi, s.brick(i).vmax);
  }
  // Ranges stay the data's own: replacements lie inside the finite range.
  EXPECT_GE(lo, -1000.0f);
  EXPECT_LE(hi, 1000.0f);
}

TEST(GzipSampleReader, StepsBackFromACheckpointNotFromTheStart) {
  test::TempDir dir;
  // 256 x 256 x 400 uint8 = 25 MiB decompressed: one checkpoint at 16 MiB.
  test::FileVolume v;
  v.dims = {256, 256, 400};
  v.bytes.resize(size_t(v.count()));
  for (size_t i = 0; i < v.bytes.size(); ++i) v.bytes[i] = std::byte((i * 7 + i / 4099) & 0xff);
  test::writeBinaryFile(dir.file("v.gz"), test::gzipString(test::encodeSamples(v, false)));
  DataDesc d;
  d.header = d.path = dir.file("v.gz");
  d.encoding = Encoding::Gzip;
  d.info.dims = v.dims;
  const GzipSampleReader r(d);
  const uint64_t slice = 256 * 256;
  std::vector<std::byte> out(slice * 8);
  r.readBox(Box3{{0, 0, 300}, {256, 256, 308}}, out.data());  // past the checkpoint
  EXPECT_EQ(std::memcmp(out.data(), v.bytes.data() + 300 * slice, out.size()), 0);
  const uint64_t before = r.bytesInflated();
  EXPECT_EQ(before, 308 * slice);
  r.readBox(Box3{{0, 0, 296}, {256, 256, 304}}, out.data());  // back by a ghost width
  EXPECT_EQ(std::memcmp(out.data(), v.bytes.data() + 296 * slice, out.size()), 0);
  EXPECT_EQ(r.restarts(), 1);
  // Resumed from the checkpoint at 16 MiB, not from byte 0.
  EXPECT_EQ(r.bytesInflated() - before, 304 * slice - r.checkpointInterval());
  r.readBox(Box3{{5, 7, 1}, {9, 8, 2}}, out.data());  // before the checkpoint: from the start
  for (int64_t x = 0; x < 4; ++x) EXPECT_EQ(out[size_t(x)], v.bytes[size_t(slice + 7 * 256 + 5 + uint64_t(x))]);
}

}  // namespace
}  // namespace clvr
