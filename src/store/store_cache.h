// The store cache: stores that `clvr render` converted from inputs it cannot
// read in place cheaply (compressed, image slices), kept under the cache root
// (util/cache_dir.h) in `stores/`, keyed by the input files' paths, sizes and
// modification times, bounded in bytes, least recently used removed first.
//
// Layout: `stores/<16 hex digits>.clvr/` is a complete store with its pyramid
// (written by writeStore, so it appears whole or not at all) holding a
// `last-used` file whose modification time is the store's last use. A
// `*.partial-<pid>` directory is a store being written; one whose process is
// gone is removed by the next eviction.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/region_reader.h"
#include "store/volume_divider.h"

namespace clvr {

/// The default budget's share of the free disk space (plus what the cache
/// already holds) when CLVR_STORE_CACHE is not set.
constexpr double kStoreCacheFreeShare = 0.25;

/// Where the cache lives and how many bytes it may hold.
struct StoreCacheConfig {
  std::filesystem::path dir;  ///< empty: no cache (no cache root, or CLVR_STORE_CACHE=0)
  uint64_t budget = 0;        ///< 0: kStoreCacheFreeShare of the free space, measured when needed
};

/// cacheRoot()/stores and CLVR_STORE_CACHE (bytes, "2G" etc.; "0" turns the
/// cache off). Throws InputError on a malformed CLVR_STORE_CACHE.
StoreCacheConfig storeCacheConfigFromEnv();

/// The cache key: XXH3-64 over the store format version, each file's
/// canonical path, size and modification time (ns), and `extra` (whatever
/// else changes the samples, e.g. raw flags), as 16 hex digits. Throws
/// InputError if a file cannot be stat'ed.
std::string storeCacheKey(const std::vector<std::string>& files, const std::string& extra);

/// The bytes a store of `v` with its auto pyramid takes (bricks.bin of every
/// level plus a manifest estimate), to make room before converting.
uint64_t expectedStoreBytes(const VolumeInfo& v, const ConvertOptions& opt);

/// One cached store.
struct CachedStore {
  std::string path;
  uint64_t bytes = 0;
  std::filesystem::file_time_type used;
};

/// The cache directory's stores and the operations on them.
class StoreCache {
 public:
  explicit StoreCache(StoreCacheConfig config) : config_(std::move(config)) {}

  bool enabled() const { return !config_.dir.empty(); }
  const std::filesystem::path& dir() const { return config_.dir; }
  /// The budget in bytes (measures the free space when none was configured).
  uint64_t budget() const;
  /// Where the store of `key` is or will be.
  std::string storePath(const std::string& key) const;
  /// True if a complete store of `key` exists; marks it used now.
  bool lookup(const std::string& key) const;
  /// Removes partial stores of dead processes, then least recently used
  /// stores until `bytes` more fit the budget. False (removing nothing) if
  /// `bytes` alone exceeds the budget.
  bool makeRoom(uint64_t bytes) const;
  /// Converts `in` into the store of `key` with its auto pyramid (writeStore:
  /// atomic, nothing left on error) and marks it used; returns its path. If
  /// another process created it meanwhile, keeps that one.
  std::string create(const std::string& key, const RegionReader& in, const ConvertOptions& opt) const;
  /// The complete stores, least recently used first.
  std::vector<CachedStore> stores() const;

 private:
  void removeStalePartials() const;

  StoreCacheConfig config_;
};

}  // namespace clvr
