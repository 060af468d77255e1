// Block assembly from brick cores.
#include "cache/block_assembly.h"

#include "io/box_copy.h"
#include "io/region_reader.h"
#include "util/error.h"

namespace clvr {

namespace {

// Copies `region` of brick `index` into `out` (dense over out_box): filled
// with its one value when the brick is constant (1 returned), else read
// through the cache (0).
int64_t copyBrick(BrickCache& cache, const BrickSource& src, int64_t index, std::byte* out, const Box3& out_box,
                  const Box3& region) {
  const BrickInfo& b = src.brick(index);
  const DType t = src.info().dtype;
  if (isConstantBrick(b, t)) {
    std::byte value[8];
    constantBrickSample(b, t, value);
    fillBox(out, out_box, region, value, dtypeBytes(t));
    return 1;
  }
  const BrickCache::Brick data = cache.get(index);
  copyBox(data->data(), b.data, out, out_box, region, dtypeBytes(t));
  return 0;
}

}  // namespace

int64_t assembleBlock(BrickCache& cache, const BrickSource& src, const Box3& data_box, std::byte* out) {
  CLVR_CHECK(&cache.source() == &src, "the cache reads ", cache.source().describe(), ", not ", src.describe());
  checkBoxInVolume(data_box, src.info());
  const int64_t B = src.brickSize();
  int64_t filled = 0;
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
        filled += copyBrick(cache, src, index, out, data_box, intersect(data_box, b.core));
      }
  return filled;
}

int64_t assembleBlockFromBricks(BrickCache& cache, const BrickSource& src, const Box3& bricks, const Box3& data_box,
                                std::byte* out) {
  CLVR_CHECK(&cache.source() == &src, "the cache reads ", cache.source().describe(), ", not ", src.describe());
  checkBoxInVolume(data_box, src.info());
  int64_t filled = 0;
  Box3 reach;  // the union of the bricks' data boxes
  for (int a = 0; a < 3; ++a) {
    reach.lo[a] = src.brick(src.brickIndex(bricks.lo)).data.lo[a];
    Index3 last{bricks.hi[0] - 1, bricks.hi[1] - 1, bricks.hi[2] - 1};
    reach.hi[a] = src.brick(src.brickIndex(last)).data.hi[a];
  }
  CLVR_CHECK(intersect(reach, data_box) == data_box, "data box outside the bricks' data boxes");
  if (const std::byte* all = src.residentSamples()) {
    // The whole volume in memory: the data box in one pass, in rows of its
    // own width, where brick by brick it took two copies (into the cache,
    // then out) in rows of a brick's: 1.2 ms against 10 ms for a block of
    // 226^3 uint8 from 32^3 bricks. The bricks count as the cache would
    // count them: constant ones filled (their one value is what is copied),
    // the others read.
    for (int64_t bz = bricks.lo[2]; bz < bricks.hi[2]; ++bz)
      for (int64_t by = bricks.lo[1]; by < bricks.hi[1]; ++by)
        for (int64_t bx = bricks.lo[0]; bx < bricks.hi[0]; ++bx) {
          const BrickInfo& b = src.brick(src.brickIndex({bx, by, bz}));
          if (isConstantBrick(b, src.info().dtype))
            ++filled;
          else
            cache.countResidentCopy(b.bytes);
        }
    copyBox(all, Box3{{0, 0, 0}, src.info().dims}, out, data_box, data_box, dtypeBytes(src.info().dtype));
    return filled;
  }
  for (int64_t bz = bricks.lo[2]; bz < bricks.hi[2]; ++bz)
    for (int64_t by = bricks.lo[1]; by < bricks.hi[1]; ++by)
      for (int64_t bx = bricks.lo[0]; bx < bricks.hi[0]; ++bx) {
        const int64_t index = src.brickIndex({bx, by, bz});
        const BrickInfo& b = src.brick(index);
        filled += copyBrick(cache, src, index, out, data_box, intersect(data_box, b.data));
      }
  return filled;
}

}  // namespace clvr
