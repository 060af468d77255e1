// Slot pool with LRU eviction and a device-memory ledger.
#include "cl/residency.h"

#include <algorithm>
#include <chrono>

#include "cl/cl_error.h"
#include "util/error.h"

namespace clvr {

const char* storageName(Storage s) { return s == Storage::Image ? "image" : "buffer"; }

Storage autoStorage(const DeviceLimits& limits) {
  return (limits.is_cpu || !limits.images) ? Storage::Buffer : Storage::Image;
}

void DeviceMemoryLedger::allocate(uint64_t bytes, const char* what) {
  if (live_ + bytes > limit_)
    throw BudgetError(fmt("device memory budget of ", limit_, " bytes exceeded: ", what, " needs ", bytes,
                          " bytes with ", live_, " already in use"));
  live_ += bytes;
  peak_ = std::max(peak_, live_);
}

void DeviceMemoryLedger::release(uint64_t bytes) {
  CLVR_CHECK(bytes <= live_);
  live_ -= bytes;
}

LedgerBuffer::LedgerBuffer(DeviceContext& dev, DeviceMemoryLedger& ledger, cl_mem_flags flags, uint64_t bytes,
                           const char* what)
    : ledger_(&ledger), bytes_(bytes) {
  ledger.allocate(bytes, what);
  try {
    buffer_ = cl::Buffer(dev.context(), flags, std::max<uint64_t>(bytes, 16));
  } catch (...) {
    ledger.release(bytes);
    ledger_ = nullptr;
    throw;
  }
}

LedgerBuffer::~LedgerBuffer() {
  if (ledger_) ledger_->release(bytes_);
}

LedgerBuffer::LedgerBuffer(LedgerBuffer&& o) noexcept
    : buffer_(std::move(o.buffer_)), ledger_(o.ledger_), bytes_(o.bytes_) {
  o.ledger_ = nullptr;
}

LedgerBuffer& LedgerBuffer::operator=(LedgerBuffer&& o) noexcept {
  if (this != &o) {
    if (ledger_) ledger_->release(bytes_);
    buffer_ = std::move(o.buffer_);
    ledger_ = o.ledger_;
    bytes_ = o.bytes_;
    o.ledger_ = nullptr;
  }
  return *this;
}

uint64_t slotBytes(Storage s, DType t, const SlotShape& shape) {
  const Index3& d = shape.dims;
  const uint64_t voxels = s == Storage::Image ? uint64_t(d[0]) * uint64_t(d[1]) * uint64_t(d[2]) : shape.voxels;
  return voxels * uint64_t(dtypeBytes(t)) + (s == Storage::Buffer ? kBufferSlotPadding : 0);
}

static cl::ImageFormat imageFormat(DType t) {
  switch (t) {
    case DType::U8: return {CL_R, CL_UNORM_INT8};
    case DType::U16: return {CL_R, CL_UNORM_INT16};
    case DType::I16: return {CL_R, CL_SNORM_INT16};
    case DType::F32: return {CL_R, CL_FLOAT};
  }
  return {CL_R, CL_FLOAT};
}

cl::Memory oneVoxelBlockMemory(DeviceContext& dev, Storage s, DType t) {
  if (s == Storage::Image) return cl::Image3D(dev.context(), CL_MEM_READ_ONLY, imageFormat(t), 1, 1, 1);
  return cl::Buffer(dev.context(), CL_MEM_READ_ONLY, size_t(dtypeBytes(t) + kBufferSlotPadding));
}

namespace {

SpareBuffers& spareSlots() {
  static SpareBuffers* s = new SpareBuffers(kSpareSlotBytes);  // never destroyed, as spareArenas()
  return *s;
}

/// Memory for a host-backed slot, out of memory reported as PoCL reports its
/// own allocation's (so takeSlot falls back to the slots in hand either way).
LargeBuffer hostSlotMemory(size_t bytes) {
  try {
    return spareSlots().take(bytes);
  } catch (const std::bad_alloc&) {
    throw cl::Error(CL_OUT_OF_HOST_MEMORY, "a block slot's host memory");
  }
}

}  // namespace

bool hostBackedSlots(const DeviceLimits& limits, Storage storage, uint64_t slot_bytes) {
  return limits.is_cpu && storage == Storage::Buffer && slot_bytes >= kHostBackedSlotBytes;
}

ResidencyManager::ResidencyManager(DeviceContext& dev, DeviceMemoryLedger& ledger, Storage storage, DType dtype,
                                   const SlotShape& shape, int max_slots)
    : dev_(dev),
      ledger_(ledger),
      storage_(storage),
      dtype_(dtype),
      shape_(shape),
      max_slots_(max_slots),
      slot_bytes_(slotBytes(storage, dtype, shape)),
      host_backed_(hostBackedSlots(dev.limits(), storage, slot_bytes_)) {
  CLVR_CHECK(max_slots >= 1);
}

ResidencyManager::~ResidencyManager() {
  // The device may still read host-backed slots for commands in flight.
  if (host_backed_ && !slots_.empty()) {
    try {
      dev_.queue().finish();
    } catch (const cl::Error&) {  // a destructor: the memory is freed after the buffers either way
    }
  }
  for (Slot& s : slots_) {
    ledger_.release(slot_bytes_);
    s.buffer = cl::Buffer();
    spareSlots().give(std::move(s.host));
  }
}

int ResidencyManager::takeSlot() {
  if (int(slots_.size()) < max_slots_) {
    ledger_.allocate(slot_bytes_, "a block slot");
    Slot s;
    try {
      if (storage_ == Storage::Image)
        s.image = cl::Image3D(dev_.context(), CL_MEM_READ_ONLY, imageFormat(dtype_), size_t(shape_.dims[0]),
                            size_t(shape_.dims[1]), size_t(shape_.dims[2]));
      else if (host_backed_) {
        s.host = hostSlotMemory(size_t(slot_bytes_));
        s.buffer = cl::Buffer(dev_.context(), CL_MEM_READ_ONLY | CL_MEM_USE_HOST_PTR, size_t(slot_bytes_), s.host.data());
      } else
        s.buffer = cl::Buffer(dev_.context(), CL_MEM_READ_ONLY, size_t(slot_bytes_));
    } catch (const cl::Error& e) {
      ledger_.release(slot_bytes_);
      // Out of device memory with slots already in hand: use those instead.
      if (!isOutOfDeviceMemory(e.err()) || slots_.empty()) throw;
      max_slots_ = int(slots_.size());
      return takeSlot();
    }
    slots_.push_back(std::move(s));
    return int(slots_.size()) - 1;
  }
  const int victim = lru_.back();
  lru_.pop_back();
  slot_of_block_.erase(slots_[size_t(victim)].block);
  slots_[size_t(victim)].block = -1;
  ++evictions_;
  return victim;
}

void ResidencyManager::checkFits(int block_id, const Index3& dims) const {
  if (storage_ == Storage::Image)
    CLVR_CHECK(dims[0] <= shape_.dims[0] && dims[1] <= shape_.dims[1] && dims[2] <= shape_.dims[2], "block ",
               block_id, " does not fit its slot");
  else
    CLVR_CHECK(uint64_t(dims[0] * dims[1] * dims[2]) <= shape_.voxels, "block ", block_id, " does not fit its slot");
}

cl::Memory* ResidencyManager::find(int block_id) {
  const auto it = slot_of_block_.find(block_id);
  if (it == slot_of_block_.end()) return nullptr;
  lru_.remove(it->second);
  lru_.push_front(it->second);
  return &slots_[size_t(it->second)].mem();
}

cl::Memory& ResidencyManager::acquire(int block_id, const Index3& dims, const std::function<const std::byte*()>& load,
                                      bool* uploaded) {
  checkFits(block_id, dims);
  if (cl::Memory* m = find(block_id)) {
    if (uploaded) *uploaded = false;
    return *m;
  }
  // Load before taking a slot: a load that fails (a corrupt brick) then
  // leaves the pool as it was.
  const std::byte* data = load();
  const auto t0 = std::chrono::steady_clock::now();
  cl::Event done;
  cl::Memory& m = upload(block_id, dims, data, &done);
  done.wait();
  upload_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (uploaded) *uploaded = true;
  return m;
}

cl::Memory& ResidencyManager::upload(int block_id, const Index3& dims, const std::byte* data, cl::Event* done) {
  checkFits(block_id, dims);
  CLVR_CHECK(slot_of_block_.count(block_id) == 0, "block ", block_id, " is already resident");
  const int slot = takeSlot();
  const size_t bpv = size_t(dtypeBytes(dtype_));
  cl::CommandQueue& q = dev_.queue();
  if (storage_ == Storage::Image) {
    q.enqueueWriteImage(slots_[size_t(slot)].image, CL_FALSE, {0, 0, 0},
                        {size_t(dims[0]), size_t(dims[1]), size_t(dims[2])}, size_t(dims[0]) * bpv,
                        size_t(dims[0] * dims[1]) * bpv, data, nullptr, done);
  } else {
    q.enqueueWriteBuffer(slots_[size_t(slot)].buffer, CL_FALSE, 0, size_t(dims[0] * dims[1] * dims[2]) * bpv, data,
                         nullptr, done);
  }
  bytes_uploaded_ += uint64_t(dims[0] * dims[1] * dims[2]) * bpv;
  slots_[size_t(slot)].block = block_id;
  slot_of_block_[block_id] = slot;
  lru_.push_front(slot);
  return slots_[size_t(slot)].mem();
}

std::vector<bool> ResidencyManager::residentAtUse(const std::vector<int>& block_ids) const {
  std::list<int> stack;  // block ids, most recently used first, as the pool would hold them
  for (const int slot : lru_) stack.push_back(slots_[size_t(slot)].block);
  std::vector<bool> hit(block_ids.size());
  for (size_t i = 0; i < block_ids.size(); ++i) {
    const auto it = std::find(stack.begin(), stack.end(), block_ids[i]);
    hit[i] = it != stack.end();
    if (hit[i]) stack.erase(it);
    stack.push_front(block_ids[i]);
    if (int(stack.size()) > max_slots_) stack.pop_back();
  }
  return hit;
}

}  // namespace clvr
