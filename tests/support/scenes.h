// Test volumes and settings shared by the renderer tests: analytic fields as
// in-memory brick sources, and a budget helper that forces a partition.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cl/device_context.h"
#include "render/opencl/cl_renderer.h"
#include "store/memory_source.h"

namespace clvr::test {

/// One level of an 8-bit image: the tests' bound for an out-of-core render
/// against the C++ reference.
constexpr float kOneLevel = 1.0f / 255.0f;

/// An n^3 volume of the named field ("smooth", "marschner-lobb", "demo") as
/// an in-memory source with bricks of `brick` samples and ghost 2.
std::unique_ptr<MemorySource> fieldVolume(const std::string& field, int64_t n, DType dtype, int64_t brick);

/// A volume of `dims` whose sample (i, j, k) is value(i, j, k) in data units
/// (stored as `dtype`: rounded and clamped to its range for integers), as an
/// in-memory source with bricks of `brick` samples and ghost 2.
std::unique_ptr<MemorySource> indexVolume(const Index3& dims, DType dtype, int64_t brick,
                                          const std::function<double(int64_t, int64_t, int64_t)>& value,
                                          const glm::dvec3& spacing = {1, 1, 1});

/// A look-at camera; `ortho` > 0 selects a parallel projection of that half height.
CameraSpec lookAt(glm::dvec3 eye, glm::dvec3 center, glm::dvec3 up, double fov = 30.0, double ortho = 0.0);
/// An orbit camera (--orbit AZ,EL,DIST); ortho > 0 makes it parallel with that half height.
CameraSpec orbit(double az, double el, double dist = 3.0, double ortho = 0.0);

/// Settings for a w x h image with a transfer function spanning [vlo, vhi].
RenderSettings baseSettings(int w, int h, double vlo = 0.0, double vhi = 255.0);

/// The device budget that leaves `block_bytes` for blocks (data and
/// macro-cells) after the fixed buffers of `s` (so the partition must cut
/// blocks of at most about that size).
uint64_t budgetForBlocks(const BrickSource& src, const RenderSettings& s, uint64_t block_bytes);

/// A render of `s` on the test device and the same with culling off
/// (--no-cull), with their stats: what culling tests compare.
struct CulledAndNot {
  ImageRGBA culled, unculled;
  RenderStats culled_stats, unculled_stats;
};
CulledAndNot renderCulledAndNot(const BrickSource& src, const RenderSettings& s);

/// Renders on the test device and checks the result against the reference:
/// returns the largest channel difference and fills `stats`.
float renderAndCompare(const BrickSource& src, const RenderSettings& s, RenderStats* stats,
                       const ImageRGBA* reference = nullptr);

/// The least-squares slope of log(err) against log(step): the measured order
/// of convergence.
double fittedOrder(const std::vector<double>& steps, const std::vector<double>& errors);

/// Mean alpha of an image (a test on a black image proves nothing).
double meanAlpha(const ImageRGBA& img);

}  // namespace clvr::test
