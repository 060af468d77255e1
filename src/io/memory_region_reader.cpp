// Box reads from an in-memory volume.
#include "io/memory_region_reader.h"

#include <utility>

#include "io/box_copy.h"
#include "util/error.h"

namespace clvr {

MemoryRegionReader::MemoryRegionReader(std::vector<std::byte> data, const VolumeInfo& info, std::string name)
    : data_(std::move(data)), info_(info), name_(std::move(name)) {
  validateVolumeInfo(info_, name_);
  if (data_.size() != info_.bytes())
    throw InputError(fmt(name_, ": buffer is ", data_.size(), " bytes, but ", info_.dims[0], "x", info_.dims[1], "x",
                         info_.dims[2], " ", dtypeName(info_.dtype), " needs ", info_.bytes()));
}

MemoryRegionReader::MemoryRegionReader(const std::byte* samples, const VolumeInfo& info, std::string name)
    : view_(samples), info_(info), name_(std::move(name)) {
  validateVolumeInfo(info_, name_);
  CLVR_CHECK(view_ != nullptr);
}

void MemoryRegionReader::readBox(const Box3& box, std::byte* out) const {
  checkBoxInVolume(box, info_);
  const Box3 all{{0, 0, 0}, info_.dims};
  copyBox(samples(), all, out, box, box, dtypeBytes(info_.dtype));
}

}  // namespace clvr
