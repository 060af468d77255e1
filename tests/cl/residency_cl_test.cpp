// The residency manager keeps blocks in reusable slots, evicts the least
// recently used, uploads the right bytes, and never lets the ledger pass its
// limit.
#include <gtest/gtest.h>

#include "cl/residency.h"
#include "support/test_device.h"
#include "util/error.h"

namespace clvr {
namespace {

TEST(Residency, EvictsLeastRecentlyUsed) {
  DeviceContext& dev = test::testDevice();
  const SlotShape shape{{8, 8, 8}, 512};
  DeviceMemoryLedger ledger(2 * slotBytes(Storage::Buffer, DType::U8, shape));  // room for exactly two slots
  ResidencyManager rm(dev, ledger, Storage::Buffer, DType::U8, shape, 2);
  std::vector<std::byte> data(512);
  int loads = 0;
  auto acquire = [&](int id) {
    bool uploaded = false;
    rm.acquire(id, {8, 8, 8}, [&] {
      ++loads;
      std::fill(data.begin(), data.end(), std::byte(id));
      return data.data();
    }, &uploaded);
    return uploaded;
  };
  EXPECT_TRUE(acquire(0));
  EXPECT_TRUE(acquire(1));
  EXPECT_FALSE(acquire(0));  // resident: no upload
  EXPECT_TRUE(acquire(2));   // evicts 1, the least recently used
  EXPECT_FALSE(acquire(0));
  EXPECT_TRUE(acquire(1));   // evicts 2
  EXPECT_FALSE(acquire(0));
  EXPECT_EQ(loads, 4);
  EXPECT_EQ(rm.evictions(), 2);
  EXPECT_EQ(rm.slotCount(), 2);
  EXPECT_LE(ledger.peak(), ledger.limit());

  // The slot holding block 1 has block 1's bytes.
  cl::Memory& mem = rm.acquire(1, {8, 8, 8}, [&] { return data.data(); }, nullptr);
  std::vector<std::byte> back(512);
  dev.queue().enqueueReadBuffer(cl::Buffer(mem(), true), CL_TRUE, 0, 512, back.data());
  for (std::byte b : back) ASSERT_EQ(b, std::byte(1));
}

TEST(Residency, ImageSlotsHoldSmallerBlocks) {
  DeviceContext& dev = test::testDevice();
  if (!dev.limits().images) GTEST_SKIP() << "device has no images";
  DeviceMemoryLedger ledger(1 << 20);
  ResidencyManager rm(dev, ledger, Storage::Image, DType::U16, SlotShape{{10, 9, 8}, 720}, 1);
  std::vector<uint16_t> data(7 * 5 * 3);
  for (size_t i = 0; i < data.size(); ++i) data[i] = uint16_t(i * 100);
  cl::Memory& mem = rm.acquire(3, {7, 5, 3}, [&] { return reinterpret_cast<const std::byte*>(data.data()); }, nullptr);
  std::vector<uint16_t> back(data.size());
  dev.queue().enqueueReadImage(cl::Image3D(mem(), true), CL_TRUE, {0, 0, 0}, {7, 5, 3}, 7 * 2, 7 * 5 * 2,
                               back.data());
  EXPECT_EQ(back, data);
  EXPECT_EQ(ledger.live(), 10u * 9u * 8u * 2u);
}

TEST(Residency, LargeBufferSlotsOnACpuDeviceAreOurHugePagesAndHoldTheirBlocks) {
  // The rule: CPU devices' buffer slots from kHostBackedSlotBytes up.
  DeviceLimits cpu, gpu;
  cpu.is_cpu = true;
  EXPECT_TRUE(hostBackedSlots(cpu, Storage::Buffer, kHostBackedSlotBytes));
  EXPECT_FALSE(hostBackedSlots(cpu, Storage::Buffer, kHostBackedSlotBytes - 1));
  EXPECT_FALSE(hostBackedSlots(cpu, Storage::Image, kHostBackedSlotBytes));
  EXPECT_FALSE(hostBackedSlots(gpu, Storage::Buffer, kHostBackedSlotBytes));

  DeviceContext& dev = test::testDevice();
  for (const bool large : {true, false}) {
    const Index3 dims = large ? Index3{256, 256, 128} : Index3{64, 64, 64};
    const SlotShape shape{dims, uint64_t(dims[0] * dims[1] * dims[2])};
    const uint64_t slot = slotBytes(Storage::Buffer, DType::U8, shape);
    DeviceMemoryLedger ledger(2 * slot);
    ResidencyManager rm(dev, ledger, Storage::Buffer, DType::U8, shape, 2);
    std::vector<std::byte> data(size_t(shape.voxels));
    const auto acquire = [&](int id) -> cl::Memory& {
      return rm.acquire(id, dims, [&] {
        for (size_t i = 0; i < data.size(); ++i) data[i] = std::byte((i * 7 + size_t(id) * 13) & 0xff);
        return data.data();
      }, nullptr);
    };
    acquire(0);
    acquire(1);
    cl::Memory& mem = acquire(2);  // evicts 0: slot reused
    EXPECT_EQ(rm.evictions(), 1);
    EXPECT_EQ(mem.getInfo<CL_MEM_HOST_PTR>() != nullptr, hostBackedSlots(dev.limits(), Storage::Buffer, slot))
        << (large ? "large" : "small") << " slots";
    std::vector<std::byte> back(data.size());
    dev.queue().enqueueReadBuffer(cl::Buffer(mem(), true), CL_TRUE, 0, back.size(), back.data());
    EXPECT_EQ(back, data) << (large ? "large" : "small") << " slots";
    EXPECT_LE(ledger.peak(), ledger.limit());
  }
}

TEST(DeviceMemoryLedger, RefusesToPassItsLimit) {
  DeviceMemoryLedger ledger(1000);
  ledger.allocate(600, "a");
  EXPECT_THROW(ledger.allocate(401, "b"), BudgetError);
  ledger.allocate(400, "c");
  ledger.release(1000);
  EXPECT_EQ(ledger.live(), 0u);
  EXPECT_EQ(ledger.peak(), 1000u);
}

}  // namespace
}  // namespace clvr
