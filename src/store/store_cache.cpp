// Cache keys, LRU eviction by marker times, and atomic creation.
#include "store/store_cache.h"

#include "store/cell_ranges.h"

#include <sys/stat.h>
#include <sys/statvfs.h>
#include <signal.h>
#include <xxhash.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>

#include "store/manifest.h"
#include "store/pyramid.h"
#include "store/store_source.h"
#include "store/store_writer.h"
#include "store/value_histogram.h"
#include "util/byte_size.h"
#include "util/cache_dir.h"
#include "util/error.h"

namespace clvr {

namespace fs = std::filesystem;

static constexpr const char* kMarker = "last-used";
static constexpr uint64_t kManifestBytesPerBrick = 160;

StoreCacheConfig storeCacheConfigFromEnv() {
  StoreCacheConfig c;
  const fs::path root = cacheRoot();
  if (!root.empty()) c.dir = root / "stores";
  if (const char* b = std::getenv("CLVR_STORE_CACHE"); b && *b) {
    if (std::string(b) == "0") c.dir.clear();
    else c.budget = parseBytes(b, "CLVR_STORE_CACHE");
  }
  return c;
}

std::string storeCacheKey(const std::vector<std::string>& files, const std::string& extra) {
  std::string id = fmt("clvr-store-cache|", kStoreFormat, "|", kStoreVersion, "|", extra);
  for (const std::string& f : files) {
    struct stat st {};
    if (::stat(f.c_str(), &st) != 0) {
      const int err = errno;
      throw InputError(fmt(f, ": cannot access the file: ", errnoText(err)));
    }
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(f, ec);
    id += fmt("|", ec ? f : canon.string(), "|", uint64_t(st.st_size), "|",
              int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec);
  }
  return hashHex(XXH3_64bits(id.data(), id.size()));
}

uint64_t expectedStoreBytes(const VolumeInfo& v, const ConvertOptions& opt) {
  uint64_t total = 0;
  const int levels = autoLevels(v, opt.brick_size);
  for (int l = 0; l <= levels; ++l) {
    const std::vector<BrickInfo> bricks = layoutBricks(l == 0 ? v : levelInfo(v, l), opt.brick_size, opt.ghost);
    for (const BrickInfo& b : bricks)
      total += b.bytes + kManifestBytesPerBrick + (opt.store_version >= 2 ? cellRecordBytes(b.core) : 0);
  }
  // histogram.json: each bin's count at most 20 digits and a comma, plus its other fields.
  if (opt.histogram && opt.store_version >= 2) total += uint64_t(kHistogramBins) * 21 + 256;
  return total;
}

static uint64_t treeBytes(const fs::path& dir) {
  uint64_t n = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) n += it->file_size(ec);
  return n;
}

static void markUsed(const fs::path& store) {
  const fs::path marker = store / kMarker;
  std::error_code ec;
  if (!fs::exists(marker, ec)) std::ofstream(marker).put('\n');
  fs::last_write_time(marker, fs::file_time_type::clock::now(), ec);
}

uint64_t StoreCache::budget() const {
  if (config_.budget > 0) return config_.budget;
  std::error_code ec;
  fs::create_directories(config_.dir, ec);
  struct statvfs sv {};
  if (::statvfs(config_.dir.c_str(), &sv) != 0) return 0;
  uint64_t held = 0;
  for (const CachedStore& s : stores()) held += s.bytes;
  return uint64_t(kStoreCacheFreeShare * double(uint64_t(sv.f_bavail) * uint64_t(sv.f_frsize) + held));
}

std::string StoreCache::storePath(const std::string& key) const { return (config_.dir / (key + ".clvr")).string(); }

bool StoreCache::lookup(const std::string& key) const {
  const std::string p = storePath(key);
  if (!isStore(p)) return false;
  markUsed(p);
  return true;
}

std::vector<CachedStore> StoreCache::stores() const {
  std::vector<CachedStore> out;
  std::error_code ec;
  for (fs::directory_iterator it(config_.dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path p = it->path();
    if (p.extension() != ".clvr" || !it->is_directory(ec)) continue;
    CachedStore s;
    s.path = p.string();
    s.bytes = treeBytes(p);
    std::error_code e2;
    s.used = fs::last_write_time(p / kMarker, e2);
    if (e2) s.used = fs::last_write_time(p, e2);
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const CachedStore& a, const CachedStore& b) { return a.used < b.used; });
  return out;
}

void StoreCache::removeStalePartials() const {
  std::error_code ec;
  for (fs::directory_iterator it(config_.dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const size_t at = name.rfind(".partial-");
    if (at == std::string::npos) continue;
    const long pid = std::strtol(name.c_str() + at + 9, nullptr, 10);
    if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) {
      std::error_code e2;
      fs::remove_all(it->path(), e2);
    }
  }
}

bool StoreCache::makeRoom(uint64_t bytes) const {
  const uint64_t limit = budget();
  if (bytes > limit) return false;
  removeStalePartials();
  std::vector<CachedStore> all = stores();
  uint64_t held = 0;
  for (const CachedStore& s : all) held += s.bytes;
  for (size_t i = 0; i < all.size() && held + bytes > limit; ++i) {
    std::error_code ec;
    fs::remove_all(all[i].path, ec);
    if (!ec) held -= all[i].bytes;
  }
  return true;
}

std::string StoreCache::create(const std::string& key, const RegionReader& in, const ConvertOptions& opt) const {
  fs::create_directories(config_.dir);
  const std::string p = storePath(key);
  try {
    writeStore(in, p, opt, 0);
  } catch (const fs::filesystem_error&) {
    if (!isStore(p)) throw;  // else another render made the same store first: use it
  }
  markUsed(p);
  return p;
}

}  // namespace clvr
