// MetaImage volumes (.mha with the data after the header, .mhd naming a data
// file): a hand-written parser of the "Key = Value" header (ITK's MetaIO is
// not packaged in Debian 12 apart from ITK itself) and a RegionReader that
// streams raw or zlib-compressed samples.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "io/region_reader.h"
#include "io/sample_reader.h"

namespace clvr {

/// A parsed MetaImage header.
struct MetaImageHeader {
  DataDesc desc;               ///< offset is where LOCAL data starts; 0 for a data file until HeaderSize applies
  bool local = false;          ///< ElementDataFile = LOCAL
  bool skip_from_end = false;  ///< HeaderSize = -1: the data is the file's last bytes (raw only)
  uint64_t header_size = 0;    ///< HeaderSize: bytes of the data file to skip
};

/// Parses `text`, the first bytes of MetaImage file `path`. Keys read:
/// ObjectType (Image), NDims (2 or 3), DimSize, ElementType (MET_UCHAR,
/// MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT,
/// MET_DOUBLE), ElementSpacing (else ElementSize), Offset (or Origin,
/// Position), BinaryDataByteOrderMSB / ElementByteOrderMSB, CompressedData,
/// ElementNumberOfChannels (1), HeaderSize, TransformMatrix (identity only;
/// a rotation throws), and ElementDataFile, which must come last: LOCAL or
/// one file name (LIST and patterns throw). Other keys are ignored. Throws
/// InputError naming `path` and the key. Touches no file.
MetaImageHeader parseMetaImageHeader(const std::string& text, const std::string& path);

/// Opens the MetaImage at `path` as a RegionReader of the device type.
std::unique_ptr<RegionReader> openMetaImage(const std::string& path);

}  // namespace clvr
