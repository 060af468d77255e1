// Shared test scenes.
#include "support/scenes.h"

#include "io/procedural.h"
#include "render/reference_renderer.h"
#include "support/test_device.h"

namespace clvr::test {

std::unique_ptr<MemorySource> fieldVolume(const std::string& field, int64_t n, DType dtype, int64_t brick) {
  VolumeInfo v;
  v.dims = {n, n, n};
  v.dtype = dtype;
  return std::make_unique<MemorySource>(sampleField(v, namedField(field)), v, brick, 2);
}

RenderSettings baseSettings(int w, int h, double vlo, double vhi) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.tf = loadTransferFunction("fire", vlo, vhi);
  s.tf.unit_distance = 4.0;
  return s;
}

uint64_t budgetForBlocks(const RenderSettings& s, uint64_t block_bytes) {
  const uint64_t pixels = uint64_t(s.width) * uint64_t(s.height);
  const uint64_t table = s.classify == Classify::Preintegrated
                             ? uint64_t(s.preint_table_size) * uint64_t(s.preint_table_size)
                             : uint64_t(s.tf_table_size);
  return 2 * pixels * 16 + table * 16 + 1024 * 4 + block_bytes;
}

float renderAndCompare(const BrickSource& src, const RenderSettings& s, RenderStats* stats,
                       const ImageRGBA* reference) {
  ImageRGBA ref;
  if (!reference) {
    ref = renderReference(src, s);
    reference = &ref;
  }
  const ImageRGBA img = renderOpenCL(src, testDevice(), s, stats);
  return maxAbsDifference(img, *reference);
}

double meanAlpha(const ImageRGBA& img) {
  double sum = 0;
  for (size_t i = 3; i < img.rgba.size(); i += 4) sum += img.rgba[i];
  return sum / double(img.rgba.size() / 4);
}

}  // namespace clvr::test
