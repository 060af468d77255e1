// The projection modes (--mode mip|minip|average; ../shared/CONVENTIONS.md,
// "Shading and render modes") as the host sees them: which modes they are,
// their kernel mode number, the settings they refuse, and the value bound of
// a block that their lossless culling compares with the frame.
#pragma once

#include "render/scene/render_settings.h"
#include "store/brick_source.h"

namespace clvr {

/// Whether `m` is mip, minip or average.
bool isProjection(RenderMode m);
/// The kernels' PROJECT_MODE (kernels/shared/projection.h): CLVR_PROJECT_MIP,
/// _MINIP or _AVERAGE.
int projectionKernelMode(RenderMode m);
/// "mip", "minip" or "average".
const char* projectionName(RenderMode m);
/// Throws InputError for settings a projection mode cannot honour:
/// --classify preintegrated (a segment has no single value to take the
/// maximum of) and --shading (the pixel is a value's colour; there is no
/// sample colour to shade). Nothing for other modes.
void checkProjectionSettings(const RenderSettings& s);

/// The value bound a projection compares a block with before reading it:
/// the largest value any sample can take in the block (mip), the smallest
/// (minip), from the value ranges (ghosts included) of the bricks of `src`
/// whose cores meet `bases`, the block's trilinear base voxels (their ghosts
/// hold each base's +1 neighbour). +Inf (mip, average) or -Inf (minip) when
/// a brick's range is unknown, and always for average: nothing can be culled
/// by value then. NaN when every such brick is recorded as all NaN
/// (BrickSource::rangesRecorded): the block takes no sample at all.
float projectionBound(RenderMode m, const BrickSource& src, const Box3& bases);
/// The bound that culls nothing: +Inf (mip, average) or -Inf (minip).
float projectionNoBound(RenderMode m);

}  // namespace clvr
