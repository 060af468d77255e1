// Large buffers by mmap, advised to transparent huge pages.
#include "util/large_buffer.h"

#include <sys/mman.h>

#include <new>
#include <utility>

namespace clvr {

namespace {
constexpr size_t kHugePage = size_t(2) << 20;
}

LargeBuffer::LargeBuffer(size_t size) : size_(size) {
  if (size == 0) return;
  mapped_ = (size + kHugePage - 1) / kHugePage * kHugePage;
  void* p = mmap(nullptr, mapped_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  // Advice only: where huge pages are off, the buffer is plain pages.
  madvise(p, mapped_, MADV_HUGEPAGE);
#endif
  data_ = static_cast<std::byte*>(p);
}

LargeBuffer::~LargeBuffer() { release(); }

LargeBuffer::LargeBuffer(LargeBuffer&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      mapped_(std::exchange(other.mapped_, 0)) {}

LargeBuffer& LargeBuffer::operator=(LargeBuffer&& other) noexcept {
  if (this != &other) {
    release();
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    mapped_ = std::exchange(other.mapped_, 0);
  }
  return *this;
}

void LargeBuffer::release() {
  if (data_) munmap(data_, mapped_);
  data_ = nullptr;
  size_ = mapped_ = 0;
}

LargeBuffer SpareBuffers::take(size_t size) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t k = 0; k < list_.size(); ++k)
      if (list_[k].size() == size) {
        LargeBuffer b = std::move(list_[k]);
        list_.erase(list_.begin() + long(k));
        bytes_ -= size;
        return b;
      }
  }
  return LargeBuffer(size);
}

void SpareBuffers::give(LargeBuffer b) {
  if (!b) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (bytes_ + b.size() > limit_) return;  // freed on return
  bytes_ += b.size();
  list_.push_back(std::move(b));
}

size_t SpareBuffers::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

}  // namespace clvr
