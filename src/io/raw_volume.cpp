// Raw volume sidecars and the checks that a raw file matches its description.
#include "io/raw_volume.h"

#include <sys/stat.h>

#include <cerrno>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "io/file_io.h"
#include "io/json_fields.h"
#include "util/error.h"

namespace clvr {

namespace fs = std::filesystem;

namespace {

// The fields every sidecar has; the "dtype" string is left to the caller.
struct SidecarFields {
  std::string path;
  VolumeInfo geometry;
  uint64_t header_bytes = 0;
  bool big_endian = false;
  std::string dtype;
};

SidecarFields readSidecarFields(const std::string& json_path, const nlohmann::json& j) {
  rejectUnknownFields(j, {"file", "dims", "dtype", "spacing", "origin", "header_bytes", "byte_order"}, json_path);
  SidecarFields f;
  const std::string file = requireString(j, "file", json_path);
  if (file.empty()) throw InputError(fmt(json_path, ": field 'file' is empty (expected the raw file's name)"));
  fs::path p(file);
  // The sidecar travels with its data, so a relative name is relative to it.
  if (p.is_relative()) p = fs::path(json_path).parent_path() / p;
  f.path = p.lexically_normal().string();
  f.geometry = readGeometryFields(j, json_path);
  f.dtype = requireString(j, "dtype", json_path);
  f.header_bytes = uint64_t(optionalInt(j, "header_bytes", json_path, 0, 0, std::numeric_limits<int64_t>::max()));
  const std::string order = optionalString(j, "byte_order", json_path, "little");
  if (order != "little" && order != "big")
    throw InputError(fmt(json_path, ": field 'byte_order' is \"", order, "\" (expected \"little\" or \"big\")"));
  f.big_endian = order == "big";
  return f;
}

}  // namespace

RawDesc readRawSidecar(const std::string& json_path) {
  const nlohmann::json j = readJsonObject(json_path);
  const SidecarFields f = readSidecarFields(json_path, j);
  RawDesc d;
  d.path = f.path;
  d.info = f.geometry;
  d.info.dtype = parseDType(f.dtype, json_path);
  d.header_bytes = f.header_bytes;
  d.big_endian = f.big_endian;
  validateVolumeInfo(d.info, json_path);
  return d;
}

DataDesc readRawSidecarData(const std::string& json_path) {
  const nlohmann::json j = readJsonObject(json_path);
  const SidecarFields f = readSidecarFields(json_path, j);
  DataDesc d;
  d.header = json_path;
  d.path = f.path;
  d.info = f.geometry;
  d.type = parseFileType(f.dtype, json_path);
  d.info.dtype = deviceTypeFor(d.type, false);
  d.offset = f.header_bytes;
  d.big_endian = f.big_endian;
  validateVolumeInfo(d.info, json_path);
  return d;
}

void validateRawFile(const RawDesc& d) {
  // First, so that info.bytes() below cannot overflow.
  validateVolumeInfo(d.info, d.path);
  struct stat st {};
  if (::stat(d.path.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(fmt(d.path, ": cannot access the raw file: ", errnoText(err)));
  }
  if (!S_ISREG(st.st_mode)) throw InputError(fmt(d.path, ": not a regular file (expected a raw volume file)"));
  File::openRead(d.path);  // readable?
  if (d.header_bytes > uint64_t(std::numeric_limits<int64_t>::max()))
    throw InputError(fmt(d.path, ": header of ", d.header_bytes, " bytes is larger than any file"));
  const uint64_t size = uint64_t(st.st_size);
  const uint64_t need = d.header_bytes + d.info.bytes();  // < 2^63 + 2^50: no overflow
  if (size < need) {
    const Index3& n = d.info.dims;
    throw InputError(fmt(d.path, ": file is ", size, " bytes, but ", n[0], "x", n[1], "x", n[2], " ",
                         dtypeName(d.info.dtype), " after a ", d.header_bytes, "-byte header needs ", need));
  }
}

}  // namespace clvr
