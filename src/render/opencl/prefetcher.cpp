// The read-ahead threads and the staging pool.
#include "render/opencl/prefetcher.h"

#include "util/error.h"

namespace clvr {

namespace {

/// Staging buffers that pools left behind (see StagingPool), with their sizes.
struct SpareBuffers {
  std::mutex mutex;
  std::vector<std::pair<size_t, std::unique_ptr<std::byte[]>>> list;
  size_t bytes = 0;
};
SpareBuffers& spareBuffers() {
  // Never destroyed: a pool destroyed during static destruction (a renderer
  // held by a global) still finds it.
  static SpareBuffers* s = new SpareBuffers;
  return *s;
}

}  // namespace

StagingPool::~StagingPool() {
  SpareBuffers& s = spareBuffers();
  std::lock_guard<std::mutex> lock(s.mutex);
  for (size_t i = 0; i < buffers_.size(); ++i)
    if (buffers_[i] && s.bytes + sizes_[i] <= kSpareStagingBytes) {
      s.bytes += sizes_[i];
      s.list.emplace_back(sizes_[i], std::move(buffers_[i]));
    }
}

uint64_t StagingPool::allocatedBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  uint64_t n = 0;
  for (const size_t b : sizes_) n += b;
  return n;
}

std::byte* StagingPool::buffer(size_t i) {
  std::lock_guard<std::mutex> lock(mutex_);
  CLVR_CHECK(i < buffers_.size());
  if (buffers_[i]) return buffers_[i].get();
  {
    // A spare of exactly this size: a larger one would hold more than the
    // pool's share of --host-mem allows.
    SpareBuffers& s = spareBuffers();
    std::lock_guard<std::mutex> spare_lock(s.mutex);
    for (size_t k = 0; k < s.list.size(); ++k)
      if (s.list[k].first == bytes_each_) {
        buffers_[i] = std::move(s.list[k].second);
        sizes_[i] = bytes_each_;
        s.bytes -= bytes_each_;
        s.list.erase(s.list.begin() + long(k));
        return buffers_[i].get();
      }
  }
  buffers_[i].reset(new std::byte[bytes_each_]);  // default-initialised: not zeroed
  sizes_[i] = bytes_each_;
  return buffers_[i].get();
}

struct Prefetcher::Slot {
  Staged staged;
  bool ready = false;
  bool gate_open = false;
  cl::Event answer;
  const cl_uint* visible = nullptr;
  size_t buffer = SIZE_MAX;
};

Prefetcher::Prefetcher(Plan plan, StagingPool& pool, int threads)
    : plan_(std::move(plan)), pool_(pool), slots_(plan_.count) {
  CLVR_CHECK(pool.count() >= 1 && threads >= 1);
  for (size_t b = 0; b < pool.count(); ++b) free_.push_back(b);
  for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { run(); });
}

Prefetcher::~Prefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancel_ = true;
  }
  changed_.notify_all();
  for (auto& t : threads_) t.join();
  for (auto& [buffer, event] : busy_)
    if (event()) event.wait();  // the device may still be reading the buffer
  for (Slot& s : slots_)
    if (s.gate_open) s.answer.wait();  // ... or writing an answer into the caller's frame
}

size_t Prefetcher::takeBuffer(std::unique_lock<std::mutex>& lock, size_t) {
  for (;;) {
    if (cancel_) return SIZE_MAX;
    for (size_t k = 0; k < busy_.size();) {
      if (busy_[k].second.getInfo<CL_EVENT_COMMAND_EXECUTION_STATUS>() == CL_COMPLETE) {
        free_.push_back(busy_[k].first);
        busy_.erase(busy_.begin() + std::ptrdiff_t(k));
      } else {
        ++k;
      }
    }
    if (!free_.empty()) {
      const size_t b = free_.back();
      free_.pop_back();
      return b;
    }
    if (busy_.empty()) {  // every buffer holds a block the cast loop has not taken yet
      changed_.wait(lock);
      continue;
    }
    cl::Event oldest = busy_.front().second;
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
      // Buffers go to blocks in cast order, so the block the cast loop waits
      // for is never starved by one behind it.
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return cancel_ || next_buffer_ == i; });
      if (cancel_) return;
      if (need) {
        s.buffer = takeBuffer(lock, i);
        if (s.buffer == SIZE_MAX) return;
      }
      ++next_buffer_;
    }
    changed_.notify_all();
    if (need) {
      buffer = pool_.buffer(s.buffer);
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
    if (s.buffer == SIZE_MAX) return;
    if (upload())
      busy_.emplace_back(s.buffer, std::move(upload));
    else
      free_.push_back(s.buffer);
    s.buffer = SIZE_MAX;
  }
  changed_.notify_all();
}

}  // namespace clvr
