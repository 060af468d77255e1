// Gathering and printing what `clvr info` shows.
#include "store/volume_summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "store/pyramid.h"
#include "store/source_region_reader.h"
#include "store/store_source.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

uint64_t bytesUnder(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return fs::is_regular_file(path, ec) ? fs::file_size(path, ec) : 0;
  uint64_t total = 0;
  for (auto it = fs::recursive_directory_iterator(path, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  return total;
}

/// The manifest's "version", read from its first line (the header precedes the bricks).
int manifestVersion(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "manifest.json");
  std::string head(4096, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  std::smatch m;
  return std::regex_search(head, m, std::regex("\"version\"\\s*:\\s*([0-9]+)")) ? std::stoi(m[1]) : 0;
}

std::string humanBytes(uint64_t b) {
  const char* unit[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = double(b);
  int u = 0;
  while (v >= 1024.0 && u < 4) v /= 1024.0, ++u;
  std::ostringstream s;
  s.precision(u == 0 ? 0 : 3);
  s << v << " " << unit[u];
  return s.str();
}

/// One pass over the whole volume in z-slabs of at most ~64 MiB: the range,
/// then (second pass over the same slabs only when the type's range is not
/// fixed) the histogram. Integer types bin over the values' range directly.
void scanVolume(const RegionReader& reader, int nbins, VolumeSummary& s) {
  const VolumeInfo& v = reader.info();
  const uint64_t slice = uint64_t(v.dims[0]) * uint64_t(v.dims[1]) * uint64_t(dtypeBytes(v.dtype));
  const int64_t slab = std::max<int64_t>(1, int64_t((uint64_t(64) << 20) / std::max<uint64_t>(slice, 1)));
  std::vector<std::byte> buf;
  const auto forEachSlab = [&](const auto& fn) {
    for (int64_t z = 0; z < v.dims[2]; z += slab) {
      Box3 box{{0, 0, z}, {v.dims[0], v.dims[1], std::min(v.dims[2], z + slab)}};
      buf.resize(size_t(box.count()) * size_t(dtypeBytes(v.dtype)));
      reader.readBox(box, buf.data());
      fn(size_t(box.count()));
    }
  };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  forEachSlab([&](size_t n) {
    for (size_t i = 0; i < n; ++i) {
      double x = 0.0;
      switch (v.dtype) {
        case DType::U8: x = double(reinterpret_cast<const uint8_t*>(buf.data())[i]); break;
        case DType::U16: x = double(reinterpret_cast<const uint16_t*>(buf.data())[i]); break;
        case DType::I16: x = double(reinterpret_cast<const int16_t*>(buf.data())[i]); break;
        case DType::F32: x = double(reinterpret_cast<const float*>(buf.data())[i]); break;
      }
      if (x == x) lo = std::min(lo, x), hi = std::max(hi, x);
    }
  });
  if (!(lo <= hi)) return;  // no finite value
  s.range = std::array<double, 2>{lo, hi};
  ValueHistogram h;
  h.lo = lo, h.hi = hi;
  h.bins.assign(size_t(nbins), 0);
  forEachSlab([&](size_t n) {
    const Box3 box{{0, 0, 0}, {v.dims[0], v.dims[1], int64_t(n) / (v.dims[0] * v.dims[1])}};
    h.addBox(buf.data(), box, box, v.dtype);
  });
  s.histogram = std::move(h);
}

}  // namespace

VolumeSummary summarizeVolume(const std::string& path, const RawFlags& raw, bool scan, int bins) {
  VolumeSummary s;
  s.path = path;
  s.bytes_on_disk = bytesUnder(path);
  if (isStore(path)) {
    const auto levels = openPyramid(path);
    const StoreSource& st = *levels[0];
    s.kind = "store";
    s.info = st.info();
    s.store_version = manifestVersion(path);
    s.brick_size = st.brickSize();
    s.ghost = st.ghost();
    s.bricks = st.brickCount();
    for (const auto& l : levels) s.level_dims.push_back(l->info().dims);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int64_t i = 0; i < st.brickCount(); ++i) {
      const BrickInfo& b = st.brick(i);
      if (!b.has_range) {
        ++s.empty_bricks;
        continue;
      }
      lo = std::min(lo, double(b.vmin)), hi = std::max(hi, double(b.vmax));
    }
    if (lo <= hi) s.range = std::array<double, 2>{lo, hi};
    if (scan) {
      // Level 0 read as a region reader; a cache of one brick row per slab
      // suffices since slabs are read in z order.
      uint64_t largest = 0;
      for (int64_t i = 0; i < st.brickCount(); ++i) largest = std::max(largest, st.brick(i).bytes);
      const SourceRegionReader reader(st, std::max<uint64_t>(largest, uint64_t(256) << 20));
      scanVolume(reader, bins, s);
    } else {
      s.histogram = readHistogramFile(path);
      s.histogram_stored = s.histogram.has_value();
    }
    return s;
  }
  const std::unique_ptr<RegionReader> reader = openVolume(path, raw);
  s.kind = reader->describe();
  s.info = reader->info();
  if (scan) scanVolume(*reader, bins, s);
  return s;
}

nlohmann::json VolumeSummary::toJson() const {
  nlohmann::json j;
  j["path"] = path;
  j["kind"] = kind;
  j["dims"] = info.dims;
  j["dtype"] = dtypeName(info.dtype);
  j["spacing"] = {info.spacing.x, info.spacing.y, info.spacing.z};
  j["origin"] = {info.origin.x, info.origin.y, info.origin.z};
  j["bytes_decoded"] = info.bytes();
  j["bytes_on_disk"] = bytes_on_disk;
  if (kind == "store") {
    j["store_version"] = store_version;
    j["brick_size"] = brick_size;
    j["ghost"] = ghost;
    j["bricks"] = bricks;
    j["empty_bricks"] = empty_bricks;
    j["levels"] = level_dims;
  }
  j["range"] = range ? nlohmann::json{(*range)[0], (*range)[1]} : nlohmann::json(nullptr);
  if (histogram) {
    j["histogram"] = {{"lo", histogram->lo}, {"hi", histogram->hi}, {"bins", histogram->bins},
                      {"source", histogram_stored ? "stored" : "scan"}};
    j["percentiles"] = {{"p1", histogram->percentile(0.01)}, {"p50", histogram->percentile(0.5)},
                        {"p99", histogram->percentile(0.99)}};
  }
  return j;
}

std::string VolumeSummary::toText() const {
  std::ostringstream o;
  o << path << ": " << kind << "\n";
  o << "  dims      " << info.dims[0] << " x " << info.dims[1] << " x " << info.dims[2] << " (" << info.voxelCount()
    << " samples, " << humanBytes(info.bytes()) << " decoded)\n";
  o << "  dtype     " << dtypeName(info.dtype) << "\n";
  o << "  spacing   " << info.spacing.x << ", " << info.spacing.y << ", " << info.spacing.z << "\n";
  o << "  origin    " << info.origin.x << ", " << info.origin.y << ", " << info.origin.z << "\n";
  if (kind == "store") {
    o << "  format    clvr-store version " << store_version << "\n";
    o << "  bricks    " << bricks << " of " << brick_size << "^3 samples, ghost " << ghost << " (" << empty_bricks
      << " without a value)\n";
    o << "  levels    " << level_dims.size();
    for (size_t l = 0; l < level_dims.size(); ++l)
      o << (l ? ", " : ": ") << level_dims[l][0] << "x" << level_dims[l][1] << "x" << level_dims[l][2];
    o << "\n";
  }
  if (range)
    o << "  range     " << (*range)[0] << " .. " << (*range)[1] << "\n";
  else
    o << "  range     " << (kind == "store" ? "none (no finite value)" : "not read (give --scan)") << "\n";
  if (histogram)
    o << "  histogram " << histogram->bins.size() << (histogram_stored ? " bins (stored)" : " bins (scanned)") << "; 1% " << histogram->percentile(0.01) << ", median "
      << histogram->percentile(0.5) << ", 99% " << histogram->percentile(0.99) << "\n";
  o << "  on disk   " << humanBytes(bytes_on_disk) << "\n";
  return o.str();
}

}  // namespace clvr
