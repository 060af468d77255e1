// Reading boxes of samples from a raw volume file by positioned reads of each
// contiguous run, swapping bytes when the file is big-endian.
#pragma once

#include "io/file_io.h"
#include "io/raw_volume.h"
#include "io/region_reader.h"

namespace clvr {

/// A RegionReader over a raw file. readBox issues one pread per x-run, or
/// per slab / whole box when the box spans the volume's full rows; it never
/// maps the file, so reading does not grow the process's resident memory.
/// Opens the file read-only: the input is never modified.
class RawRegionReader : public RegionReader {
 public:
  /// Validates `desc` (validateRawFile) and opens the file.
  explicit RawRegionReader(RawDesc desc);

  const VolumeInfo& info() const override { return desc_.info; }
  void readBox(const Box3& box, std::byte* out) const override;
  std::string describe() const override;
  /// The description this reader was opened with.
  const RawDesc& desc() const { return desc_; }

 private:
  void readRun(uint64_t sample_index, uint64_t samples, std::byte* out) const;

  RawDesc desc_;
  File file_;
};

/// Reverses the bytes of each of `count` samples of `sample_bytes` (2 or 4) bytes in place.
void swapSampleBytes(std::byte* data, uint64_t count, int sample_bytes);

}  // namespace clvr
