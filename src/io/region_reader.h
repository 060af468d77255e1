// The source the volume divider reads from: any volume file that can deliver
// an axis-aligned box of samples. Raw files implement it today; NRRD, NIfTI
// and other formats add readers of their own without touching the divider.
#pragma once

#include <cstddef>
#include <string>

#include "io/volume_info.h"

namespace clvr {

class SampleReader;

/// Reads boxes of samples from one volume.
class RegionReader {
 public:
  virtual ~RegionReader();

  /// The volume's grid and sample type.
  virtual const VolumeInfo& info() const = 0;
  /// Writes the samples of `box` (non-empty, inside [0, dims)) to `out`,
  /// x fastest, then y, then z, as native-endian samples of info().dtype;
  /// `out` holds box.count() * dtypeBytes(info().dtype) bytes.
  virtual void readBox(const Box3& box, std::byte* out) const = 0;
  /// What this reader reads, for messages ("raw file 'x.raw'").
  virtual std::string describe() const = 0;
  /// The file reader underneath, for readers of input files (openVolume);
  /// nullptr for data that is not a file's (memory, procedural, stores).
  virtual const SampleReader* sampleReader() const { return nullptr; }
};

/// Throws std::logic_error (a bug in the caller) unless `box` is non-empty and inside `v`.
void checkBoxInVolume(const Box3& box, const VolumeInfo& v);

}  // namespace clvr
