// Reading blocks ahead: I/O threads assemble a frame's blocks, in traversal
// order, into pooled staging buffers while the device casts earlier ones.
// The pool is the bound (its buffers count in --host-mem); a block whose
// occlusion depends on blocks still in flight (and that the cost model does
// not expect visible) waits for the device's answer before it is read, so
// hidden blocks are not read ahead.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "cl/opencl.h"

namespace clvr {

/// Host buffers of one size (the largest block's), allocated once and reused
/// by every block and frame. They are allocated on first use and not zeroed:
/// a block writes its own data box only, and the pages past it stay
/// untouched, where zeroing first touched all of every buffer (with blocks of
/// very different sizes, as the semi-adaptive partition makes, that was up to
/// 8 x the largest block's bytes, tens of milliseconds, in every frame of a
/// renderer's first). A pool's buffers outlive it as spares, up to
/// kSpareStagingBytes in the process, and a later pool takes a spare of its
/// size before it allocates: a fresh buffer's first touch
/// costs page faults, and whether glibc hands out fresh pages depends on
/// what the process freed before (its mmap threshold moves), so renderers
/// made one after another (one per frame, as the in-core benchmark and a
/// script may do) timed the same blocks up to 10% apart.
class StagingPool {
 public:
  StagingPool(size_t count, size_t bytes_each) : buffers_(count), sizes_(count, 0), bytes_each_(bytes_each) {}
  ~StagingPool();
  StagingPool(const StagingPool&) = delete;
  StagingPool& operator=(const StagingPool&) = delete;
  size_t count() const { return buffers_.size(); }
  size_t bytesEach() const { return bytes_each_; }
  /// Bytes of the buffers held so far (taken on first use).
  uint64_t allocatedBytes() const;
  /// Buffer i, taken on first use (a spare, or allocated).
  std::byte* buffer(size_t i);

 private:
  std::vector<std::unique_ptr<std::byte[]>> buffers_;
  std::vector<size_t> sizes_;  ///< each buffer's bytes (0: not taken)
  size_t bytes_each_;
  mutable std::mutex mutex_;
};

/// Bytes of staging buffers kept as spares between pools.
constexpr size_t kSpareStagingBytes = size_t(64) << 20;

/// One block's fetch as the cast loop receives it.
struct Staged {
  std::byte* data = nullptr;   ///< the assembled block in a staging buffer (null: not fetched)
  std::shared_ptr<const void> cells;  ///< what the work function made of it (the renderer's macro-cells)
  bool occluded = false;       ///< the device said the frame hides the block: not read
  double assemble_s = 0.0, cells_s = 0.0;  ///< the work's seconds: bricks read and copied, macro-cells
  std::chrono::steady_clock::time_point assembled_from, assembled_to;  ///< when the bricks were read and copied
  int64_t bricks_filled = 0;   ///< constant bricks written from their range, not read
  std::exception_ptr error;    ///< what reading it threw (rethrown or skipped by the caller)
};

/// One frame's read-ahead over `count` blocks in cast order.
class Prefetcher {
 public:
  /// fetch(i): whether block i must be read (false: resident on the device).
  /// gated(i): whether block i waits for its occlusion answer (openGate).
  /// work(i, buffer, staged): reads block i into `buffer` and fills staged.cells.
  struct Plan {
    size_t count = 0;
    std::function<bool(size_t)> fetch, gated;
    std::function<void(size_t, std::byte*, Staged&)> work;
  };
  Prefetcher(Plan plan, StagingPool& pool, int threads);
  /// Stops the threads and waits until the device has read every buffer and
  /// written every answer (so the caller may free them, also on an exception).
  ~Prefetcher();
  Prefetcher(const Prefetcher&) = delete;
  Prefetcher& operator=(const Prefetcher&) = delete;

  /// Waits for block i (call in order, each once).
  Staged& take(size_t i);
  /// Block i's occlusion answer is on its way: when `answer` completes,
  /// *visible says whether any pixel of its footprint can still show it.
  void openGate(size_t i, cl::Event answer, const cl_uint* visible);
  /// The device reads block i's buffer until `upload` completes (a null
  /// event: nothing reads it); then the buffer returns to the pool.
  void release(size_t i, cl::Event upload);

 private:
  struct Slot;
  void run();
  size_t takeBuffer(std::unique_lock<std::mutex>& lock, size_t i);

  Plan plan_;
  StagingPool& pool_;
  std::vector<Slot> slots_;
  std::vector<size_t> free_;                         // pool buffers free now
  std::vector<std::pair<size_t, cl::Event>> busy_;   // buffers the device may still read
  size_t next_task_ = 0;    // the next block a thread claims
  size_t next_buffer_ = 0;  // the block whose turn it is to take a buffer (in order: no deadlock)
  bool cancel_ = false;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::thread> threads_;
};

}  // namespace clvr
