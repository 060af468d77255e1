// The host's view of the structs shared with the kernels
// (kernels/shared/types.h), with their sizes and offsets pinned: the
// layout_probe kernel reports the device's, and a test compares the two.
#pragma once

#include <cstddef>

#include "shared/shading.h"
#include "shared/types.h"

namespace clvr {

static_assert(sizeof(clvr_float4) == 16 && alignof(clvr_float4) == 16, "clvr_float4 must match float4");
static_assert(sizeof(clvr_int4) == 16 && alignof(clvr_int4) == 16, "clvr_int4 must match int4");
static_assert(sizeof(ClvrCamera) == 112, "ClvrCamera layout changed: update the kernels and layout_probe");
static_assert(offsetof(ClvrCamera, width) == 96, "ClvrCamera.width offset");
static_assert(sizeof(ClvrBlock) == 176, "ClvrBlock layout changed: update the kernels and layout_probe");
static_assert(offsetof(ClvrBlock, step) == 128, "ClvrBlock.step offset");
static_assert(sizeof(ClvrShade) == 80, "ClvrShade layout changed: update the kernels and layout_probe");
static_assert(offsetof(ClvrShade, iso) == 64, "ClvrShade.iso offset");

/// The layout the host compiled, in layout_probe.cl's order.
inline constexpr unsigned kHostLayout[] = {
    unsigned(sizeof(ClvrCamera)),          unsigned(offsetof(ClvrCamera, inv_spacing)),
    unsigned(offsetof(ClvrCamera, width)), unsigned(offsetof(ClvrCamera, ortho)),
    unsigned(sizeof(ClvrBlock)),           unsigned(offsetof(ClvrBlock, footprint)),
    unsigned(offsetof(ClvrBlock, step)),   unsigned(offsetof(ClvrBlock, tf_size)),
    unsigned(offsetof(ClvrBlock, ert)),        unsigned(offsetof(ClvrBlock, macro_dims)),
    unsigned(offsetof(ClvrBlock, leaf)),
    unsigned(sizeof(ClvrShade)),           unsigned(offsetof(ClvrShade, iso_rgb)),
    unsigned(offsetof(ClvrShade, iso)),
};

}  // namespace clvr
