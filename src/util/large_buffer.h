// Large host buffers that live long and are reused (the read-ahead's staging
// arena, a CPU device's large block slots): mapped directly and, on Linux, advised to transparent huge pages,
// so that their first touch faults 2 MiB at a time. Fresh 4 KiB pages cost
// more than the copy into them: an 11.5 MB block assembled into a fresh
// arena took 8.8 ms against 1.6 ms into one touched before, and touching
// 11.5 MB of a fresh mapping took 8.5 ms, 0.7-1.1 ms with huge pages.
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

namespace clvr {

/// `size` bytes, not zeroed by the caller's request (the kernel's fresh
/// pages are zero), unmapped when destroyed. Throws std::bad_alloc when the
/// mapping fails.
class LargeBuffer {
 public:
  LargeBuffer() = default;
  explicit LargeBuffer(size_t size);
  ~LargeBuffer();
  LargeBuffer(LargeBuffer&& other) noexcept;
  LargeBuffer& operator=(LargeBuffer&& other) noexcept;
  LargeBuffer(const LargeBuffer&) = delete;
  LargeBuffer& operator=(const LargeBuffer&) = delete;

  std::byte* data() const { return data_; }
  size_t size() const { return size_; }
  explicit operator bool() const { return data_ != nullptr; }

 private:
  void release();
  std::byte* data_ = nullptr;
  size_t size_ = 0;    ///< asked for
  size_t mapped_ = 0;  ///< rounded up to whole huge pages
};

/// Buffers that their owners left behind, kept for a later owner of the same
/// size: a fresh buffer's first touch costs page faults, and renderers made
/// one after another (one per frame, as the in-core benchmark and a script
/// may do) would otherwise pay them in every first frame, or not, as glibc's
/// reuse of freed memory happened to go. At most `limit` bytes in all.
class SpareBuffers {
 public:
  explicit SpareBuffers(size_t limit) : limit_(limit) {}
  /// A spare of exactly `size` bytes, else a new buffer (LargeBuffer's throws).
  LargeBuffer take(size_t size);
  /// Keeps `b` while the spares stay within the limit; frees it otherwise.
  void give(LargeBuffer b);
  size_t bytes() const;

 private:
  mutable std::mutex mutex_;
  std::vector<LargeBuffer> list_;
  size_t bytes_ = 0;
  size_t limit_;
};

}  // namespace clvr
