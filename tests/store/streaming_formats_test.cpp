// Conversion of a compressed input streams too: a gzip NRRD 12x larger than
// the --mem budget converts within the budget plus a small constant (the
// decompressor's buffers and checkpoints are bounded, gzip_reader.h).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>

#include "io/open_volume.h"
#include "store/store_source.h"
#include "store/volume_divider.h"
#include "support/format_files.h"
#include "support/sanitizers.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

TEST(StreamingFormats, GzipNrrdPeakMemoryStaysWithinTheBudgetPlusASmallConstant) {
  if (test::underAddressSanitizer()) GTEST_SKIP() << "ASan's shadow memory makes peak RSS meaningless";
  test::TempDir dir;
  const int64_t nx = 512, ny = 512, nz = 384;  // 192 MiB of uint16
  const uint64_t mem = 16ull << 20, bound = mem + (48ull << 20);
  ASSERT_GT(uint64_t(nx * ny * nz * 2), bound);
  const auto pattern = [](int64_t x, int64_t y, int64_t z) { return uint16_t(x * 3 + y * 5 + z * 7); };
  {
    // Header, then a gzip member appended slice by slice, so the parent stays small.
    test::writeBinaryFile(dir.file("big.nrrd"), "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 512 512 384\n"
                                                "encoding: gzip\nendian: little\n\n");
    gzFile gz = gzopen(dir.file("big.nrrd").c_str(), "ab1");
    ASSERT_TRUE(gz);
    std::vector<uint16_t> slice(size_t(nx * ny));
    for (int64_t z = 0; z < nz; ++z) {
      for (int64_t y = 0; y < ny; ++y)
        for (int64_t x = 0; x < nx; ++x) slice[size_t(y * nx + x)] = pattern(x, y, z);
      ASSERT_EQ(gzwrite(gz, slice.data(), unsigned(slice.size() * 2)), int(slice.size() * 2));
    }
    ASSERT_EQ(gzclose(gz), Z_OK);
  }
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int rc = 1;
    try {
      const auto in = openVolume(dir.file("big.nrrd"), RawFlags{});
      convertToStore(*in, dir.file("big.store"), ConvertOptions{64, 2, mem});
      rc = 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
    }
    ::_exit(rc);
  }
  int status = 0;
  rusage ru{};
  ASSERT_EQ(::wait4(pid, &status, 0, &ru), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const uint64_t rss = uint64_t(ru.ru_maxrss) * 1024;
  std::printf("convert of a 192 MiB gzip NRRD (%.1f MiB compressed) with a 16 MiB budget: peak RSS %.1f MiB\n",
              double(std::filesystem::file_size(dir.file("big.nrrd"))) / (1 << 20), double(rss) / (1 << 20));
  RecordProperty("peak_rss_bytes", std::to_string(rss));
  EXPECT_LT(rss, bound);
  const StoreSource store(dir.file("big.store"));
  std::vector<std::byte> got;
  for (int64_t i : {int64_t(0), int64_t(77), store.brickCount() - 1}) {
    const BrickInfo& b = store.brick(i);
    store.readBrick(i, got);
    const auto* s = reinterpret_cast<const uint16_t*>(got.data());
    size_t k = 0;
    for (int64_t z = b.data.lo[2]; z < b.data.hi[2]; ++z)
      for (int64_t y = b.data.lo[1]; y < b.data.hi[1]; ++y)
        for (int64_t x = b.data.lo[0]; x < b.data.hi[0]; ++x, ++k) ASSERT_EQ(s[k], pattern(x, y, z)) << i;
  }
}

}  // namespace
}  // namespace clvr
