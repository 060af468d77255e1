// Copying a sub-box of samples between two dense arrays laid out x fastest,
// the one operation behind cutting bricks from tiles and assembling blocks
// from bricks (or filling one from a brick that holds a single value).
#pragma once

#include <cstddef>

#include "io/volume_info.h"

namespace clvr {

/// Copies the samples of `region` from `src` (dense over `src_box`) to `dst`
/// (dense over `dst_box`); `region` must lie inside both boxes. One memcpy per
/// x-run, or per whole slab when both boxes span the region's x and y.
void copyBox(const std::byte* src, const Box3& src_box, std::byte* dst, const Box3& dst_box, const Box3& region,
             int sample_bytes);

/// Writes the one sample `value` (sample_bytes long) to every sample of
/// `region` in `dst` (dense over `dst_box`); `region` must lie inside dst_box.
/// What copyBox does for a brick that holds one value, without the brick.
void fillBox(std::byte* dst, const Box3& dst_box, const Box3& region, const std::byte* value, int sample_bytes);

}  // namespace clvr
