// The host brick cache: the cache stage's least-recently-used set of bricks
// read from a BrickSource, kept within a byte budget, with the I/O counters
// that `--stats` reports (bytes_read, time_s.io, host_mem_peak).
#pragma once

#include <cstddef>
#include <cstdint>
#include <condition_variable>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "store/brick_source.h"

namespace clvr {

/// LRU cache of bricks. get() returns a shared pointer, so a brick handed out
/// stays valid after it is evicted. The budget governs the bytes the cache
/// itself holds (cachedBytes() <= budgetBytes()); liveBytes() counts, more
/// honestly, every brick buffer still alive, cached or held by a caller after
/// eviction, until its last pointer is released; peakBytes() is liveBytes()'s
/// high-water mark. get() is thread-safe, and reads of different bricks run
/// at once (the lock is released while one reads; a second get() of a brick
/// being read waits for that read), so two read-ahead threads (beside a GPU,
/// readAheadThreads) keep two cold reads in flight where one had waited
/// behind the other.
/// The buffer of the last evicted brick is kept (and counted, within the
/// budget) for the next read, so reads do not first-touch fresh pages.
class BrickCache {
 public:
  using Brick = std::shared_ptr<const std::vector<std::byte>>;

  /// Throws BudgetError if the source's largest brick exceeds `budget_bytes`.
  BrickCache(const BrickSource& src, uint64_t budget_bytes);
  BrickCache(const BrickCache&) = delete;
  BrickCache& operator=(const BrickCache&) = delete;

  /// Brick `brick`'s data box (see BrickSource::readBrick), from the cache or
  /// read now, evicting least-recently-used bricks to make room.
  Brick get(int64_t brick);

  /// True if `brick` is in the cache now (does not count as a use).
  bool contains(int64_t brick) const;
  /// The source this cache reads from.
  const BrickSource& source() const { return src_; }
  uint64_t budgetBytes() const { return budget_; }
  /// Bytes of the bricks the cache holds (their buffers' capacity).
  uint64_t cachedBytes() const;
  /// Bytes of every brick buffer still alive (cached, or evicted but held).
  uint64_t liveBytes() const;
  /// The highest liveBytes() so far.
  uint64_t peakBytes() const;
  /// Bytes read from the source.
  uint64_t bytesRead() const;
  /// Counts a brick of `bytes` copied straight from a source held in memory
  /// (BrickSource::residentSamples) as read: a miss of `bytes`, as get()
  /// would have read it.
  void countResidentCopy(uint64_t bytes);
  /// Seconds spent in BrickSource::readBrick.
  double ioSeconds() const;
  /// get() calls answered from the cache, and those that read.
  int64_t hits() const;
  int64_t misses() const;

 private:
  struct Accounting;  // shared with each brick's deleter, which may outlive the cache
  struct Entry {
    Brick data;
    std::list<int64_t>::iterator lru;  // position in lru_
    uint64_t held = 0;                 // the buffer's capacity, what it costs
    bool loading = false;              // its read is under way (not evictable, not yet valid)
  };

  const BrickSource& src_;
  uint64_t budget_;
  std::shared_ptr<Accounting> acct_;
  mutable std::mutex mutex_;
  std::condition_variable loaded_;  // a read finished (or failed)
  std::list<int64_t> lru_;  // most recently used first
  std::unordered_map<int64_t, Entry> entries_;
  uint64_t cached_ = 0;
  uint64_t bytes_read_ = 0;
  double io_seconds_ = 0.0;
  int64_t hits_ = 0;
  int64_t misses_ = 0;
};

}  // namespace clvr
