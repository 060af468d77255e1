// The one-pass, memory-bounded conversion of a volume into a brick store.
#include "store/volume_divider.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <xxhash.h>

#include "io/box_copy.h"
#include "io/file_io.h"
#include "store/brick_params.h"
#include "store/cell_ranges.h"
#include "store/manifest.h"
#include "store/value_histogram.h"
#include "store/value_range.h"
#include "util/error.h"

namespace clvr {

namespace fs = std::filesystem;

// Upper bound on the data extent of n consecutive bricks along axis a: their
// cores plus a ghost on each side, clamped to the volume.
static uint64_t dataExtent(const VolumeInfo& v, const ConvertOptions& opt, int64_t n, int a) {
  return uint64_t(std::min<int64_t>(v.dims[a], n * opt.brick_size + 2 * int64_t(opt.ghost)));
}

// Bytes of the data box of a tile of tx by ty bricks in one slab. Each
// extent is clamped to dims, so this is at most the volume's size (< 2^50).
static uint64_t tileBytes(const VolumeInfo& v, const ConvertOptions& opt, int64_t tx, int64_t ty) {
  return dataExtent(v, opt, tx, 0) * dataExtent(v, opt, ty, 1) * dataExtent(v, opt, 1, 2) *
         uint64_t(dtypeBytes(v.dtype));
}

uint64_t minConvertMemory(const VolumeInfo& v, const ConvertOptions& opt) { return 2 * tileBytes(v, opt, 1, 1); }

// Largest n in [1, hi] with fits(n), given fits(1) and fits monotonic.
template <typename Fits>
static int64_t largestFitting(int64_t hi, Fits fits) {
  int64_t lo = 1;
  while (lo < hi) {
    const int64_t mid = lo + (hi - lo + 1) / 2;
    if (fits(mid)) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

TilePlan planTiles(const VolumeInfo& v, const ConvertOptions& opt) {
  TilePlan p;
  p.brick_bytes = tileBytes(v, opt, 1, 1);
  const uint64_t need = minConvertMemory(v, opt);
  if (opt.mem_bytes < need)
    throw BudgetError(fmt("convert: memory budget of ", opt.mem_bytes, " bytes is below the minimum of ", need,
                          " bytes (two ", dataExtent(v, opt, 1, 0), "x", dataExtent(v, opt, 1, 1), "x",
                          dataExtent(v, opt, 1, 2), " ", dtypeName(v.dtype),
                          " bricks with ghosts: one read, one cut); raise the budget or use smaller bricks"));
  const int64_t gx = (v.dims[0] + opt.brick_size - 1) / opt.brick_size;
  const int64_t gy = (v.dims[1] + opt.brick_size - 1) / opt.brick_size;
  const auto fits = [&](int64_t tx, int64_t ty) { return tileBytes(v, opt, tx, ty) + p.brick_bytes <= opt.mem_bytes; };
  if (fits(gx, 1)) {
    p.tile_x = gx;
    p.tile_y = largestFitting(gy, [&](int64_t ty) { return fits(gx, ty); });
  } else {
    p.tile_x = largestFitting(gx, [&](int64_t tx) { return fits(tx, 1); });
  }
  p.read_bytes = tileBytes(v, opt, p.tile_x, p.tile_y);
  return p;
}

namespace {

// Removes the temporary directory unless the conversion completed.
struct RemoveOnError {
  std::string path;
  bool armed = true;
  ~RemoveOnError() {
    if (!armed) return;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

// Renames the finished directory into place without replacing anything that
// appeared at `to` meanwhile (plain rename() would replace an empty directory).
static void publish(const std::string& from, const std::string& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return;
  int err = errno;
  if (err == EINVAL || err == ENOSYS) {  // file system without RENAME_NOREPLACE
    std::error_code ec;
    if (fs::symlink_status(to, ec).type() != fs::file_type::not_found) err = EEXIST;
    else if (::rename(from.c_str(), to.c_str()) == 0) return;
    else err = errno;
  }
  if (err == EEXIST || err == ENOTEMPTY)
    throw InputError(fmt(to, ": exists; remove it or choose another name"));
  throw InputError(fmt(to, ": cannot rename ", from, " to it: ", errnoText(err)));
}

// The float32 histogram: the range from the bricks' ranges (the cores cover
// the volume, the data boxes lie in it), then each brick read back from
// `bricks_path` into `buf` (room for the largest) and its core binned.
// None when no sample is finite or the range is infinite.
static std::optional<ValueHistogram> floatHistogram(const Manifest& m, const std::string& bricks_path, std::byte* buf) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const BrickInfo& b : m.bricks)
    if (b.has_range) lo = std::min(lo, double(b.vmin)), hi = std::max(hi, double(b.vmax));
  if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) return std::nullopt;
  ValueHistogram h;
  h.lo = lo, h.hi = hi;
  h.bins.assign(size_t(kHistogramBins), 0);
  const File data = File::openRead(bricks_path);
  for (const BrickInfo& b : m.bricks) {
    if (!b.has_range) continue;  // all NaN: nothing to count
    CLVR_CHECK(data.readAt(b.offset, buf, b.bytes) == b.bytes, bricks_path, " is short at brick offset ", b.offset);
    h.addBox(buf, b.data, b.core, DType::F32);
  }
  return h;
}

ConvertReport convertToStore(const RegionReader& in, const std::string& out_dir, const ConvertOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const VolumeInfo& v = in.info();
  validateVolumeInfo(v, in.describe());
  validateBrickParams(opt.brick_size, opt.ghost, "convert");

  fs::path out = fs::path(out_dir).lexically_normal();
  if (!out.has_filename()) out = out.parent_path();  // "dir/" names "dir"
  if (out.empty()) throw InputError("convert: empty output name (expected a directory to create)");
  std::error_code ec;
  if (fs::symlink_status(out, ec).type() != fs::file_type::not_found)
    throw InputError(fmt(out.string(), ": exists; remove it or choose another name"));

  ConvertReport report;
  report.plan = planTiles(v, opt);
  const TilePlan& plan = report.plan;

  const std::string tmp = out.string() + ".tmp-" + std::to_string(::getpid());
  // A leftover of this name can only be from a crashed run that had our pid.
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec))
    throw InputError(fmt(tmp, ": cannot create the output directory: ", ec ? ec.message() : "it exists"));
  RemoveOnError guard{tmp};

  Manifest m;
  m.info = v;
  m.brick_size = opt.brick_size;
  m.ghost = opt.ghost;
  m.bricks = layoutBricks(v, opt.brick_size, opt.ghost);
  CLVR_CHECK(opt.store_version >= kOldestStoreVersion && opt.store_version <= kStoreVersion, opt.store_version);
  m.version = opt.store_version;
  const bool cells = m.version >= 2;

  File data = File::createNew((fs::path(tmp) / kBricksFile).string());
  std::optional<File> macro;
  if (cells) macro = File::createNew((fs::path(tmp) / kMacroFile).string());
  uint64_t macro_bytes = 0;
  // new[] without value-initialisation: pages are touched only when read into.
  std::unique_ptr<std::byte[]> tile(new std::byte[plan.read_bytes]);
  std::unique_ptr<std::byte[]> cut(new std::byte[plan.brick_bytes]);
  const int s = dtypeBytes(v.dtype);
  const int64_t B = opt.brick_size;
  const int64_t gx = (v.dims[0] + B - 1) / B, gy = (v.dims[1] + B - 1) / B, gz = (v.dims[2] + B - 1) / B;
  // Integer volumes count every value as the tiles pass; float32 bins in a
  // second pass over bricks.bin once the range is known (storedHistogram).
  std::optional<IntegerValueCounts> counts;
  const bool histogram = opt.histogram && m.version >= 2;  // version 1 predates it
  if (histogram && v.dtype != DType::F32) counts.emplace(v.dtype);
  uint64_t offset = 0;
  int64_t next_index = 0;
  uint64_t done_bytes = 0;  // core samples cut so far, for opt.progress
  for (int64_t bz = 0; bz < gz; ++bz)
    for (int64_t by0 = 0; by0 < gy; by0 += plan.tile_y)
      for (int64_t bx0 = 0; bx0 < gx; bx0 += plan.tile_x) {
        const int64_t bx1 = std::min(gx, bx0 + plan.tile_x), by1 = std::min(gy, by0 + plan.tile_y);
        const Box3 cores{{bx0 * B, by0 * B, bz * B},
                         {std::min(v.dims[0], bx1 * B), std::min(v.dims[1], by1 * B), std::min(v.dims[2], (bz + 1) * B)}};
        const Box3 tile_box = growClamped(cores, opt.ghost, v.dims);
        const uint64_t tile_bytes = uint64_t(tile_box.count()) * uint64_t(s);
        CLVR_CHECK(tile_bytes <= plan.read_bytes, tile_bytes, " > ", plan.read_bytes);
        in.readBox(tile_box, tile.get());
        report.bytes_read += tile_bytes;
        if (counts) counts->addBox(tile.get(), tile_box, cores);
        done_bytes += uint64_t(cores.count()) * uint64_t(s);
        for (int64_t by = by0; by < by1; ++by)
          for (int64_t bx = bx0; bx < bx1; ++bx) {
            const int64_t index = (bz * gy + by) * gx + bx;
            // Tiles cover whole rows or parts of one row, so bricks come in index order.
            CLVR_CHECK(index == next_index, index, " != ", next_index);
            ++next_index;
            BrickInfo& b = m.bricks[size_t(index)];
            const std::byte* bytes = tile.get();
            if (!(b.data == tile_box)) {
              copyBox(tile.get(), tile_box, cut.get(), b.data, b.data, s);
              bytes = cut.get();
            }
            const ValueRange r = computeRange(bytes, uint64_t(b.data.count()), v.dtype);
            b.has_range = r.valid;
            b.vmin = r.min;
            b.vmax = r.max;
            b.hash = XXH3_64bits(bytes, size_t(b.bytes));
            b.offset = offset;
            data.write(bytes, b.bytes);
            offset += b.bytes;
            if (cells) {
              const std::vector<std::byte> rec = encodeCellRecord(macroRanges(bytes, b.data, b.core, v.dtype));
              macro->write(rec.data(), rec.size());
              macro_bytes += rec.size();
            }
          }
        if (opt.progress) opt.progress(done_bytes, v.bytes());
      }
  data.sync();
  data.close();
  if (macro) {
    macro->sync();
    macro->close();
  }
  tile.reset();
  uint64_t histogram_bytes = 0;
  if (histogram) {
    const std::optional<ValueHistogram> h =
        counts ? counts->histogram(kHistogramBins) : floatHistogram(m, (fs::path(tmp) / kBricksFile).string(), cut.get());
    if (h) histogram_bytes = writeHistogramFile(*h, tmp);
  }
  cut.reset();

  File mf = File::createNew((fs::path(tmp) / kManifestFile).string());
  writeManifest(m, mf);
  mf.sync();
  const uint64_t manifest_bytes = mf.size();
  mf.close();
  syncDirectory(tmp);

  publish(tmp, out.string());
  guard.armed = false;
  // Make the rename itself durable.
  syncDirectory(out.has_parent_path() ? out.parent_path().string() : std::string("."));

  report.bytes_written = offset + macro_bytes + manifest_bytes + histogram_bytes;
  report.bricks = int64_t(m.bricks.size());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace clvr
