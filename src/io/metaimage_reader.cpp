// MetaImage header parsing and opening of its data.
#include "io/metaimage_reader.h"

#include <cmath>
#include <limits>
#include <map>

#include "io/file_io.h"
#include "io/header_text.h"
#include "util/error.h"

namespace clvr {

static bool parseBool(const std::string& v, const std::string& path, const std::string& key) {
  const std::string l = lowered(v);
  if (l == "true" || l == "1") return true;
  if (l == "false" || l == "0") return false;
  throw InputError(fmt(path, ": field '", key, "' is '", shownText(v), "' (expected True or False)"));
}

MetaImageHeader parseMetaImageHeader(const std::string& text, const std::string& path) {
  MetaImageHeader h;
  DataDesc& d = h.desc;
  d.header = d.path = path;
  std::map<std::string, std::string> keys;  // lower-case key -> value
  std::string data_file;
  size_t pos = 0;
  bool found_data_file = false;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    const bool last = end == std::string::npos;
    if (last) end = text.size();
    const std::string line = trimmed(text.substr(pos, end - pos));
    pos = end + 1;
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos)
      throw InputError(fmt(path, ": header line '", shownText(line),
                           "' is not 'Key = Value' (expected a MetaImage header)"));
    const std::string key = lowered(trimmed(line.substr(0, eq)));
    const std::string value = trimmed(line.substr(eq + 1));
    if (key == "elementdatafile") {
      data_file = value;
      found_data_file = true;
      d.offset = last ? text.size() : pos;  // LOCAL data starts after this line
      break;
    }
    if (keys.count(key)) throw InputError(fmt(path, ": key '", shownText(line.substr(0, eq)), "' appears twice"));
    keys[key] = value;
  }
  if (keys.empty() && !found_data_file)
    throw InputError(fmt(path, ": empty header (expected MetaImage 'Key = Value' lines)"));
  const auto get = [&](const char* key) -> const std::string* {
    const auto it = keys.find(key);
    return it == keys.end() ? nullptr : &it->second;
  };
  const auto require = [&](const char* key, const char* name, const char* expected) -> const std::string& {
    const std::string* v = get(key);
    if (!v) throw InputError(fmt(path, ": missing key '", name, "' (expected ", expected, ")"));
    return *v;
  };
  if (const std::string* t = get("objecttype"); t && lowered(*t) != "image")
    throw InputError(fmt(path, ": field 'ObjectType' is '", shownText(*t), "' (expected Image)"));
  const int64_t ndims = parseIntField(require("ndims", "NDims", "2 or 3"), 2, 3, path, "NDims");
  const auto sizes = splitWords(require("dimsize", "DimSize", "one size per dimension"));
  if (int64_t(sizes.size()) != ndims)
    throw InputError(fmt(path, ": field 'DimSize' has ", sizes.size(), " values (expected ", ndims, ")"));
  d.info.dims = {1, 1, 1};
  for (int64_t a = 0; a < ndims; ++a)
    d.info.dims[size_t(a)] = parseIntField(sizes[size_t(a)], 1, std::numeric_limits<int64_t>::max(), path, "DimSize");

  static const std::map<std::string, FileType> types = {
      {"MET_UCHAR", FileType::U8},  {"MET_CHAR", FileType::I8},  {"MET_USHORT", FileType::U16},
      {"MET_SHORT", FileType::I16}, {"MET_UINT", FileType::U32}, {"MET_INT", FileType::I32},
      {"MET_FLOAT", FileType::F32}, {"MET_DOUBLE", FileType::F64}};
  const std::string& et = require("elementtype", "ElementType", "e.g. MET_SHORT");
  const auto t = types.find(et);
  if (t == types.end())
    throw InputError(fmt(path, ": field 'ElementType' is '", shownText(et),
                         "' (expected MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT or "
                         "MET_DOUBLE)"));
  d.type = t->second;

  if (const std::string* c = get("elementnumberofchannels"); c && parseIntField(*c, 1, 1 << 20, path,
                                                                                "ElementNumberOfChannels") != 1)
    throw InputError(fmt(path, ": field 'ElementNumberOfChannels' is ", *c, " (expected 1: a scalar volume)"));
  const std::string* sp = get("elementspacing");
  if (!sp) sp = get("elementsize");
  if (sp) {
    const auto v = parseNumberList(*sp, size_t(ndims), path, "ElementSpacing");
    for (int64_t a = 0; a < ndims; ++a) d.info.spacing[a] = v[size_t(a)];
  }
  const std::string* off = get("offset");
  if (!off) off = get("origin");
  if (!off) off = get("position");
  if (off) {
    const auto v = parseNumberList(*off, size_t(ndims), path, "Offset");
    for (int64_t a = 0; a < ndims; ++a) d.info.origin[a] = v[size_t(a)];
  }
  const std::string* tm = get("transformmatrix");
  if (!tm) tm = get("rotation");
  if (!tm) tm = get("orientation");
  if (tm) {
    const auto m = parseNumberList(*tm, size_t(ndims * ndims), path, "TransformMatrix");
    for (int64_t r = 0; r < ndims; ++r)
      for (int64_t c = 0; c < ndims; ++c)
        if (std::fabs(m[size_t(r * ndims + c)] - (r == c ? 1.0 : 0.0)) > 1e-6)
          throw InputError(fmt(path, ": field 'TransformMatrix' is not the identity (expected an axis-aligned "
                                     "volume: rotated volumes are not supported)"));
  }
  const std::string* msb = get("binarydatabyteordermsb");
  if (!msb) msb = get("elementbyteordermsb");
  if (msb) d.big_endian = parseBool(*msb, path, "BinaryDataByteOrderMSB");
  if (const std::string* c = get("compresseddata"); c && parseBool(*c, path, "CompressedData"))
    d.encoding = Encoding::Gzip;
  if (const std::string* hs = get("headersize")) {
    const int64_t v = parseIntField(*hs, -1, std::numeric_limits<int64_t>::max() / 2, path, "HeaderSize");
    h.skip_from_end = v == -1;
    h.header_size = v < 0 ? 0 : uint64_t(v);
    if (h.skip_from_end && d.encoding != Encoding::Raw)
      throw InputError(fmt(path, ": field 'HeaderSize' is -1 with CompressedData (expected -1 only for raw data)"));
  }

  if (!found_data_file)
    throw InputError(fmt(path, ": missing key 'ElementDataFile' (expected LOCAL or a file name, as the last key)"));
  const auto words = splitWords(data_file);
  if (words.empty())
    throw InputError(fmt(path, ": field 'ElementDataFile' is empty (expected LOCAL or a file name)"));
  if (words[0] == "LIST" || words.size() > 1 || data_file.find('%') != std::string::npos)
    throw InputError(fmt(path, ": field 'ElementDataFile' is '", shownText(data_file),
                         "' (expected LOCAL or one file name; file lists and patterns are not supported)"));
  h.local = lowered(words[0]) == "local";
  if (!h.local) {
    d.path = siblingPath(path, words[0]);
    d.offset = 0;
  }
  d.info.dtype = deviceTypeFor(d.type, false);
  validateVolumeInfo(d.info, path);
  return h;
}

std::unique_ptr<RegionReader> openMetaImage(const std::string& path) {
  MetaImageHeader h = parseMetaImageHeader(readFilePrefix(path, 1 << 20), path);
  DataDesc& d = h.desc;
  if (h.skip_from_end) {
    const uint64_t size = File::openRead(d.path).size();
    const uint64_t need = uint64_t(d.info.voxelCount()) * uint64_t(fileTypeBytes(d.type));
    if (size < need + d.offset)
      throw InputError(fmt(d.path, ": file is ", size, " bytes, but the ", d.info.dims[0], "x", d.info.dims[1], "x",
                           d.info.dims[2], " ", fileTypeName(d.type), " samples of ", path, " need ", need));
    d.offset = size - need;
  } else {
    d.offset += h.header_size;
  }
  return openDataDesc(d);
}

}  // namespace clvr
