// Reading boxes of samples from a volume held in memory, so tests and tools
// can feed in-core data to the volume divider.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "io/region_reader.h"

namespace clvr {

/// A RegionReader over native-endian samples in memory (x fastest).
class MemoryRegionReader : public RegionReader {
 public:
  /// Takes `data` (info.bytes() bytes); throws InputError naming `name` if
  /// `info` is invalid or the size does not match.
  MemoryRegionReader(std::vector<std::byte> data, const VolumeInfo& info, std::string name = "memory volume");
  /// A view of `samples` (info.bytes() bytes), which the caller keeps alive
  /// and unchanged while the reader exists: nothing is copied (the Python
  /// module renders NumPy arrays this way).
  MemoryRegionReader(const std::byte* samples, const VolumeInfo& info, std::string name = "memory volume");

  const VolumeInfo& info() const override { return info_; }
  void readBox(const Box3& box, std::byte* out) const override;
  std::string describe() const override { return name_; }
  /// All samples of the volume (empty for a view: see samples()).
  const std::vector<std::byte>& data() const { return data_; }
  /// Where the samples are: data()'s buffer, or the viewed memory.
  const std::byte* samples() const { return view_ ? view_ : data_.data(); }

 private:
  std::vector<std::byte> data_;
  const std::byte* view_ = nullptr;  ///< set for a view
  VolumeInfo info_;
  std::string name_;
};

}  // namespace clvr
