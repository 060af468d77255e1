// Raw sample readers and the factory that picks raw or gzip by encoding.
#include "io/sample_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>

#include "io/converting_reader.h"
#include "io/file_io.h"
#include "io/gzip_reader.h"
#include "util/error.h"

namespace clvr {

static constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

SampleReader::~SampleReader() = default;

void swapBytesInPlace(std::byte* data, uint64_t count, int sample_bytes) {
  CLVR_CHECK(sample_bytes == 1 || sample_bytes == 2 || sample_bytes == 4 || sample_bytes == 8, sample_bytes);
  if (sample_bytes == 1) return;
  for (uint64_t i = 0; i < count; ++i) {
    std::byte* p = data + i * uint64_t(sample_bytes);
    std::reverse(p, p + sample_bytes);
  }
}

namespace {

// Positioned reads of each contiguous run, as RawRegionReader does, for any file type.
class RawSampleReader : public SampleReader {
 public:
  explicit RawSampleReader(const DataDesc& d) : d_(d), file_(File::openRead(d.path)) {}
  const Index3& dims() const override { return d_.info.dims; }
  FileType type() const override { return d_.type; }
  std::string describe() const override { return fmt("data file '", d_.path, "'"); }
  uint64_t bytesDecoded() const override { return read_.load(); }
  std::vector<std::string> files() const override { return {d_.path}; }
  void readBox(const Box3& box, std::byte* out) const override {
    checkBoxInVolume(box, d_.info);
    const uint64_t s = uint64_t(fileTypeBytes(d_.type));
    forEachRun(d_.info.dims, box, [&](uint64_t index, uint64_t at, uint64_t n) {
      const uint64_t offset = d_.offset + index * s;
      const uint64_t got = file_.readAt(offset, out + at * s, n * s);
      read_ += got;
      if (got != n * s)
        throw InputError(fmt(d_.path, ": file ended at byte ", offset + got, " while reading ", n * s,
                             " bytes at offset ", offset, " (was it truncated after it was opened?)"));
    });
    if (d_.big_endian != kHostBigEndian) swapBytesInPlace(out, uint64_t(box.count()), int(s));
  }

 private:
  DataDesc d_;
  File file_;
  mutable std::atomic<uint64_t> read_{0};
};

}  // namespace

std::unique_ptr<SampleReader> openSampleReader(const DataDesc& d) {
  validateVolumeInfo(d.info, d.header);
  struct stat st {};
  if (::stat(d.path.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(fmt(d.path, ": cannot access the data file named by ", d.header, ": ", errnoText(err)));
  }
  if (!S_ISREG(st.st_mode)) throw InputError(fmt(d.path, ": not a regular file (expected volume data)"));
  const uint64_t size = uint64_t(st.st_size);
  if (d.offset > size)
    throw InputError(fmt(d.header, ": data starts at byte ", d.offset, " but ", d.path, " is only ", size,
                         " bytes"));
  if (d.encoding == Encoding::Gzip) return std::make_unique<GzipSampleReader>(d);
  // dims are < 2^24 each and the product < 2^50 (validateVolumeInfo): no overflow.
  const uint64_t need = d.offset + uint64_t(d.info.voxelCount()) * uint64_t(fileTypeBytes(d.type));
  if (size < need) {
    const Index3& n = d.info.dims;
    throw InputError(fmt(d.path, ": file is ", size, " bytes, but ", n[0], "x", n[1], "x", n[2], " ",
                         fileTypeName(d.type), " after a ", d.offset, "-byte header needs ", need,
                         (d.header != d.path ? " (sizes from " + d.header + ")" : std::string())));
  }
  return std::make_unique<RawSampleReader>(d);
}

std::unique_ptr<RegionReader> openDataDesc(const DataDesc& d) {
  const DataDesc checked = d;
  auto samples = openSampleReader(checked);
  return std::make_unique<ConvertingReader>(std::move(samples), checked.info, checked.slope, checked.inter,
                                            checked.header);
}

}  // namespace clvr
