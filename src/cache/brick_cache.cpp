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
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(brick);
  if (found != entries_.end()) {
    ++hits_;
    lru_.splice(lru_.begin(), lru_, found->second.lru);
    return found->second.data;
  }
  ++misses_;
  const uint64_t bytes = src_.brick(brick).bytes;
  // Evict before allocating, so the peak reflects what must be alive at once.
  while (cached_ + bytes > budget_) {
    CLVR_CHECK(!lru_.empty(), "budget ", budget_, " cannot hold brick ", brick);
    const auto victim = entries_.find(lru_.back());
    cached_ -= src_.brick(victim->first).bytes;
    entries_.erase(victim);
    lru_.pop_back();
  }
  std::shared_ptr<Accounting> acct = acct_;
  acct->add(bytes);
  std::shared_ptr<std::vector<std::byte>> data(new std::vector<std::byte>(), [acct, bytes](std::vector<std::byte>* p) {
    acct->release(bytes);
    delete p;
  });
  const auto t0 = std::chrono::steady_clock::now();
  src_.readBrick(brick, *data);
  io_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bytes_read_ += bytes;
  lru_.push_front(brick);
  entries_.emplace(brick, Entry{data, lru_.begin()});
  cached_ += bytes;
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
