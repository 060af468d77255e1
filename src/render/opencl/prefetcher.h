// Reading blocks ahead: I/O threads assemble a frame's blocks, in traversal
// order, into a pooled staging arena while the device casts earlier ones.
// The arena is the bound (it counts in --host-mem); a block whose
// occlusion depends on blocks still in flight (and that the cost model does
// not expect visible) waits for the device's answer before it is read, so
// hidden blocks are not read ahead.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "cl/opencl.h"
#include "util/large_buffer.h"

namespace clvr {

/// The read-ahead's host memory: one arena of `capacity` bytes, allocated
/// once (on first use, not zeroed) and reused by every block and frame,
/// in which blocks are staged one after another as a ring (Prefetcher).
/// Blocks of different sizes share it by their bytes: with buffers of the
/// largest block's size each, half of an out-of-core --host-mem held one,
/// and a small block could not be read while a large one was cast (a
/// simulation of measured Colin27 frames: 88 ms with one buffer, 77 ms by
/// bytes). A block writes its own data box only, and the pages past it stay
/// untouched. An arena outlives its pool as a spare, up to
/// kSpareStagingBytes in the process, and a later pool takes a spare of
/// its size before it allocates: a fresh buffer's first touch costs page
/// faults, and whether glibc hands out fresh pages depends on what the
/// process freed before (its mmap threshold moves), so renderers made one
/// after another (one per frame, as the in-core benchmark and a script may
/// do) timed the same blocks up to 10% apart.
class StagingPool {
 public:
  explicit StagingPool(size_t capacity) : capacity_(capacity) {}
  ~StagingPool();
  StagingPool(const StagingPool&) = delete;
  StagingPool& operator=(const StagingPool&) = delete;
  /// Bytes of the arena (at least the largest block's).
  size_t capacity() const { return capacity_; }
  /// Bytes held so far (the arena once taken).
  uint64_t allocatedBytes() const;
  /// The arena, taken on first use (a spare, or allocated).
  std::byte* data();

 private:
  LargeBuffer arena_;  ///< huge pages where the system has them: a fresh arena's first touch is most of a cold block's copy
  size_t capacity_;
  mutable std::mutex mutex_;
};

/// Bytes of staging arenas kept as spares between pools.
constexpr size_t kSpareStagingBytes = size_t(64) << 20;

/// One block's fetch as the cast loop receives it.
struct Staged {
  std::byte* data = nullptr;   ///< the assembled block in the staging arena (null: not fetched)
  std::shared_ptr<const void> cells;  ///< what the work function made of it (the renderer's macro-cells)
  bool occluded = false;       ///< the device said the frame hides the block: not read
  double assemble_s = 0.0, cells_s = 0.0;  ///< the work's seconds: bricks read and copied, macro-cells
  std::chrono::steady_clock::time_point assembled_from, assembled_to;  ///< when the bricks were read and copied
  int64_t bricks_filled = 0;   ///< constant bricks written from their range, not read
  std::exception_ptr error;    ///< what reading it threw (rethrown or skipped by the caller)
};

/// One frame's read-ahead over `count` blocks in cast order. Blocks take
/// the pool's arena in cast order, each the next `bytes(i)` after the block
/// before it (wrapping to the start where the end is short), and give it
/// back in the same order once the device has read them, so as many blocks
/// are read ahead as their bytes fit.
class Prefetcher {
 public:
  /// fetch(i): whether block i must be read (false: resident on the device).
  /// gated(i): whether block i waits for its occlusion answer (openGate).
  /// bytes(i): what block i's staged data takes (at most the pool's capacity).
  /// work(i, buffer, staged): reads block i into `buffer` and fills staged.cells.
  struct Plan {
    size_t count = 0;
    std::function<bool(size_t)> fetch, gated;
    std::function<uint64_t(size_t)> bytes;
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
  /// The device reads block i's bytes until `upload` completes (a null
  /// event: nothing reads them); then they return to the pool.
  void release(size_t i, cl::Event upload);

 private:
  struct Slot;
  /// A block's bytes in the arena, from the block's turn until the device
  /// has read them.
  struct Taken {
    size_t block = 0;
    size_t offset = 0, bytes = 0;
    bool released = false;  ///< the cast loop is done with it (release)
    cl::Event upload;       ///< what still reads it, once released (null: nothing)
  };
  void run();
  /// Where block i's `bytes` go, once they fit behind the blocks still held.
  size_t takeBytes(std::unique_lock<std::mutex>& lock, size_t i, size_t bytes);
  /// The arena offset `bytes` fit at behind the blocks held, or SIZE_MAX.
  size_t fitAt(size_t bytes) const;

  Plan plan_;
  StagingPool& pool_;
  std::vector<Slot> slots_;
  std::deque<Taken> taken_;  // in cast order: the arena's blocks, oldest first
  size_t next_task_ = 0;    // the next block a thread claims
  size_t next_buffer_ = 0;  // the block whose turn it is to take bytes (in order: no deadlock)
  bool cancel_ = false;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::thread> threads_;
};

}  // namespace clvr
