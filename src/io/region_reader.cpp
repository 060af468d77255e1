// Out-of-line parts of RegionReader.
#include "io/region_reader.h"

#include "util/error.h"

namespace clvr {

RegionReader::~RegionReader() = default;

void checkBoxInVolume(const Box3& box, const VolumeInfo& v) {
  for (int a = 0; a < 3; ++a)
    CLVR_CHECK(box.lo[a] >= 0 && box.lo[a] < box.hi[a] && box.hi[a] <= v.dims[a], "axis ", a, ": [", box.lo[a],
               ", ", box.hi[a], ") in dims ", v.dims[a]);
}

}  // namespace clvr
