// Boxes of samples from gzip- or zlib-compressed data (NRRD gzip encoding,
// .nii.gz, MetaImage CompressedData) with zlib. Compressed data cannot seek,
// so reads decompress sequentially: a forward cursor serves the divider's
// z-slab order, and a backward request resumes from the nearest saved
// decompressor state (a checkpoint) instead of from the start.
#pragma once

#include <zlib.h>

#include <memory>
#include <mutex>
#include <vector>

#include "io/file_io.h"
#include "io/sample_reader.h"

namespace clvr {

/// A SampleReader over gzip/zlib data (either header, detected by zlib;
/// concatenated gzip members are read as one stream). Every
/// `checkpointInterval()` decompressed bytes it keeps a copy of the inflate
/// state (~40 KiB: the 32 KiB window plus zlib's state), at most ~256 of them,
/// so a read that goes back costs at most one interval of decompression and
/// memory stays a small constant (<= ~11 MiB) whatever the volume's size.
/// Thread-safe: reads are serialised by a mutex.
class GzipSampleReader : public SampleReader {
 public:
  /// `d.offset` is where the compressed stream starts in d.path; `d.skip`
  /// decompressed bytes precede the first sample.
  explicit GzipSampleReader(const DataDesc& d);
  ~GzipSampleReader() override;

  const Index3& dims() const override { return d_.info.dims; }
  FileType type() const override { return d_.type; }
  std::string describe() const override;
  void readBox(const Box3& box, std::byte* out) const override;
  bool seekable() const override { return false; }
  uint64_t bytesDecoded() const override;
  std::vector<std::string> files() const override { return {d_.path}; }

  /// Decompressed bytes between checkpoints.
  uint64_t checkpointInterval() const { return interval_; }
  /// Decompressed bytes produced so far (all restarts included).
  uint64_t bytesInflated() const { return bytesDecoded(); }
  /// Times a read had to go back to a checkpoint or the start.
  int64_t restarts() const { return restarts_; }

 private:
  struct Checkpoint {
    uint64_t out_pos = 0;  // decompressed position the state is at
    uint64_t in_pos = 0;   // file offset of the next compressed byte it needs
    std::unique_ptr<z_stream> strm;
  };

  void restartAt(uint64_t pos) const;
  void produce(std::byte* dst, uint64_t n) const;
  void readAt(uint64_t pos, std::byte* dst, uint64_t n) const;
  void endStream() const;

  DataDesc d_;
  File file_;
  uint64_t total_ = 0;  // decompressed bytes the header promises (skip + samples)
  uint64_t interval_ = 0;
  mutable std::mutex mu_;
  mutable z_stream strm_{};
  mutable bool live_ = false;
  mutable uint64_t in_pos_ = 0, out_pos_ = 0, next_checkpoint_ = 0, inflated_ = 0;
  mutable int64_t restarts_ = 0;
  mutable std::vector<unsigned char> in_buf_, scratch_;
  mutable std::vector<Checkpoint> checkpoints_;
};

}  // namespace clvr
