// Everything one render needs besides the data: image size, camera,
// classification, sampling and budgets, as filled by the CLI or a test.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "cl/residency.h"
#include "partition/cost_model.h"
#include "render/scene/camera.h"
#include "render/opencl/kernel_variant.h"
#include "render/scene/transfer_function.h"
#include "util/progress.h"

namespace clvr {

enum class StorageChoice { Auto, Image, Buffer };
/// How image-stored blocks are interpolated: the image sampler's hardware
/// trilinear (the design on GPUs), or nearest fetches and float trilinear in
/// the kernel (exact everywhere). Buffers always use the latter.
enum class Filter { Hardware, Manual };
/// How a sample is classified: the transfer function at the sample's value
/// (post-classification), or pre-integrated over the segment to the next
/// sample (src/render/preintegration.h).
enum class Classify { Post, Preintegrated };
/// What a ray computes (../shared/CONVENTIONS.md, "Shading and render
/// modes"): emission-absorption compositing, the maximum, minimum or mean
/// sample value, or the first isosurface hit.
enum class RenderMode { Composite, Mip, Minip, Average, Iso };
/// Blinn-Phong coefficients; the defaults are VTK's vtkVolumeProperty.
struct Material {
  float ka = 0.1f, kd = 0.7f, ks = 0.2f, p = 10.0f;
};

struct RenderSettings {
  int width = 512, height = 512;
  CameraSpec camera;
  TransferFunction tf;
  double step = 0.0;           ///< world units; 0 = 0.5 * min(spacing)
  float ert = 1.0f;            ///< early ray termination opacity (1: only when opaque)
  uint64_t device_mem = 0;     ///< 0 = half of CL_DEVICE_GLOBAL_MEM_SIZE
  uint64_t host_mem = 1ull << 30;
  StorageChoice storage = StorageChoice::Auto;
  Filter filter = Filter::Hardware;
  /// The ray caster (render/kernel_variant.h): auto picks the CPU variant on
  /// CPU devices.
  KernelChoice kernel = KernelChoice::Auto;
  glm::dvec3 background{0.0, 0.0, 0.0};
  int tf_table_size = 4096;
  /// Skip what cannot show: blocks the transfer function makes empty, blocks
  /// off screen, blocks behind opaque pixels, and empty macro-cells inside
  /// blocks. All of it is lossless; false renders everything (for tests).
  bool cull = true;
  /// The partition: "semi" (the cost-model BSP), or for comparison
  /// "uniform:EDGE" or "octree" (partition/alternatives.h).
  std::string partition = "semi";
  /// The cost model's per-block cost in seconds; 0 measures it on the device
  /// (tests fix it, so that their partitions do not depend on machine load):
  /// a fixed block cost alone gives the view-independent model of blocks and
  /// bytes.
  double block_cost_s = 0.0;
  /// A fixed cost model (every term), instead of the one measured on the
  /// device (render/cost_calibration.h); for tests and benchmarks.
  std::optional<CostModel> cost;
  /// Pyramid level for every block, or -1 (auto): per block the coarsest
  /// level whose voxel projects to at most lod_pixels pixels.
  int lod = 0;
  /// Leave out a block whose bricks fail their checksum (counted as culled
  /// "corrupt", and named in RenderStats::warnings) instead of stopping.
  bool skip_corrupt = false;
  double lod_pixels = 1.0;
  Classify classify = Classify::Post;
  RenderMode mode = RenderMode::Composite;
  /// Gradient-shaded Blinn-Phong with a headlight (--shading, --material).
  bool shading = false;
  Material material;
  /// --iso V for RenderMode::Iso (NaN when not given).
  double iso = std::numeric_limits<double>::quiet_NaN();
  /// --iso-color R,G,B; unset: the transfer function's colour at `iso`.
  std::optional<glm::dvec3> iso_color;
  /// Test hook for iso mode: 0 colour; 1 each hit pixel holds the hit's
  /// distance along the ray (world units) in r, g, b; 2 the unit gradient
  /// there (kernels/shared/shading.h, clvr_iso_out). Opacity stays 1.
  int iso_out = 0;
  /// Under MPI, the bricks (a box of the brick grid) this rank renders
  /// (mpi/rank_partition.h); the rest of the volume is other ranks' and is
  /// neither read nor cast. Unset: the whole volume.
  std::optional<Box3> region;
  int preint_table_size = 256;  ///< entries per axis of the pre-integrated table
  /// Called with (BSP leaves visited, leaves) as the frame's blocks are
  /// visited (culled ones count too); empty: no reports.
  ProgressFn progress;

  /// The opacity at which a ray stops: --ert, but at most 1 - 2^-20. A float
  /// accumulation that is opaque to the eye often never reaches exactly 1
  /// (1 - 6e-8 plus a sample's share rounds back to itself), so with
  /// --ert 1 such rays went on taking samples that add nothing; the light a
  /// ray stopped at 1 - 2^-20 leaves out is below 1e-6 of a channel, far
  /// under 1/255 (README, Conventions).
  float terminationOpacity() const { return std::min(ert, 1.0f - 1.0f / 1048576.0f); }

  /// The step this render uses for a volume of `spacing`.
  double stepFor(const glm::dvec3& spacing) const {
    return step > 0.0 ? step : 0.5 * std::min(spacing.x, std::min(spacing.y, spacing.z));
  }
};

}  // namespace clvr
