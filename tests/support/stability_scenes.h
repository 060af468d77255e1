// The stability scenes: where bricked volume renderers are known to break
// (eye inside the volume, rays in block faces, one-voxel blocks, NaN data,
// ...), each a volume, render settings and the blocks it is cut into. The
// out-of-core tests of every render mode run over them
// (render/stability_cl_test.cpp, render/projection_cl_test.cpp).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "render/scene/render_settings.h"
#include "store/memory_source.h"

namespace clvr::test {

/// One scene: a volume, the render settings and the blocks it is cut into.
struct SceneSetup {
  std::unique_ptr<MemorySource> src;
  RenderSettings s;
  uint64_t block_bytes = 0;  ///< the device budget left for blocks; 0: the largest brick (smallest legal)
  int min_blocks = 8;
  bool empty_image = false;  ///< the image must be exactly transparent
  double ert_free_bound = -1;  ///< > 0: also compare with the ert = 1 reference under this (stated) bound
  double iso = std::numeric_limits<double>::quiet_NaN();  ///< iso mode's value; NaN: the middle of the tf's range
};

struct Scene {
  const char* name;
  std::function<SceneSetup()> build;
};

/// The named scenes (at least twenty).
std::vector<Scene> stabilityScenes();
/// The scene called `name` (throws std::out_of_range if none is).
Scene stabilityScene(const std::string& name);
/// The largest brick's bytes: the smallest block budget a partition accepts.
uint64_t brickBytes(const BrickSource& src);

}  // namespace clvr::test
