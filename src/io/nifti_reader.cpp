// NIfTI-1 header parsing and opening of its data.
#include "io/nifti_reader.h"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "io/file_io.h"
#include "util/error.h"

namespace clvr {

namespace {

// Little helpers reading header fields in the header's byte order.
struct HeaderBytes {
  const std::byte* p;
  bool swap;
  template <typename T>
  T at(size_t off) const {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p + off, sizeof(T));
    if (swap)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
};

}  // namespace

DataDesc parseNiftiHeader(const std::byte* bytes, size_t n, const std::string& path, bool gzip) {
  if (n < kNiftiHeaderBytes)
    throw InputError(fmt(path, ": file is ", n, " bytes (expected a NIfTI-1 header of 348 bytes)"));
  HeaderBytes h{bytes, false};
  const int32_t sizeof_hdr = h.at<int32_t>(0);
  if (sizeof_hdr != 348) {
    h.swap = true;
    if (h.at<int32_t>(0) != 348)
      throw InputError(fmt(path, ": field 'sizeof_hdr' is ", sizeof_hdr,
                           " (expected 348 in either byte order: not a NIfTI-1 file)"));
  }
  char magic[4];
  std::memcpy(magic, bytes + 344, 4);
  if (std::memcmp(magic, "n+1\0", 4) != 0) {
    if (std::memcmp(magic, "ni1\0", 4) == 0)
      throw InputError(fmt(path, ": field 'magic' is 'ni1' (a .hdr/.img pair; expected a single-file .nii)"));
    throw InputError(fmt(path, ": field 'magic' is not 'n+1' (expected a NIfTI-1 single file)"));
  }
  DataDesc d;
  d.header = d.path = path;
  d.encoding = gzip ? Encoding::Gzip : Encoding::Raw;
  constexpr bool host_big = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
  d.big_endian = host_big != h.swap;

  const int16_t ndim = h.at<int16_t>(40);
  if (ndim < 1 || ndim > 7) throw InputError(fmt(path, ": field 'dim[0]' is ", ndim, " (expected 1 to 7)"));
  d.info.dims = {1, 1, 1};
  for (int a = 1; a <= ndim; ++a) {
    const int16_t v = h.at<int16_t>(40 + 2 * size_t(a));
    if (v < 1) throw InputError(fmt(path, ": field 'dim[", a, "]' is ", v, " (expected a positive size)"));
    if (a <= 3) d.info.dims[size_t(a - 1)] = v;
    else if (v != 1)
      throw InputError(fmt(path, ": field 'dim[", a, "]' is ", v,
                           " (expected 1: only scalar 3D volumes are supported, not time series or vectors)"));
  }
  const int16_t datatype = h.at<int16_t>(70);
  switch (datatype) {
    case 2: d.type = FileType::U8; break;
    case 4: d.type = FileType::I16; break;
    case 8: d.type = FileType::I32; break;
    case 16: d.type = FileType::F32; break;
    case 64: d.type = FileType::F64; break;
    case 256: d.type = FileType::I8; break;
    case 512: d.type = FileType::U16; break;
    case 768: d.type = FileType::U32; break;
    default:
      throw InputError(fmt(path, ": field 'datatype' is ", datatype,
                           " (expected 2, 4, 8, 16, 64, 256, 512 or 768: a real scalar type of at most 32-bit "
                           "integers or 64-bit floats)"));
  }
  const int16_t bitpix = h.at<int16_t>(72);
  if (bitpix != 8 * fileTypeBytes(d.type))
    throw InputError(fmt(path, ": field 'bitpix' is ", bitpix, " (expected ", 8 * fileTypeBytes(d.type), " for ",
                         fileTypeName(d.type), ")"));
  for (int a = 1; a <= 3; ++a) {
    const float s = h.at<float>(76 + 4 * size_t(a));
    // An axis of size 1 needs no spacing; files often leave it 0.
    const double sp = (a > ndim || d.info.dims[size_t(a - 1)] == 1) && !(s > 0) ? 1.0 : double(s);
    if (!(sp > 0) || !std::isfinite(sp))
      throw InputError(fmt(path, ": field 'pixdim[", a, "]' is ", s, " (expected a positive finite spacing)"));
    d.info.spacing[a - 1] = sp;
  }
  const float vox = h.at<float>(108);
  if (!(vox >= 348.0f) || vox != std::floor(vox) || vox > 1e15f)
    throw InputError(fmt(path, ": field 'vox_offset' is ", vox, " (expected a whole number >= 348)"));
  if (gzip) d.skip = uint64_t(vox);
  else d.offset = uint64_t(vox);
  const float slope = h.at<float>(112), inter = h.at<float>(116);
  if (!std::isfinite(slope) || !std::isfinite(inter))
    throw InputError(fmt(path, ": fields 'scl_slope', 'scl_inter' are ", slope, ", ", inter,
                         " (expected finite numbers)"));
  if (slope != 0.0f) {  // slope 0 means "no scaling" (NIfTI-1)
    d.slope = slope;
    d.inter = inter;
  }
  d.info.dtype = deviceTypeFor(d.type, d.scaled());
  validateVolumeInfo(d.info, path);
  return d;
}

std::unique_ptr<RegionReader> openNifti(const std::string& path) {
  const File f = File::openRead(path);
  unsigned char magic[2] = {0, 0};
  f.readAt(0, magic, 2);
  const bool gzip = magic[0] == 0x1f && magic[1] == 0x8b;
  std::vector<std::byte> header(kNiftiHeaderBytes);
  size_t got = 0;
  if (!gzip) {
    got = size_t(f.readAt(0, header.data(), header.size()));
  } else {
    gzFile gz = gzopen(path.c_str(), "rb");
    if (!gz) throw InputError(fmt(path, ": cannot open as gzip"));
    const int r = gzread(gz, header.data(), unsigned(header.size()));
    int err = 0;
    const char* msg = gzerror(gz, &err);
    const std::string text = msg ? msg : "";
    gzclose(gz);
    if (r < 0) throw InputError(fmt(path, ": corrupt gzip data in the header (zlib: ", text, ")"));
    got = size_t(r);
  }
  return openDataDesc(parseNiftiHeader(header.data(), got, path, gzip));
}

}  // namespace clvr
