// The device residency manager: keeps blocks on the device in a pool of
// reusable slots (3D images or buffers), uploads a block only when it is not
// resident, evicts the least recently used block when the pool is full, and
// counts every byte of device memory clvr allocates against --device-mem.
#pragma once

#include <cstdint>
#include <functional>
#include <list>
#include <string>
#include <unordered_map>
#include <vector>

#include "cl/device_context.h"
#include "io/volume_info.h"
#include "util/large_buffer.h"

namespace clvr {

/// How a block's voxels live on the device.
enum class Storage {
  Image,   ///< a CL_R 3D image (CL_UNORM_INT8/16, CL_SNORM_INT16 or CL_FLOAT)
  Buffer,  ///< a plain buffer, trilinear in the kernel
};
/// "image" or "buffer".
const char* storageName(Storage s);
/// The `auto` rule: buffers on CPU devices (PoCL's image sampling is a
/// software path, 4.6x slower than buffer trilinear there) and on devices
/// without images; 3D images everywhere else.
Storage autoStorage(const DeviceLimits& limits);

/// Every byte of device memory clvr holds, against a limit.
class DeviceMemoryLedger {
 public:
  explicit DeviceMemoryLedger(uint64_t limit) : limit_(limit) {}
  /// Records `bytes` more; throws BudgetError if that would pass the limit.
  void allocate(uint64_t bytes, const char* what);
  void release(uint64_t bytes);
  uint64_t limit() const { return limit_; }
  uint64_t live() const { return live_; }
  uint64_t peak() const { return peak_; }

 private:
  uint64_t limit_;
  uint64_t live_ = 0;
  uint64_t peak_ = 0;
};

/// A buffer whose size is entered in a ledger for as long as it lives.
class LedgerBuffer {
 public:
  LedgerBuffer() = default;
  LedgerBuffer(DeviceContext& dev, DeviceMemoryLedger& ledger, cl_mem_flags flags, uint64_t bytes, const char* what);
  ~LedgerBuffer();
  LedgerBuffer(LedgerBuffer&& o) noexcept;
  LedgerBuffer& operator=(LedgerBuffer&& o) noexcept;
  LedgerBuffer(const LedgerBuffer&) = delete;
  LedgerBuffer& operator=(const LedgerBuffer&) = delete;
  cl::Buffer& get() { return buffer_; }
  uint64_t bytes() const { return bytes_; }

 private:
  cl::Buffer buffer_;
  DeviceMemoryLedger* ledger_ = nullptr;
  uint64_t bytes_ = 0;
};

/// The shape every slot of a pool has: images hold any block of at most
/// `dims` voxels per axis; buffers any block of at most `voxels` voxels.
struct SlotShape {
  Index3 dims{0, 0, 0};
  uint64_t voxels = 0;
};
/// Device bytes of one slot of `shape`.
uint64_t slotBytes(Storage s, DType t, const SlotShape& shape);
/// Bytes a buffer slot holds past its last voxel: the CPU ray caster reads a
/// voxel and its +x neighbour as one 32-bit word (kernels/raycast_cpu.cl).
constexpr uint64_t kBufferSlotPadding = 4;
/// Buffer slots of at least this many bytes on a CPU device live in our own
/// memory, mapped with huge pages (LargeBuffer) and handed to the device as
/// CL_MEM_USE_HOST_PTR, which PoCL uses in place. A slot's first upload
/// touches it: into PoCL's own fresh allocation an 11.5 MB block's upload
/// took 8.7-11 ms in core, against 1.8-2.2 ms for a 16.8 MB block whose
/// memory glibc happened to hand out touched before (host-backed: 2.3 and
/// 2.7 ms). Smaller slots stay PoCL's: a huge page rounds each slot up by
/// up to 2 MiB (25% here at most).
constexpr uint64_t kHostBackedSlotBytes = uint64_t(8) << 20;
/// Host-backed slots' memory kept between managers, for a later renderer's
/// slots of the same size (SpareBuffers): a fresh 8.5 MB slot made Colin27's
/// cold frames upload in 6-7 ms against 3 ms into memory that glibc had
/// recycled.
constexpr size_t kSpareSlotBytes = size_t(256) << 20;
/// Whether slots of `slot_bytes` in `storage` on a device of `limits` are host-backed (above).
bool hostBackedSlots(const DeviceLimits& limits, Storage storage, uint64_t slot_bytes);

/// A one-voxel block memory of `s` and `t`, for a kernel launch that reads
/// no voxel (a launch on an empty footprint, made to build the kernel).
cl::Memory oneVoxelBlockMemory(DeviceContext& dev, Storage s, DType t);

/// A pool of up to `max_slots` slots of one shape. Slots are created on first
/// need and then reused: creating a device object costs ~50x more than
/// writing into one (first-touch page faults on PoCL).
class ResidencyManager {
 public:
  ResidencyManager(DeviceContext& dev, DeviceMemoryLedger& ledger, Storage storage, DType dtype,
                   const SlotShape& shape, int max_slots);
  ~ResidencyManager();

  /// The device memory object holding block `block_id`, whose data box has
  /// `dims` voxels. When the block is not resident, `load` is called for its
  /// bytes (x fastest) and they are uploaded, evicting the least recently
  /// used block if every slot is taken. `*uploaded` says which happened.
  cl::Memory& acquire(int block_id, const Index3& dims, const std::function<const std::byte*()>& load,
                      bool* uploaded);

  /// The memory of block `block_id` if it is resident (counted as a use), else null.
  cl::Memory* find(int block_id);
  /// Uploads block `block_id` (not resident) from `data` without blocking:
  /// `data` must stay alive until `*done` completes. Evicts like acquire().
  cl::Memory& upload(int block_id, const Index3& dims, const std::byte* data, cl::Event* done);
  /// For blocks to be used in the order `block_ids` (no repeats), whether
  /// each will still be resident at its use. LRU is a stack algorithm: a
  /// block is a hit when fewer distinct blocks than slots were used since its
  /// last use, so a frame that skips some of these blocks only adds hits.
  std::vector<bool> residentAtUse(const std::vector<int>& block_ids) const;

  Storage storage() const { return storage_; }
  int slotCount() const { return int(slots_.size()); }
  uint64_t bytesUploaded() const { return bytes_uploaded_; }
  double uploadSeconds() const { return upload_seconds_; }
  int evictions() const { return evictions_; }

 private:
  struct Slot {
    LargeBuffer host;   // a buffer slot's memory on a CPU device (host_backed_), freed after the buffer
    cl::Image3D image;  // the slot's memory when storage is Image ...
    cl::Buffer buffer;  // ... or Buffer
    int block = -1;
    cl::Memory& mem() { return image() ? static_cast<cl::Memory&>(image) : buffer; }
  };
  int takeSlot();
  void checkFits(int block_id, const Index3& dims) const;

  DeviceContext& dev_;
  DeviceMemoryLedger& ledger_;
  Storage storage_;
  DType dtype_;
  SlotShape shape_;
  int max_slots_;
  uint64_t slot_bytes_;
  bool host_backed_;  ///< buffer slots in our own huge-page memory (hostBackedSlots)
  std::vector<Slot> slots_;
  std::list<int> lru_;  // slot indices, most recently used first
  std::unordered_map<int, int> slot_of_block_;
  uint64_t bytes_uploaded_ = 0;
  double upload_seconds_ = 0.0;
  int evictions_ = 0;
};

}  // namespace clvr
