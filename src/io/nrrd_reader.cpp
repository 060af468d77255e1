// NRRD header parsing and opening of its data.
#include "io/nrrd_reader.h"

#include <cmath>
#include <limits>
#include <map>

#include "io/file_io.h"
#include "io/header_text.h"
#include "util/error.h"

namespace clvr {

static FileType nrrdType(const std::string& name, const std::string& path) {
  static const std::map<std::string, FileType> types = {
      {"uchar", FileType::U8}, {"unsigned char", FileType::U8}, {"uint8", FileType::U8}, {"uint8_t", FileType::U8},
      {"signed char", FileType::I8}, {"int8", FileType::I8}, {"int8_t", FileType::I8},
      {"short", FileType::I16}, {"short int", FileType::I16}, {"signed short", FileType::I16},
      {"signed short int", FileType::I16}, {"int16", FileType::I16}, {"int16_t", FileType::I16},
      {"ushort", FileType::U16}, {"unsigned short", FileType::U16}, {"unsigned short int", FileType::U16},
      {"uint16", FileType::U16}, {"uint16_t", FileType::U16},
      {"int", FileType::I32}, {"signed int", FileType::I32}, {"int32", FileType::I32}, {"int32_t", FileType::I32},
      {"uint", FileType::U32}, {"unsigned int", FileType::U32}, {"uint32", FileType::U32},
      {"uint32_t", FileType::U32}, {"float", FileType::F32}, {"double", FileType::F64}};
  const auto it = types.find(lowered(name));
  if (it == types.end())
    throw InputError(fmt(path, ": field 'type' is '", shownText(name),
                         "' (expected an 8-, 16- or 32-bit integer type, float or double)"));
  return it->second;
}

NrrdHeader parseNrrdHeader(const std::string& text, const std::string& path) {
  if (text.size() < 8 || text.compare(0, 4, "NRRD") != 0)
    throw InputError(fmt(path, ": not a NRRD file (expected the magic 'NRRD000N' on the first line)"));
  const std::string magic = text.substr(0, 8);
  if (magic < "NRRD0001" || magic > "NRRD0005")
    throw InputError(fmt(path, ": NRRD magic is '", shownText(trimmed(magic)), "' (expected NRRD0001 to NRRD0005)"));

  NrrdHeader h;
  DataDesc& d = h.desc;
  d.header = d.path = path;
  std::map<std::string, std::string> fields;
  size_t pos = text.find('\n');
  bool ended = false;
  while (pos != std::string::npos && pos + 1 <= text.size()) {
    const size_t start = pos + 1;
    size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      // The last line of a detached header may lack its newline.
      end = text.size();
    }
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end < text.size() ? end : std::string::npos;
    if (line.empty()) {  // the blank line that ends the header
      ended = end < text.size() || start < text.size();
      d.offset = end < text.size() ? end + 1 : text.size();
      break;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string::npos) continue;  // key/value pairs: free-form metadata
    const size_t colon = line.find(": ");
    if (colon == std::string::npos)
      throw InputError(fmt(path, ": header line '", shownText(line),
                           "' is not 'field: value' (expected a NRRD header field)"));
    const std::string key = lowered(line.substr(0, colon));
    if (fields.count(key)) throw InputError(fmt(path, ": field '", shownText(key), "' appears twice"));
    fields[key] = trimmed(line.substr(colon + 2));
  }

  const auto get = [&](const char* key) -> const std::string* {
    const auto it = fields.find(key);
    return it == fields.end() ? nullptr : &it->second;
  };
  const auto require = [&](const char* key, const char* expected) -> const std::string& {
    const std::string* v = get(key);
    if (!v) throw InputError(fmt(path, ": missing field '", key, "' (expected ", expected, ")"));
    return *v;
  };

  d.type = nrrdType(require("type", "the sample type, e.g. 'type: short'"), path);
  const int64_t dim = parseIntField(require("dimension", "'dimension: 3'"), 2, 3, path, "dimension");
  const auto sizes = splitWords(require("sizes", "one size per axis"));
  if (int64_t(sizes.size()) != dim)
    throw InputError(fmt(path, ": field 'sizes' has ", sizes.size(), " values (expected ", dim,
                         ", one per dimension)"));
  d.info.dims = {1, 1, 1};
  for (int64_t a = 0; a < dim; ++a)
    d.info.dims[size_t(a)] = parseIntField(sizes[size_t(a)], 1, std::numeric_limits<int64_t>::max(), path, "sizes");

  const std::string enc = lowered(require("encoding", "raw or gzip"));
  if (enc == "raw") d.encoding = Encoding::Raw;
  else if (enc == "gzip" || enc == "gz") d.encoding = Encoding::Gzip;
  else
    throw InputError(fmt(path, ": field 'encoding' is '", shownText(enc),
                         "' (expected raw or gzip; convert ascii, hex or bzip2 data with unu first)"));

  if (fileTypeBytes(d.type) > 1) {
    const std::string endian = lowered(require("endian", "little or big for multi-byte types"));
    if (endian != "little" && endian != "big")
      throw InputError(fmt(path, ": field 'endian' is '", shownText(endian), "' (expected little or big)"));
    d.big_endian = endian == "big";
  }

  const std::string* spacings = get("spacings");
  const std::string* directions = get("space directions");
  if (spacings && directions)
    throw InputError(fmt(path, ": has both 'spacings' and 'space directions' (expected one of them)"));
  if (spacings) {
    const auto words = splitWords(*spacings);
    if (int64_t(words.size()) != dim)
      throw InputError(fmt(path, ": field 'spacings' has ", words.size(), " values (expected ", dim, ")"));
    for (int64_t a = 0; a < dim; ++a)
      if (lowered(words[size_t(a)]) != "nan")  // NaN: no spacing known for that axis
        d.info.spacing[a] = parseNumberField(words[size_t(a)], path, "spacings");
  }
  if (directions) {
    const int64_t sdim = get("space dimension") ? parseIntField(*get("space dimension"), 1, 3, path, "space dimension")
                                                : dim;
    // Vectors are "(x,y,z)" groups, spaces allowed inside, or "none".
    std::vector<std::string> vecs;
    for (size_t i = 0; i < directions->size();) {
      const char c = (*directions)[i];
      if (c == ' ' || c == '\t') { ++i; continue; }
      const size_t close = c == '(' ? directions->find(')', i) : directions->find_first_of(" \t", i);
      const size_t end = close == std::string::npos ? directions->size() : close + (c == '(' ? 1 : 0);
      vecs.push_back(directions->substr(i, end - i));
      i = end;
    }
    if (int64_t(vecs.size()) != dim)
      throw InputError(fmt(path, ": field 'space directions' has ", vecs.size(), " vectors (expected ", dim, ")"));
    for (int64_t a = 0; a < dim; ++a) {
      if (lowered(vecs[size_t(a)]) == "none")
        throw InputError(fmt(path, ": field 'space directions' is 'none' for axis ", a,
                             " (expected a vector for every axis of a scalar volume)"));
      const auto c = parseNumberList(vecs[size_t(a)], size_t(sdim), path, "space directions");
      double off = 0.0, norm = 0.0;
      for (int64_t k = 0; k < sdim; ++k) {
        norm = std::max(norm, std::fabs(c[size_t(k)]));
        if (k != a) off = std::max(off, std::fabs(c[size_t(k)]));
      }
      if (a >= sdim || off > 1e-6 * norm)
        throw InputError(fmt(path, ": field 'space directions' is not diagonal (axis ", a,
                             " is rotated; expected axis-aligned directions: rotated volumes are not supported)"));
      // A negative direction flips the axis; clvr renders in index order, so
      // only the length counts (README: orientation is not applied).
      d.info.spacing[a] = std::fabs(c[size_t(a)]);
    }
  }
  if (const std::string* o = get("space origin")) {
    const int64_t sdim = get("space dimension") ? parseIntField(*get("space dimension"), 1, 3, path, "space dimension")
                                                : dim;
    const auto c = parseNumberList(*o, size_t(sdim), path, "space origin");
    for (int64_t k = 0; k < sdim; ++k) d.info.origin[k] = c[size_t(k)];
  }

  if (const std::string* s = get("byte skip")) {
    const int64_t v = parseIntField(*s, -1, std::numeric_limits<int64_t>::max() / 2, path, "byte skip");
    h.skip_from_end = v == -1;
    h.byte_skip = v < 0 ? 0 : uint64_t(v);
    if (h.skip_from_end && d.encoding != Encoding::Raw)
      throw InputError(fmt(path, ": field 'byte skip' is -1 with gzip encoding (expected -1 only for raw data)"));
  }
  if (const std::string* s = get("line skip"))
    h.line_skip = parseIntField(*s, 0, 1 << 20, path, "line skip");

  const std::string* file = get("data file");
  if (!file) file = get("datafile");
  if (file) {
    const auto words = splitWords(*file);
    if (words.size() != 1 || words[0] == "LIST" || file->find('%') != std::string::npos)
      throw InputError(fmt(path, ": field 'data file' is '", shownText(*file),
                           "' (expected one file name; LIST and file patterns are not supported)"));
    h.detached = true;
    d.path = siblingPath(path, words[0]);
    d.offset = 0;
  } else if (!ended) {
    throw InputError(fmt(path, ": header has no blank line before the data within the first MiB "
                               "(expected a blank line after the last field, or a 'data file' field)"));
  }
  d.info.dtype = deviceTypeFor(d.type, false);
  validateVolumeInfo(d.info, path);
  return h;
}

std::unique_ptr<RegionReader> openNrrd(const std::string& path) {
  NrrdHeader h = parseNrrdHeader(readFilePrefix(path, 1 << 20), path);
  DataDesc& d = h.desc;
  if (h.line_skip > 0) {
    // Skip whole lines of the (raw or compressed) data file before byte skip.
    const std::string prefix = readFilePrefix(d.path, 1 << 20);
    uint64_t at = d.offset;
    for (int64_t i = 0; i < h.line_skip; ++i) {
      const size_t nl = prefix.find('\n', size_t(at));
      if (nl == std::string::npos)
        throw InputError(fmt(path, ": field 'line skip' is ", h.line_skip, " but ", d.path,
                             " has fewer lines in its first MiB"));
      at = nl + 1;
    }
    d.offset = at;
  }
  if (h.skip_from_end) {
    const uint64_t size = File::openRead(d.path).size();
    const uint64_t need = uint64_t(d.info.voxelCount()) * uint64_t(fileTypeBytes(d.type));
    if (size < need)
      throw InputError(fmt(d.path, ": file is ", size, " bytes, but the ", d.info.dims[0], "x", d.info.dims[1], "x",
                           d.info.dims[2], " ", fileTypeName(d.type), " samples of ", path, " need ", need));
    d.offset = size - need;
  } else if (d.encoding == Encoding::Raw) {
    d.offset += h.byte_skip;
  } else {
    d.skip = h.byte_skip;  // gzip: byte skip counts decompressed bytes
  }
  return openDataDesc(d);
}

}  // namespace clvr
