// Test writers of NRRD, NIfTI-1 and MetaImage files.
#include "support/format_files.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace clvr::test {

FileVolume randomFileVolume(const Index3& dims, FileType t, uint64_t seed) {
  FileVolume v;
  v.dims = dims;
  v.type = t;
  const size_t s = size_t(fileTypeBytes(t));
  v.bytes.resize(size_t(v.count()) * s);
  std::mt19937_64 rng(seed);
  for (int64_t i = 0; i < v.count(); ++i) {
    std::byte* p = v.bytes.data() + size_t(i) * s;
    const auto put = [&](auto x) { std::memcpy(p, &x, sizeof x); };
    switch (t) {
      case FileType::U8: put(uint8_t(rng())); break;
      case FileType::I8: put(int8_t(rng())); break;
      case FileType::U16: put(uint16_t(rng())); break;
      case FileType::I16: put(int16_t(rng())); break;
      case FileType::U32: put(uint32_t(rng() % (1u << 24))); break;
      case FileType::I32: put(int32_t(int64_t(rng() % (1u << 25)) - (1 << 24))); break;
      case FileType::F32: put(float(std::uniform_real_distribution<double>(-1000, 1000)(rng))); break;
      case FileType::F64: put(double(float(std::uniform_real_distribution<double>(-1000, 1000)(rng)))); break;
    }
  }
  return v;
}

double sampleAt(const FileVolume& v, int64_t i) {
  const std::byte* p = v.bytes.data() + size_t(i) * size_t(fileTypeBytes(v.type));
  const auto get = [&](auto x) { std::memcpy(&x, p, sizeof x); return double(x); };
  switch (v.type) {
    case FileType::U8: return get(uint8_t());
    case FileType::I8: return get(int8_t());
    case FileType::U16: return get(uint16_t());
    case FileType::I16: return get(int16_t());
    case FileType::U32: return get(uint32_t());
    case FileType::I32: return get(int32_t());
    case FileType::F32: return get(float());
    case FileType::F64: return get(double());
  }
  return 0;
}

std::string encodeSamples(const FileVolume& v, bool big_endian) {
  std::string s(reinterpret_cast<const char*>(v.bytes.data()), v.bytes.size());
  const size_t n = size_t(fileTypeBytes(v.type));
  if (big_endian)
    for (size_t i = 0; i < s.size(); i += n) std::reverse(s.begin() + long(i), s.begin() + long(i + n));
  return s;
}

std::string gzipString(const std::string& data, bool zlib_header) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, zlib_header ? 15 : 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2");
  std::string out(deflateBound(&z, uLong(data.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = uInt(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  if (deflate(&z, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("deflate");
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

void writeBinaryFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string readBinaryFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string nrrdTypeName(FileType t) {
  switch (t) {
    case FileType::U8: return "uchar";
    case FileType::I8: return "signed char";
    case FileType::U16: return "unsigned short";
    case FileType::I16: return "short";
    case FileType::U32: return "uint";
    case FileType::I32: return "int32";
    case FileType::F32: return "float";
    case FileType::F64: return "double";
  }
  return "?";
}

std::string nrrdHeader(const FileVolume& v, bool gzip, bool big_endian, const std::string& extra) {
  std::ostringstream h;
  h.precision(17);
  h << "NRRD0004\n# written by the clvr tests\ntype: " << nrrdTypeName(v.type) << "\ndimension: 3\nsizes: "
    << v.dims[0] << " " << v.dims[1] << " " << v.dims[2] << "\nencoding: " << (gzip ? "gzip" : "raw") << "\n";
  if (fileTypeBytes(v.type) > 1) h << "endian: " << (big_endian ? "big" : "little") << "\n";
  h << "space dimension: 3\nspace directions: (" << v.spacing.x << ",0,0) (0," << v.spacing.y << ",0) (0,0,"
    << v.spacing.z << ")\nspace origin: (" << v.origin.x << "," << v.origin.y << "," << v.origin.z << ")\n"
    << "kinds: domain domain domain\nclvr:=a key/value pair\n"
    << extra << "\n";
  return h.str();
}

void writeNrrd(const std::string& path, const FileVolume& v, bool gzip, bool big_endian) {
  const std::string data = encodeSamples(v, big_endian);
  writeBinaryFile(path, nrrdHeader(v, gzip, big_endian) + (gzip ? gzipString(data) : data));
}

std::string niftiHeader(const FileVolume& v, bool big_endian, float slope, float inter) {
  std::string h(352, '\0');
  const auto put = [&](size_t off, auto x) {
    unsigned char b[sizeof x];
    std::memcpy(b, &x, sizeof x);
    if (big_endian) std::reverse(b, b + sizeof x);
    std::memcpy(&h[off], b, sizeof x);
  };
  put(0, int32_t(348));
  put(40, int16_t(3));
  for (int a = 0; a < 3; ++a) put(42 + 2 * size_t(a), int16_t(v.dims[size_t(a)]));
  for (int a = 3; a < 7; ++a) put(42 + 2 * size_t(a), int16_t(1));
  int16_t code = 0;
  switch (v.type) {
    case FileType::U8: code = 2; break;
    case FileType::I16: code = 4; break;
    case FileType::I32: code = 8; break;
    case FileType::F32: code = 16; break;
    case FileType::F64: code = 64; break;
    case FileType::I8: code = 256; break;
    case FileType::U16: code = 512; break;
    case FileType::U32: code = 768; break;
  }
  put(70, code);
  put(72, int16_t(8 * fileTypeBytes(v.type)));
  put(76, 1.0f);
  for (int a = 0; a < 3; ++a) put(80 + 4 * size_t(a), float(v.spacing[a]));
  put(108, 352.0f);
  put(112, slope);
  put(116, inter);
  std::memcpy(&h[344], "n+1\0", 4);
  return h;
}

void writeNifti(const std::string& path, const FileVolume& v, bool gzip, bool big_endian, float slope, float inter) {
  const std::string file = niftiHeader(v, big_endian, slope, inter) + encodeSamples(v, big_endian);
  writeBinaryFile(path, gzip ? gzipString(file) : file);
}

std::string metTypeName(FileType t) {
  switch (t) {
    case FileType::U8: return "MET_UCHAR";
    case FileType::I8: return "MET_CHAR";
    case FileType::U16: return "MET_USHORT";
    case FileType::I16: return "MET_SHORT";
    case FileType::U32: return "MET_UINT";
    case FileType::I32: return "MET_INT";
    case FileType::F32: return "MET_FLOAT";
    case FileType::F64: return "MET_DOUBLE";
  }
  return "?";
}

std::string metaImageHeader(const FileVolume& v, bool compressed, bool big_endian, const std::string& data_file) {
  std::ostringstream h;
  h.precision(17);
  h << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = "
    << (big_endian ? "True" : "False") << "\nCompressedData = " << (compressed ? "True" : "False")
    << "\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = " << v.origin.x << " " << v.origin.y << " " << v.origin.z
    << "\nElementSpacing = " << v.spacing.x << " " << v.spacing.y << " " << v.spacing.z << "\nDimSize = "
    << v.dims[0] << " " << v.dims[1] << " " << v.dims[2] << "\nElementType = " << metTypeName(v.type)
    << "\nElementDataFile = " << data_file << "\n";
  return h.str();
}

}  // namespace clvr::test
