// The read-ahead threads and the staging pool.
#include "render/opencl/prefetcher.h"

#include "util/error.h"

namespace clvr {

namespace {

/// Staging arenas that pools left behind (see StagingPool).
SpareBuffers& spareArenas() {
  // Never destroyed: a pool destroyed during static destruction (a renderer
  // held by a global) still finds it.
  static SpareBuffers* s = new SpareBuffers(kSpareStagingBytes);
  return *s;
}

}  // namespace

StagingPool::~StagingPool() { spareArenas().give(std::move(arena_)); }

uint64_t StagingPool::allocatedBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return arena_ ? capacity_ : 0;
}

std::byte* StagingPool::data() {
  std::lock_guard<std::mutex> lock(mutex_);
  // A spare of exactly this size: a larger one would hold more than the
  // pool's share of --host-mem allows.
  if (!arena_) arena_ = spareArenas().take(capacity_);
  return arena_.data();
}

struct Prefetcher::Slot {
  Staged staged;
  bool ready = false;
  bool gate_open = false;
  cl::Event answer;
  const cl_uint* visible = nullptr;
  size_t offset = SIZE_MAX;  ///< its bytes in the arena (SIZE_MAX: none)
};

Prefetcher::Prefetcher(Plan plan, StagingPool& pool, int threads)
    : plan_(std::move(plan)), pool_(pool), slots_(plan_.count) {
  CLVR_CHECK(pool.capacity() >= 1 && threads >= 1);
  for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { run(); });
}

Prefetcher::~Prefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancel_ = true;
  }
  changed_.notify_all();
  for (auto& t : threads_) t.join();
  for (Taken& t : taken_)
    if (t.upload()) t.upload.wait();  // the device may still be reading the arena
  for (Slot& s : slots_)
    if (s.gate_open) s.answer.wait();  // ... or writing an answer into the caller's frame
}

size_t Prefetcher::fitAt(size_t bytes) const {
  // The held bytes run from the oldest block's offset to the end of the
  // newest (wrapping past the arena's end when the newest starts before
  // the oldest); new bytes go after the newest, or at the start.
  const size_t capacity = pool_.capacity();
  if (taken_.empty()) return bytes <= capacity ? 0 : SIZE_MAX;
  const size_t tail = taken_.front().offset, head = taken_.back().offset + taken_.back().bytes;
  if (head > tail) {  // held: [tail, head); free: after head, and before tail
    if (capacity - head >= bytes) return head;
    return tail >= bytes ? 0 : SIZE_MAX;
  }
  return tail - head >= bytes ? head : SIZE_MAX;  // held: [tail, end) and [0, head)
}

size_t Prefetcher::takeBytes(std::unique_lock<std::mutex>& lock, size_t i, size_t bytes) {
  for (;;) {
    if (cancel_) return SIZE_MAX;
    // The oldest blocks the device has read give their bytes back.
    while (!taken_.empty() && taken_.front().released &&
           (!taken_.front().upload() ||
            taken_.front().upload.getInfo<CL_EVENT_COMMAND_EXECUTION_STATUS>() == CL_COMPLETE))
      taken_.pop_front();
    const size_t at = fitAt(bytes);
    if (at != SIZE_MAX) {
      taken_.push_back({i, at, bytes, false, cl::Event()});
      return at;
    }
    if (!taken_.front().released) {  // the cast loop has not taken the oldest block yet
      changed_.wait(lock);
      continue;
    }
    cl::Event oldest = taken_.front().upload;
    lock.unlock();
    oldest.wait();
    lock.lock();
  }
}

void Prefetcher::run() {
  for (;;) {
    size_t i;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (cancel_ || next_task_ >= plan_.count) return;
      i = next_task_++;
    }
    Slot& s = slots_[i];
    bool need = plan_.fetch(i);
    if (need && plan_.gated(i)) {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return cancel_ || s.gate_open; });
      if (cancel_) return;
      cl::Event answer = s.answer;
      lock.unlock();
      answer.wait();
      if (*s.visible == 0) {
        s.staged.occluded = true;
        need = false;
      }
    }
    std::byte* buffer = nullptr;
    {
      // Bytes go to blocks in cast order, so the block the cast loop waits
      // for is never starved by one behind it.
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return cancel_ || next_buffer_ == i; });
      if (cancel_) return;
      if (need) {
        const uint64_t bytes = plan_.bytes(i);
        CLVR_CHECK(bytes <= pool_.capacity(), bytes, pool_.capacity());
        s.offset = takeBytes(lock, i, size_t(bytes));
        if (s.offset == SIZE_MAX) return;
      }
      ++next_buffer_;
    }
    changed_.notify_all();
    if (need) {
      buffer = pool_.data() + s.offset;
      try {
        plan_.work(i, buffer, s.staged);
        s.staged.data = buffer;
      } catch (...) {
        s.staged.error = std::current_exception();
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      s.ready = true;
    }
    changed_.notify_all();
  }
}

Staged& Prefetcher::take(size_t i) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return slots_[i].ready; });
  return slots_[i].staged;
}

void Prefetcher::openGate(size_t i, cl::Event answer, const cl_uint* visible) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_[i].answer = std::move(answer);
    slots_[i].visible = visible;
    slots_[i].gate_open = true;
  }
  changed_.notify_all();
}

void Prefetcher::release(size_t i, cl::Event upload) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Slot& s = slots_[i];
    if (s.offset == SIZE_MAX) return;
    for (Taken& t : taken_)
      if (t.block == i) {
        t.released = true;
        t.upload = std::move(upload);
        break;
      }
    s.offset = SIZE_MAX;
  }
  changed_.notify_all();
}

}  // namespace clvr
