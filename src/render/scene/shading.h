// What shading and iso mode add to a render (CONVENTIONS.md, "Shading and
// render modes"): the kernels' shading parameters for a lattice, the build
// defines that select them, and the checks they need of the data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/scene/render_settings.h"
#include "shared/shading.h"
#include "store/brick_source.h"

namespace clvr {

/// The kernels' shading parameters for the lattice `v` (a pyramid level has
/// its own spacing and box): material, iso value and iso colour (the
/// transfer function's colour at --iso unless --iso-color is given).
ClvrShade shadeParams(const RenderSettings& s, const VolumeInfo& v);

/// Whether rays read the gradient (shading on, or iso mode, which always
/// shades its hit).
bool readsGradient(const RenderSettings& s);

/// Build options of the ray casters for `s`: " -DCLVR_SHADING" and/or
/// " -DCLVR_MODE_ISO", or "" (the unshaded composite kernel is unchanged).
std::string shadingDefines(const RenderSettings& s);

/// Throws InputError when a level of `levels` stores fewer than the 2 ghost
/// voxels the gradient's stencil reads across a block face (a store
/// converted with --ghost 0 or 1), naming the source.
void checkGhostsForGradient(const RenderSettings& s, const std::vector<const BrickSource*>& levels);

/// Iso mode's lossless brick culling: whether no isosurface hit can lie in
/// brick `b`'s core. A hit in the core lies between two samples within 0.99
/// voxel of it, whose corners all lie in the brick's data box (1 ghost below,
/// 2 above), and the interpolant never leaves the range of its corners, so a
/// brick whose recorded range (ghosts included) excludes `iso` has none.
bool brickExcludesIso(const BrickInfo& b, double iso);
/// The bricks of `src` that hold no isosurface hit of `iso` when blocks may
/// be drawn from pyramid levels up to `coarsest_level` (1 per brick; level
/// 0: brickExcludesIso). A level-l sample is a tent average of level-0
/// voxels within 2^l - 1 of it (CONVENTIONS.md, "Pyramid levels"), and a
/// segment a brick owns at level l interpolates level-l voxels within 2^l
/// of its core, one step (under a voxel) in front of it: every value it
/// meets lies in the range of the level-0 voxels within 2^(l+1) of the
/// core. So a brick is culled when the union of the recorded ranges of the
/// bricks within that reach (itself included) excludes `iso`; a brick
/// without a range in reach keeps it.
std::vector<uint8_t> isoExcludedBricks(const BrickSource& src, double iso, int coarsest_level);
/// The same test for a value range [lo, hi] (a macro-cell's; lo > hi: no
/// value at all, which excludes every iso value).
bool rangeExcludesIso(float lo, float hi, double iso);

/// The largest step iso mode allows for `spacing`: 0.99 * min(spacing), so a
/// segment never leaves its owner's ghost voxels.
double maxIsoStep(const glm::dvec3& spacing);
/// Throws InputError (naming --step) when iso mode's step exceeds maxIsoStep.
void checkIsoStep(const RenderSettings& s, const glm::dvec3& spacing);

}  // namespace clvr
