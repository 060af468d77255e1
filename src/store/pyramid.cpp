// Pyramid levels: the downsampling reader, building and opening levels.
#include "store/pyramid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "store/source_region_reader.h"
#include "util/error.h"

namespace clvr {
namespace {

std::string levelDir(const std::string& dir, int l) { return dir + "/lod" + std::to_string(l); }

template <typename T>
void downsampleSlice(const std::vector<std::byte>& in, const Box3& in_box, const Box3& out_box, int64_t z,
                     const Index3& finer_dims, std::byte* out) {
  const int64_t nx = in_box.extent(0), ny = in_box.extent(1);
  const auto at = [&](int64_t x, int64_t y, int64_t zz) {
    x = std::clamp<int64_t>(x, 0, finer_dims[0] - 1) - in_box.lo[0];
    y = std::clamp<int64_t>(y, 0, finer_dims[1] - 1) - in_box.lo[1];
    zz = std::clamp<int64_t>(zz, 0, finer_dims[2] - 1) - in_box.lo[2];
    T v;
    std::memcpy(&v, &in[size_t(((zz * ny + y) * nx + x) * int64_t(sizeof(T)))], sizeof(T));
    return double(v);
  };
  static const double w[3] = {0.25, 0.5, 0.25};
  size_t o = 0;
  for (int64_t y = out_box.lo[1]; y < out_box.hi[1]; ++y)
    for (int64_t x = out_box.lo[0]; x < out_box.hi[0]; ++x, o += sizeof(T)) {
      double sum = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            sum += w[dz + 1] * w[dy + 1] * w[dx + 1] * at(2 * x + dx, 2 * y + dy, 2 * z + dz);
      T v;
      if constexpr (std::is_floating_point_v<T>) v = T(sum);
      else v = T(std::lround(sum));
      std::memcpy(out + o, &v, sizeof(T));
    }
}

}  // namespace

VolumeInfo levelInfo(const VolumeInfo& base, int l) {
  VolumeInfo v = base;
  for (int a = 0; a < 3; ++a) {
    v.dims[a] = (base.dims[a] - 1) / (int64_t(1) << l) + 1;
    v.spacing[a] = base.spacing[a] * double(int64_t(1) << l);
  }
  return v;
}

int autoLevels(const VolumeInfo& base, int64_t brick_size) {
  int l = 0;
  while (l < 20) {
    const VolumeInfo v = levelInfo(base, l);
    if (v.dims[0] <= brick_size && v.dims[1] <= brick_size && v.dims[2] <= brick_size) break;
    ++l;
  }
  return l;
}

DownsampleReader::DownsampleReader(const RegionReader& finer) : finer_(finer), info_(levelInfo(finer.info(), 1)) {}

void DownsampleReader::readBox(const Box3& box, std::byte* out) const {
  checkBoxInVolume(box, info_);
  const Index3& fd = finer_.info().dims;
  const size_t s = size_t(dtypeBytes(info_.dtype));
  const size_t slice_bytes = size_t(box.extent(0) * box.extent(1)) * s;
  std::vector<std::byte> in;
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z) {
    Box3 in_box;
    for (int a = 0; a < 2; ++a) {
      in_box.lo[a] = std::max<int64_t>(0, 2 * box.lo[a] - 1);
      in_box.hi[a] = std::min(fd[a], 2 * box.hi[a]);
    }
    in_box.lo[2] = std::max<int64_t>(0, 2 * z - 1);
    in_box.hi[2] = std::min(fd[2], 2 * z + 2);
    in.resize(size_t(in_box.count()) * s);
    finer_.readBox(in_box, in.data());
    Box3 slice = box;
    slice.lo[2] = z;
    slice.hi[2] = z + 1;
    std::byte* dst = out + size_t(z - box.lo[2]) * slice_bytes;
    switch (info_.dtype) {
      case DType::U8: downsampleSlice<uint8_t>(in, in_box, slice, z, fd, dst); break;
      case DType::U16: downsampleSlice<uint16_t>(in, in_box, slice, z, fd, dst); break;
      case DType::I16: downsampleSlice<int16_t>(in, in_box, slice, z, fd, dst); break;
      case DType::F32: downsampleSlice<float>(in, in_box, slice, z, fd, dst); break;
    }
  }
}

int buildPyramid(const std::string& dir, int levels, const ConvertOptions& opt) {
  std::vector<std::unique_ptr<StoreSource>> chain;
  chain.push_back(std::make_unique<StoreSource>(dir));
  if (levels <= 0) levels = autoLevels(chain[0]->info(), chain[0]->brickSize());
  uint64_t all_bytes = 0, done_before = 0;  // progress over every level together
  for (int l = 1; l <= levels; ++l) all_bytes += levelInfo(chain[0]->info(), l).bytes();
  for (int l = 1; l <= levels; ++l) {
    // The level below is read through a cache of a quarter of the budget;
    // the divider keeps to the rest.
    ConvertOptions o = opt;
    o.mem_bytes = opt.mem_bytes - opt.mem_bytes / 4;
    o.histogram = false;
    if (opt.progress)
      o.progress = [&, done_before](uint64_t done, uint64_t) { opt.progress(done_before + done, all_bytes); };
    done_before += levelInfo(chain[0]->info(), l).bytes();
    const SourceRegionReader finer(*chain.back(), opt.mem_bytes / 4);
    const DownsampleReader half(finer);
    convertToStore(half, levelDir(dir, l), o);
    chain.push_back(std::make_unique<StoreSource>(levelDir(dir, l)));
  }
  return levels;
}

std::vector<std::unique_ptr<StoreSource>> openPyramid(const std::string& dir) {
  std::vector<std::unique_ptr<StoreSource>> levels;
  levels.push_back(std::make_unique<StoreSource>(dir));
  for (int l = 1; isStore(levelDir(dir, l)); ++l) levels.push_back(std::make_unique<StoreSource>(levelDir(dir, l)));
  return levels;
}

}  // namespace clvr
