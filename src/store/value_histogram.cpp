// Counting, storing and reading value histograms (format in value_histogram.h).
#include "store/value_histogram.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>
#include <xxhash.h>

#include "io/file_io.h"
#include "io/json_fields.h"
#include "store/manifest.h"
#include "util/error.h"

namespace clvr {
namespace {

/// Calls fn(pointer to the first sample, count) for each x-row of `core` in
/// `data` (holding `data_box`).
template <typename T, typename Fn>
void forEachRow(const std::byte* data, const Box3& data_box, const Box3& core, Fn fn) {
  const T* v = reinterpret_cast<const T*>(data);
  const int64_t nx = data_box.extent(0), ny = data_box.extent(1);
  for (int64_t z = core.lo[2]; z < core.hi[2]; ++z)
    for (int64_t y = core.lo[1]; y < core.hi[1]; ++y) {
      const int64_t row = ((z - data_box.lo[2]) * ny + (y - data_box.lo[1])) * nx + (core.lo[0] - data_box.lo[0]);
      fn(v + row, size_t(core.extent(0)));
    }
}

template <typename T>
void addRows(const std::byte* data, const Box3& data_box, const Box3& core, ValueHistogram& h) {
  // binOf with the scale hoisted: the same arithmetic, once per sample.
  const double lo = h.lo, scale = h.hi > h.lo ? double(h.bins.size()) / (h.hi - h.lo) : 0.0;
  const size_t last = h.bins.size() - 1;
  forEachRow<T>(data, data_box, core, [&](const T* v, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      const double x = double(v[i]);
      if (!(x == x)) continue;
      const double at = (x - lo) * scale;
      h.bins[std::min(last, size_t(at > 0.0 ? at : 0.0))]++;
    }
  });
}

uint64_t histogramHash(const ValueHistogram& h) {
  std::vector<unsigned char> bytes(16 + 8 * h.bins.size());
  // Little-endian hosts only, as the rest of the store format.
  std::memcpy(bytes.data(), &h.lo, 8);
  std::memcpy(bytes.data() + 8, &h.hi, 8);
  if (!h.bins.empty()) std::memcpy(bytes.data() + 16, h.bins.data(), 8 * h.bins.size());
  return XXH3_64bits(bytes.data(), bytes.size());
}

}  // namespace

double ValueHistogram::percentile(double p) const {
  const uint64_t all = total();
  if (all == 0 || bins.empty()) return lo;
  const double want = p * double(all);
  uint64_t below = 0;
  for (size_t i = 0; i < bins.size(); ++i) {
    if (double(below + bins[i]) >= want) {
      // Linear within the bin.
      const double f = bins[i] ? (want - double(below)) / double(bins[i]) : 0.0;
      return lo + (hi - lo) * (double(i) + f) / double(bins.size());
    }
    below += bins[i];
  }
  return hi;
}

uint64_t ValueHistogram::total() const {
  uint64_t t = 0;
  for (const uint64_t b : bins) t += b;
  return t;
}

void ValueHistogram::addBox(const std::byte* data, const Box3& data_box, const Box3& core, DType dtype) {
  switch (dtype) {
    case DType::U8: addRows<uint8_t>(data, data_box, core, *this); break;
    case DType::U16: addRows<uint16_t>(data, data_box, core, *this); break;
    case DType::I16: addRows<int16_t>(data, data_box, core, *this); break;
    case DType::F32: addRows<float>(data, data_box, core, *this); break;
  }
}

IntegerValueCounts::IntegerValueCounts(DType dtype) : dtype_(dtype) {
  CLVR_CHECK(dtype != DType::F32);
  offset_ = dtype == DType::I16 ? 32768 : 0;
  counts_.assign(dtype == DType::U8 ? 256 : 65536, 0);
}

void IntegerValueCounts::addBox(const std::byte* data, const Box3& data_box, const Box3& core) {
  const auto count = [&](auto tag) {
    using T = decltype(tag);
    forEachRow<T>(data, data_box, core, [&](const T* v, size_t n) {
      for (size_t i = 0; i < n; ++i) counts_[size_t(int64_t(v[i]) + offset_)]++;
    });
  };
  if (dtype_ == DType::U8) count(uint8_t{});
  else if (dtype_ == DType::U16) count(uint16_t{});
  else count(int16_t{});
}

std::optional<ValueHistogram> IntegerValueCounts::histogram(int bins) const {
  const auto first = std::find_if(counts_.begin(), counts_.end(), [](uint64_t c) { return c != 0; });
  if (first == counts_.end()) return std::nullopt;
  const auto last = std::find_if(counts_.rbegin(), counts_.rend(), [](uint64_t c) { return c != 0; });
  ValueHistogram h;
  h.lo = double(int64_t(first - counts_.begin()) - offset_);
  h.hi = double(int64_t(counts_.rend() - last - 1) - offset_);
  h.bins.assign(size_t(bins), 0);
  for (size_t i = 0; i < counts_.size(); ++i)
    if (counts_[i]) h.bins[h.binOf(double(int64_t(i) - offset_))] += counts_[i];
  return h;
}

std::optional<ValueHistogram> scanSourceHistogram(const BrickSource& src, int bins) {
  const DType dtype = src.info().dtype;
  std::vector<std::byte> buf;
  if (dtype != DType::F32) {
    IntegerValueCounts counts(dtype);
    for (int64_t i = 0; i < src.brickCount(); ++i) {
      src.readBrick(i, buf);
      counts.addBox(buf.data(), src.brick(i).data, src.brick(i).core);
    }
    return counts.histogram(bins);
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    src.readBrick(i, buf);
    forEachRow<float>(buf.data(), src.brick(i).data, src.brick(i).core, [&](const float* v, size_t n) {
      for (size_t k = 0; k < n; ++k)
        if (v[k] == v[k]) lo = std::min(lo, double(v[k])), hi = std::max(hi, double(v[k]));
    });
  }
  if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) return std::nullopt;
  ValueHistogram h;
  h.lo = lo, h.hi = hi;
  h.bins.assign(size_t(bins), 0);
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    src.readBrick(i, buf);
    h.addBox(buf.data(), src.brick(i).data, src.brick(i).core, dtype);
  }
  return h;
}

uint64_t writeHistogramFile(const ValueHistogram& h, const std::string& dir) {
  nlohmann::ordered_json j;
  j["lo"] = h.lo;
  j["hi"] = h.hi;
  j["bins"] = h.bins;
  j["hash"] = hashHex(histogramHash(h));
  const std::string text = j.dump() + "\n";
  File f = File::createNew((std::filesystem::path(dir) / kHistogramFile).string());
  f.write(text.data(), text.size());
  f.sync();
  f.close();
  return text.size();
}

std::optional<ValueHistogram> readHistogramFile(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / kHistogramFile).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  const nlohmann::json j = readJsonObject(path);
  rejectUnknownFields(j, {"lo", "hi", "bins", "hash"}, path);
  ValueHistogram h;
  const auto number = [&](const char* key) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number() || !std::isfinite(it->get<double>()))
      throw InputError(fmt(path, ": field '", key, "' must be a finite number"));
    return it->get<double>();
  };
  h.lo = number("lo");
  h.hi = number("hi");
  const auto bins = j.find("bins");
  if (bins == j.end() || !bins->is_array() || bins->empty() ||
      !std::all_of(bins->begin(), bins->end(), [](const nlohmann::json& b) { return b.is_number_unsigned(); }))
    throw InputError(fmt(path, ": field 'bins' must be a non-empty list of counts"));
  if (!(h.lo <= h.hi)) throw InputError(fmt(path, ": lo ", h.lo, " is above hi ", h.hi));
  h.bins = bins->get<std::vector<uint64_t>>();
  const std::string want = hashHex(histogramHash(h));
  const std::string got = requireString(j, "hash", path);
  if (got != want)
    throw InputError(fmt(path, ": hash is ", got, " but its contents hash to ", want, " (damaged histogram)"));
  return h;
}

}  // namespace clvr
