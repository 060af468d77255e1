// NRRD volumes (.nrrd with attached data, .nhdr with a detached data file):
// a hand-written header parser (see README.md, "Formats", for why not Teem)
// and a RegionReader that streams the raw or gzip-encoded samples.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "io/region_reader.h"
#include "io/sample_reader.h"

namespace clvr {

/// A parsed NRRD header.
struct NrrdHeader {
  DataDesc desc;                ///< offset is the attached data's start; fixed up by openNrrd for detached data
  bool detached = false;        ///< a "data file" field names another file
  bool skip_from_end = false;   ///< "byte skip: -1": the data is the file's last bytes (raw only)
  int64_t line_skip = 0;        ///< lines of the data file to skip before byte skip
  uint64_t byte_skip = 0;
};

/// Parses `text`, the first bytes of NRRD file `path` (the header and possibly
/// data after it). Fields read: magic NRRD0001..NRRD0005, type, dimension (3,
/// or 2 for one slice), sizes, endian, encoding (raw, gzip/gz), spacings or
/// space directions (diagonal only: a rotation throws InputError), space
/// origin, data file (one file; LIST and patterns throw), byte skip, line
/// skip; comments, key/value pairs and descriptive fields (kinds, units,
/// labels, centers...) are ignored. Throws InputError naming `path` and the
/// field on any bad or unsupported value. Touches no file.
NrrdHeader parseNrrdHeader(const std::string& text, const std::string& path);

/// Opens the NRRD at `path` (parseNrrdHeader on its first 1 MiB, then the
/// data file) as a RegionReader of the device type (converting_reader.h).
std::unique_ptr<RegionReader> openNrrd(const std::string& path);

}  // namespace clvr
