// The C++ in-core reference renderer: no OpenCL, the whole volume in memory,
// and the same sampling, ownership and classification functions as the
// kernels (kernels/shared/sampling.h). It is the oracle the tests and
// `clvr render --reference` compare the device path with.
#pragma once

#include <vector>

#include "render/image.h"
#include "render/scene/render_settings.h"
#include "render/render_stats.h"
#include "store/brick_source.h"

namespace clvr {

/// The volume's samples as floats in data units, x fastest (reads every brick).
std::vector<float> readWholeVolume(const BrickSource& src, uint64_t host_mem, RenderStats* stats = nullptr);

/// Renders `volume` (dims/spacing of `info`) with the reference renderer.
ImageRGBA renderReference(const std::vector<float>& volume, const VolumeInfo& info, const RenderSettings& settings,
                          RenderStats* stats = nullptr);

/// Reads the whole of `src` and renders it with the reference renderer.
ImageRGBA renderReference(const BrickSource& src, const RenderSettings& settings, RenderStats* stats = nullptr);

}  // namespace clvr
