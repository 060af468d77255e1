// Block assembly from brick cores.
#include "cache/block_assembly.h"

#include "io/box_copy.h"
#include "io/region_reader.h"
#include "util/error.h"

namespace clvr {

void assembleBlock(BrickCache& cache, const BrickSource& src, const Box3& data_box, std::byte* out) {
  CLVR_CHECK(&cache.source() == &src, "the cache reads ", cache.source().describe(), ", not ", src.describe());
  checkBoxInVolume(data_box, src.info());
  const int64_t B = src.brickSize();
  const int s = dtypeBytes(src.info().dtype);
  // Bricks whose cores meet data_box: indices lo/B .. (hi-1)/B on each axis.
  Index3 b0, b1;
  for (int a = 0; a < 3; ++a) {
    b0[a] = data_box.lo[a] / B;
    b1[a] = (data_box.hi[a] - 1) / B + 1;
  }
  for (int64_t bz = b0[2]; bz < b1[2]; ++bz)
    for (int64_t by = b0[1]; by < b1[1]; ++by)
      for (int64_t bx = b0[0]; bx < b1[0]; ++bx) {
        const int64_t index = src.brickIndex({bx, by, bz});
        const BrickInfo& b = src.brick(index);
        const BrickCache::Brick data = cache.get(index);
        copyBox(data->data(), b.data, out, data_box, intersect(data_box, b.core), s);
      }
}

void assembleBlockFromBricks(BrickCache& cache, const BrickSource& src, const Box3& bricks, const Box3& data_box,
                             std::byte* out) {
  CLVR_CHECK(&cache.source() == &src, "the cache reads ", cache.source().describe(), ", not ", src.describe());
  checkBoxInVolume(data_box, src.info());
  const int s = dtypeBytes(src.info().dtype);
  Box3 reach;  // the union of the bricks' data boxes
  for (int a = 0; a < 3; ++a) {
    reach.lo[a] = src.brick(src.brickIndex(bricks.lo)).data.lo[a];
    Index3 last{bricks.hi[0] - 1, bricks.hi[1] - 1, bricks.hi[2] - 1};
    reach.hi[a] = src.brick(src.brickIndex(last)).data.hi[a];
  }
  CLVR_CHECK(intersect(reach, data_box) == data_box, "data box outside the bricks' data boxes");
  for (int64_t bz = bricks.lo[2]; bz < bricks.hi[2]; ++bz)
    for (int64_t by = bricks.lo[1]; by < bricks.hi[1]; ++by)
      for (int64_t bx = bricks.lo[0]; bx < bricks.hi[0]; ++bx) {
        const int64_t index = src.brickIndex({bx, by, bz});
        const BrickInfo& b = src.brick(index);
        const BrickCache::Brick data = cache.get(index);
        copyBox(data->data(), b.data, out, data_box, intersect(data_box, b.data), s);
      }
}

}  // namespace clvr
