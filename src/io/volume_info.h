// What every stage knows about a volume: its sample grid, data type and
// placement in world space (CONVENTIONS.md, "World space"), and integer boxes
// on that grid.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

namespace clvr {

/// Sample types a store keeps and a device samples.
enum class DType : uint8_t { U8, U16, I16, F32 };

/// Bytes of one sample of `t`.
int dtypeBytes(DType t);
/// "uint8", "uint16", "int16", "float32".
const char* dtypeName(DType t);
/// Parses a dtype name; throws InputError naming `what` and the allowed values.
DType parseDType(const std::string& name, const std::string& what);

using Index3 = std::array<int64_t, 3>;

/// A half-open box of sample (or brick) indices: lo <= i < hi on each axis.
struct Box3 {
  Index3 lo{0, 0, 0};
  Index3 hi{0, 0, 0};

  int64_t extent(int a) const { return hi[a] - lo[a]; }
  int64_t count() const { return extent(0) * extent(1) * extent(2); }
  bool empty() const { return hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]; }
  bool operator==(const Box3& o) const { return lo == o.lo && hi == o.hi; }
};

/// The intersection of two boxes (empty if they do not overlap).
Box3 intersect(const Box3& a, const Box3& b);
/// `b` grown by `g` on every side and clamped to [0, dims).
Box3 growClamped(const Box3& b, int64_t g, const Index3& dims);

/// A volume's grid: dims samples of dtype, spaced `spacing` apart from `origin`.
struct VolumeInfo {
  Index3 dims{0, 0, 0};
  DType dtype = DType::U8;
  glm::dvec3 spacing{1.0, 1.0, 1.0};
  glm::dvec3 origin{0.0, 0.0, 0.0};

  int64_t voxelCount() const { return dims[0] * dims[1] * dims[2]; }
  uint64_t bytes() const { return uint64_t(voxelCount()) * uint64_t(dtypeBytes(dtype)); }
  /// Lower and upper corners of the volume's box (sample points are corners).
  glm::dvec3 boxLo() const { return origin; }
  glm::dvec3 boxHi() const {
    return origin + glm::dvec3(double(dims[0] - 1), double(dims[1] - 1), double(dims[2] - 1)) * spacing;
  }
};

/// Throws InputError (naming `what`) unless dims are positive, their product
/// fits in 2^62 bytes, and spacing is positive and finite.
void validateVolumeInfo(const VolumeInfo& v, const std::string& what);

}  // namespace clvr
