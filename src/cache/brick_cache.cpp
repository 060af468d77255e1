// LRU brick cache with honest accounting of live brick memory.
#include "cache/brick_cache.h"

#include <algorithm>
#include <atomic>
#include <chrono>

#include "util/error.h"

namespace clvr {

struct BrickCache::Accounting {
  std::atomic<uint64_t> live{0};
  std::atomic<uint64_t> peak{0};
  // The buffer of the last evicted brick, kept for the next read, so that a
  // read lands in pages already touched instead of fresh ones the kernel
  // must clear. Buffers are counted by capacity, the spare included.
  // Only a buffer the cache itself frees by evicting becomes the spare (one
  // a caller releases later is freed, as before).
  std::mutex spare_mutex;
  std::vector<std::byte>* spare = nullptr;
  bool keep_next = false;  // the next buffer freed is an evicted one

  ~Accounting() { delete spare; }
  uint64_t spareBytes() {
    std::lock_guard<std::mutex> lock(spare_mutex);
    return spare ? spare->capacity() : 0;
  }
  /// The deleter of a brick's buffer: kept as the spare, or freed.
  void recycle(std::vector<std::byte>* p) {
    {
      std::lock_guard<std::mutex> lock(spare_mutex);
      const bool keep = keep_next && !spare;
      keep_next = false;
      if (keep) {
        spare = p;
        return;
      }
    }
    release(p->capacity());
    delete p;
  }
  /// The next buffer freed (by the eviction about to happen) becomes the spare.
  void keepNext() {
    std::lock_guard<std::mutex> lock(spare_mutex);
    keep_next = true;
  }
  /// Frees the spare.
  void dropSpare() {
    std::vector<std::byte>* p = nullptr;
    {
      std::lock_guard<std::mutex> lock(spare_mutex);
      std::swap(p, spare);
    }
    if (p) release(p->capacity());
    delete p;
  }
  /// A buffer with room for `bytes`: the spare if there is one.
  std::vector<std::byte>* take(uint64_t bytes) {
    std::vector<std::byte>* p = nullptr;
    {
      std::lock_guard<std::mutex> lock(spare_mutex);
      std::swap(p, spare);
    }
    if (!p) p = new std::vector<std::byte>();
    const uint64_t before = p->capacity();
    p->reserve(size_t(bytes));
    add(p->capacity() - before);
    return p;
  }

  void add(uint64_t n) {
    const uint64_t now = live.fetch_add(n) + n;
    uint64_t p = peak.load();
    while (now > p && !peak.compare_exchange_weak(p, now)) {
    }
  }
  void release(uint64_t n) { live.fetch_sub(n); }
};

BrickCache::BrickCache(const BrickSource& src, uint64_t budget_bytes)
    : src_(src), budget_(budget_bytes), acct_(std::make_shared<Accounting>()) {
  int64_t largest = -1;
  for (int64_t i = 0; i < src_.brickCount(); ++i)
    if (largest < 0 || src_.brick(i).bytes > src_.brick(largest).bytes) largest = i;
  if (largest >= 0 && src_.brick(largest).bytes > budget_)
    throw BudgetError(fmt("brick cache: budget of ", budget_, " bytes is below the largest brick of ",
                          src_.describe(), " (brick ", largest, ", ", src_.brick(largest).bytes,
                          " bytes); raise the host memory budget or use smaller bricks"));
}

BrickCache::Brick BrickCache::get(int64_t brick) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (auto found = entries_.find(brick); found != entries_.end(); found = entries_.find(brick)) {
    if (found->second.loading) {  // another thread reads it: wait, then look again
      loaded_.wait(lock);
      continue;
    }
    ++hits_;
    lru_.splice(lru_.begin(), lru_, found->second.lru);
    return found->second.data;
  }
  ++misses_;
  const uint64_t bytes = src_.brick(brick).bytes;
  // Evict before allocating, so the peak reflects what must be alive at once
  // (the spare becomes the new brick's buffer, so it counts once). A brick
  // being read is not evicted: wait for it.
  while (cached_ + std::max(bytes, acct_->spareBytes()) > budget_) {
    if (lru_.empty()) {
      acct_->dropSpare();
      continue;
    }
    if (entries_.at(lru_.back()).loading) {
      loaded_.wait(lock);
      if (entries_.count(brick)) {  // another thread read it meanwhile: take that
        --misses_;
        lock.unlock();
        return get(brick);
      }
      continue;
    }
    const auto victim = entries_.find(lru_.back());
    cached_ -= victim->second.held;
    const bool freed = victim->second.data.use_count() == 1;  // under mutex_: no copy can appear
    if (freed) acct_->keepNext();
    entries_.erase(victim);
    lru_.pop_back();
  }
  std::shared_ptr<Accounting> acct = acct_;
  std::shared_ptr<std::vector<std::byte>> data(acct->take(bytes),
                                               [acct](std::vector<std::byte>* p) { acct->recycle(p); });
  // Counted and placed now, read with the lock released.
  lru_.push_front(brick);
  const uint64_t held = data->capacity();
  entries_.emplace(brick, Entry{data, lru_.begin(), held, true});
  cached_ += held;
  lock.unlock();
  const auto t0 = std::chrono::steady_clock::now();
  std::exception_ptr failed;
  try {
    src_.readBrick(brick, *data);
  } catch (...) {
    failed = std::current_exception();
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  lock.lock();
  Entry& e = entries_.at(brick);
  if (failed) {  // not kept: the next get() reads it again (and fails again)
    lru_.erase(e.lru);
    cached_ -= e.held;
    entries_.erase(brick);
  } else {
    e.loading = false;
    io_seconds_ += took;
    bytes_read_ += bytes;
  }
  loaded_.notify_all();
  if (failed) std::rethrow_exception(failed);
  return data;
}

bool BrickCache::contains(int64_t brick) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.count(brick) != 0;
}

uint64_t BrickCache::cachedBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cached_;
}

uint64_t BrickCache::liveBytes() const { return acct_->live.load(); }
uint64_t BrickCache::peakBytes() const { return acct_->peak.load(); }

void BrickCache::countResidentCopy(uint64_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  bytes_read_ += bytes;
  ++misses_;
}

uint64_t BrickCache::bytesRead() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_read_;
}

double BrickCache::ioSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return io_seconds_;
}

int64_t BrickCache::hits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hits_;
}

int64_t BrickCache::misses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return misses_;
}

}  // namespace clvr
