// Random test volumes and brute-force references.
#include "support/test_volumes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>

namespace clvr::test {

VolumeInfo makeInfo(int64_t nx, int64_t ny, int64_t nz, DType t) {
  VolumeInfo v;
  v.dims = {nx, ny, nz};
  v.dtype = t;
  return v;
}

std::vector<std::byte> randomVolume(const VolumeInfo& info, uint64_t seed) {
  std::vector<std::byte> data(info.bytes());
  std::mt19937_64 rng(seed);
  const uint64_t n = uint64_t(info.voxelCount());
  for (uint64_t i = 0; i < n; ++i) {
    const uint64_t r = rng();
    switch (info.dtype) {
      case DType::U8: data[i] = std::byte(r & 0xff); break;
      case DType::U16: {
        const uint16_t v = uint16_t(r);
        std::memcpy(&data[2 * i], &v, 2);
        break;
      }
      case DType::I16: {
        const int16_t v = int16_t(uint16_t(r));
        std::memcpy(&data[2 * i], &v, 2);
        break;
      }
      case DType::F32: {
        const float v = float(double(r >> 11) / double(uint64_t(1) << 53) * 2000.0 - 1000.0);
        std::memcpy(&data[4 * i], &v, 4);
        break;
      }
    }
  }
  return data;
}

std::vector<std::byte> extractBox(const std::vector<std::byte>& data, const VolumeInfo& info, const Box3& box) {
  const size_t s = size_t(dtypeBytes(info.dtype));
  std::vector<std::byte> out;
  out.reserve(size_t(box.count()) * s);
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
    for (int64_t y = box.lo[1]; y < box.hi[1]; ++y)
      for (int64_t x = box.lo[0]; x < box.hi[0]; ++x) {
        const size_t i = size_t((z * info.dims[1] + y) * info.dims[0] + x);
        for (size_t k = 0; k < s; ++k) out.push_back(data[i * s + k]);
      }
  return out;
}

void writeRawFile(const std::string& path, const std::vector<std::byte>& data, DType t, uint64_t header_bytes,
                  bool big_endian) {
  std::vector<std::byte> bytes(header_bytes, std::byte(0xAB));
  bytes.insert(bytes.end(), data.begin(), data.end());
  const size_t s = size_t(dtypeBytes(t));
  if (big_endian)
    for (size_t i = header_bytes; i < bytes.size(); i += s) std::reverse(&bytes[i], &bytes[i] + s);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

static double sampleAt(const std::vector<std::byte>& data, DType t, size_t i) {
  switch (t) {
    case DType::U8: return double(uint8_t(data[i]));
    case DType::U16: {
      uint16_t v;
      std::memcpy(&v, &data[2 * i], 2);
      return v;
    }
    case DType::I16: {
      int16_t v;
      std::memcpy(&v, &data[2 * i], 2);
      return v;
    }
    case DType::F32: {
      float v;
      std::memcpy(&v, &data[4 * i], 4);
      return v;
    }
  }
  return 0;
}

void referenceRange(const std::vector<std::byte>& data, const VolumeInfo& info, const Box3& box, float& lo, float& hi) {
  double a = std::numeric_limits<double>::infinity(), b = -a;
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
    for (int64_t y = box.lo[1]; y < box.hi[1]; ++y)
      for (int64_t x = box.lo[0]; x < box.hi[0]; ++x) {
        const double v = sampleAt(data, info.dtype, size_t((z * info.dims[1] + y) * info.dims[0] + x));
        if (std::isnan(v)) continue;
        a = std::min(a, v);
        b = std::max(b, v);
      }
  lo = float(a);
  hi = float(b);
}

std::vector<Box3> randomBoxes(const Index3& n, uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::vector<Box3> boxes;
  for (int i = 0; i < count; ++i) {
    Box3 b;
    for (int a = 0; a < 3; ++a) {
      const int64_t p = int64_t(rng() % uint64_t(n[a])), q = int64_t(rng() % uint64_t(n[a]));
      b.lo[a] = std::min(p, q);
      b.hi[a] = std::max(p, q) + 1;
    }
    boxes.push_back(b);
  }
  return boxes;
}

}  // namespace clvr::test
