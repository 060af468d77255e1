// Volumes for io, store and cache tests: random samples of any dtype, a
// reference box extraction written independently of the code under test,
// and raw files with either byte order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/volume_info.h"

namespace clvr::test {

/// info.bytes() random native-endian samples of info.dtype from `seed`;
/// float32 samples are finite values in [-1000, 1000].
std::vector<std::byte> randomVolume(const VolumeInfo& info, uint64_t seed);

/// `count` random non-empty boxes inside [0, n) from `seed`.
std::vector<Box3> randomBoxes(const Index3& n, uint64_t seed, int count);

/// The samples of `box` from the dense volume `data` over `info`, one sample
/// at a time (a reference, deliberately unlike copyBox).
std::vector<std::byte> extractBox(const std::vector<std::byte>& data, const VolumeInfo& info, const Box3& box);

/// Writes `header_bytes` bytes of 0xAB then the samples, byte-swapped when
/// `big_endian` (the host is little-endian).
void writeRawFile(const std::string& path, const std::vector<std::byte>& data, DType t, uint64_t header_bytes = 0,
                  bool big_endian = false);

/// Min and max of all samples of `box` by brute force, as floats.
void referenceRange(const std::vector<std::byte>& data, const VolumeInfo& info, const Box3& box, float& lo, float& hi);

/// A VolumeInfo with the given dims and dtype.
VolumeInfo makeInfo(int64_t nx, int64_t ny, int64_t nz, DType t);

}  // namespace clvr::test
