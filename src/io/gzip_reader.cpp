// Sequential zlib decompression with checkpoints, serving boxes of samples.
#include "io/gzip_reader.h"

#include <algorithm>

#include "util/error.h"

namespace clvr {

static constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
static constexpr size_t kInBuf = 256 << 10;
static constexpr size_t kScratch = 256 << 10;
static constexpr uint64_t kMinInterval = 16ull << 20;
static constexpr uint64_t kMaxCheckpoints = 256;

GzipSampleReader::GzipSampleReader(const DataDesc& d) : d_(d), file_(File::openRead(d.path)) {
  total_ = d_.skip + uint64_t(d_.info.voxelCount()) * uint64_t(fileTypeBytes(d_.type));
  interval_ = std::max(kMinInterval, total_ / kMaxCheckpoints + 1);
  in_buf_.resize(kInBuf);
  scratch_.resize(kScratch);
}

GzipSampleReader::~GzipSampleReader() {
  endStream();
  for (auto& c : checkpoints_) inflateEnd(c.strm.get());
}

uint64_t GzipSampleReader::bytesDecoded() const {
  std::lock_guard<std::mutex> lock(mu_);
  return inflated_;
}

std::string GzipSampleReader::describe() const { return fmt("gzip data of '", d_.path, "'"); }

void GzipSampleReader::endStream() const {
  if (live_) inflateEnd(&strm_);
  live_ = false;
}

void GzipSampleReader::restartAt(uint64_t pos) const {
  if (live_ || inflated_ > 0) ++restarts_;
  endStream();
  const Checkpoint* best = nullptr;
  for (const auto& c : checkpoints_)
    if (c.out_pos <= pos) best = &c;  // checkpoints are in increasing order
  strm_ = z_stream{};
  if (best) {
    if (inflateCopy(&strm_, best->strm.get()) != Z_OK) throw std::bad_alloc();
    in_pos_ = best->in_pos;
    out_pos_ = best->out_pos;
  } else {
    // 15 + 32: a 32 KiB window and automatic gzip or zlib header detection.
    if (inflateInit2(&strm_, 15 + 32) != Z_OK) throw std::bad_alloc();
    in_pos_ = d_.offset;
    out_pos_ = 0;
  }
  strm_.next_in = nullptr;
  strm_.avail_in = 0;
  live_ = true;
  next_checkpoint_ = (out_pos_ / interval_ + 1) * interval_;
}

void GzipSampleReader::produce(std::byte* dst, uint64_t n) const {
  while (n > 0) {
    if (strm_.avail_in == 0) {
      const uint64_t got = file_.readAt(in_pos_, in_buf_.data(), in_buf_.size());
      if (got == 0)
        throw InputError(fmt(d_.path, ": compressed data ends after ", out_pos_, " of ", total_,
                             " decompressed bytes (truncated file, or sizes in ", d_.header, " too large)"));
      in_pos_ += got;
      strm_.next_in = in_buf_.data();
      strm_.avail_in = uInt(got);
    }
    const uInt want = uInt(std::min<uint64_t>(n, 1u << 30));
    strm_.next_out = reinterpret_cast<Bytef*>(dst);
    strm_.avail_out = want;
    const int rc = inflate(&strm_, Z_NO_FLUSH);
    const uint64_t made = want - strm_.avail_out;
    out_pos_ += made;
    inflated_ += made;
    dst += made;
    n -= made;
    if (rc == Z_STREAM_END) {
      if (n == 0) break;
      // Another gzip member may follow (concatenated .gz files are one stream).
      if (strm_.avail_in == 0 && file_.readAt(in_pos_, in_buf_.data(), 1) == 0)
        throw InputError(fmt(d_.path, ": compressed data ends after ", out_pos_, " of ", total_,
                             " decompressed bytes (sizes in ", d_.header, " larger than the data)"));
      if (inflateReset(&strm_) != Z_OK) throw InputError(fmt(d_.path, ": cannot restart gzip decoding"));
      continue;
    }
    if (rc == Z_NEED_DICT || rc == Z_DATA_ERROR)
      throw InputError(fmt(d_.path, ": corrupt compressed data near byte ", in_pos_ - strm_.avail_in, " (zlib: ",
                           strm_.msg ? strm_.msg : "invalid data", ")"));
    if (rc == Z_MEM_ERROR) throw std::bad_alloc();
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      throw InputError(fmt(d_.path, ": gzip decoding failed (zlib error ", rc, ")"));
    if (out_pos_ >= next_checkpoint_ && checkpoints_.size() < kMaxCheckpoints + 1) {
      Checkpoint c;
      c.strm = std::make_unique<z_stream>();
      *c.strm = z_stream{};
      if (inflateCopy(c.strm.get(), &strm_) != Z_OK) throw std::bad_alloc();
      c.out_pos = out_pos_;
      c.in_pos = in_pos_ - strm_.avail_in;
      checkpoints_.push_back(std::move(c));
      next_checkpoint_ = (out_pos_ / interval_ + 1) * interval_;
    }
  }
}

void GzipSampleReader::readAt(uint64_t pos, std::byte* dst, uint64_t n) const {
  if (!live_ || pos < out_pos_) restartAt(pos);
  while (out_pos_ < pos)
    produce(reinterpret_cast<std::byte*>(scratch_.data()), std::min<uint64_t>(scratch_.size(), pos - out_pos_));
  produce(dst, n);
}

void GzipSampleReader::readBox(const Box3& box, std::byte* out) const {
  checkBoxInVolume(box, d_.info);
  const uint64_t s = uint64_t(fileTypeBytes(d_.type));
  std::lock_guard<std::mutex> lock(mu_);
  try {
    forEachRun(d_.info.dims, box,
               [&](uint64_t index, uint64_t at, uint64_t n) { readAt(d_.skip + index * s, out + at * s, n * s); });
  } catch (...) {
    endStream();  // a failed stream is restarted by the next read
    throw;
  }
  if (d_.big_endian != kHostBigEndian) swapBytesInPlace(out, uint64_t(box.count()), int(s));
}

}  // namespace clvr
