// Shared test scenes.
#include "support/scenes.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/procedural.h"
#include "render/check/reference_renderer.h"
#include "support/test_device.h"

namespace clvr::test {

std::unique_ptr<MemorySource> fieldVolume(const std::string& field, int64_t n, DType dtype, int64_t brick) {
  VolumeInfo v;
  v.dims = {n, n, n};
  v.dtype = dtype;
  return std::make_unique<MemorySource>(sampleField(v, namedField(field)), v, brick, 2);
}

std::unique_ptr<MemorySource> indexVolume(const Index3& dims, DType dtype, int64_t brick,
                                          const std::function<double(int64_t, int64_t, int64_t)>& value,
                                          const glm::dvec3& spacing) {
  VolumeInfo v;
  v.dims = dims;
  v.dtype = dtype;
  v.spacing = spacing;
  std::vector<std::byte> data(v.bytes());
  size_t at = 0;
  const auto put = [&](auto q) {
    std::memcpy(&data[at], &q, sizeof q);
    at += sizeof q;
  };
  for (int64_t k = 0; k < dims[2]; ++k)
    for (int64_t j = 0; j < dims[1]; ++j)
      for (int64_t i = 0; i < dims[0]; ++i) {
        const double x = value(i, j, k);
        switch (dtype) {
          case DType::U8: put(uint8_t(std::lround(std::clamp(x, 0.0, 255.0)))); break;
          case DType::U16: put(uint16_t(std::lround(std::clamp(x, 0.0, 65535.0)))); break;
          case DType::I16: put(int16_t(std::lround(std::clamp(x, -32768.0, 32767.0)))); break;
          case DType::F32: put(float(x)); break;
        }
      }
  return std::make_unique<MemorySource>(std::move(data), v, brick, 2);
}

CameraSpec lookAt(glm::dvec3 eye, glm::dvec3 center, glm::dvec3 up, double fov, double ortho) {
  CameraSpec c;
  c.eye = eye;
  c.center = center;
  c.up = up;
  c.fov = fov;
  c.ortho_half_height = ortho;
  return c;
}

CameraSpec orbit(double az, double el, double dist, double ortho) {
  CameraSpec c;
  c.azimuth = az;
  c.elevation = el;
  c.distance = dist;
  c.ortho_half_height = ortho;
  return c;
}

RenderSettings baseSettings(int w, int h, double vlo, double vhi) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.tf = loadTransferFunction("fire", vlo, vhi);
  s.tf.unit_distance = 4.0;
  s.block_cost_s = 1e-4;  // a fixed cost model: partitions independent of machine load
  return s;
}

uint64_t budgetForBlocks(const BrickSource& src, const RenderSettings& s, uint64_t block_bytes) {
  // Blocks also hold one byte per 8^3 macro-cell: about 1/512 of their
  // voxels, more for small blocks cut mid-cell.
  return fixedDeviceBytes(src, s) + block_bytes + block_bytes / 256 + 64;
}

CulledAndNot renderCulledAndNot(const BrickSource& src, const RenderSettings& s) {
  RenderSettings off = s;
  off.cull = false;
  CulledAndNot r;
  r.culled = renderOpenCL(src, testDevice(), s, &r.culled_stats);
  r.unculled = renderOpenCL(src, testDevice(), off, &r.unculled_stats);
  return r;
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

double fittedOrder(const std::vector<double>& steps, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(steps.size());
  for (size_t i = 0; i < steps.size(); ++i) {
    const double x = std::log(steps[i]), y = std::log(errors[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double meanAlpha(const ImageRGBA& img) {
  double sum = 0;
  for (size_t i = 3; i < img.rgba.size(); i += 4) sum += img.rgba[i];
  return sum / double(img.rgba.size() / 4);
}

}  // namespace clvr::test
