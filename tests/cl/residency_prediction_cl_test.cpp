// What the renderer's cull stage relies on: residentAtUse predicts, before a
// frame, which blocks LRU will still hold at their use (so they need no
// read), exactly for the full sequence and conservatively when some uses are
// skipped; upload() writes without blocking and find() sees the block.
#include <gtest/gtest.h>

#include <random>

#include "cl/residency.h"
#include "support/test_device.h"

namespace clvr {
namespace {

TEST(ResidencyPrediction, MatchesWhatAcquiringFindsAndOnlyGainsHitsWhenUsesAreSkipped) {
  DeviceContext& dev = test::testDevice();
  const SlotShape shape{{4, 4, 4}, 64};
  DeviceMemoryLedger ledger(3 * slotBytes(Storage::Buffer, DType::U8, shape));  // room for exactly three slots
  ResidencyManager rm(dev, ledger, Storage::Buffer, DType::U8, shape, 3);
  std::vector<std::byte> data(64, std::byte(7));
  std::mt19937 rng(5);
  for (int round = 0; round < 40; ++round) {
    // A frame: up to 6 distinct blocks of 8 in a random order.
    std::vector<int> ids = {0, 1, 2, 3, 4, 5, 6, 7};
    std::shuffle(ids.begin(), ids.end(), rng);
    ids.resize(size_t(1 + rng() % 6));
    const std::vector<bool> predicted = rm.residentAtUse(ids);
    const bool skip_some = round % 2 == 1;  // odd rounds skip every third use
    for (size_t i = 0; i < ids.size(); ++i) {
      if (skip_some && i % 3 == 2) continue;
      const bool hit = rm.find(ids[i]) != nullptr;
      if (!skip_some) {
        EXPECT_EQ(hit, bool(predicted[i])) << "round " << round << " use " << i;
      }
      if (predicted[i]) {
        EXPECT_TRUE(hit) << "a predicted hit must be resident (round " << round << ")";
      }
      if (!hit) {
        cl::Event done;
        rm.upload(ids[i], {4, 4, 4}, data.data(), &done);
        done.wait();
      }
    }
  }
  EXPECT_GT(rm.evictions(), 0);
  EXPECT_LE(ledger.peak(), ledger.limit());
}

TEST(ResidencyPrediction, NonBlockingUploadHoldsTheBytes) {
  DeviceContext& dev = test::testDevice();
  const SlotShape shape{{4, 4, 4}, 64};
  DeviceMemoryLedger ledger(slotBytes(Storage::Buffer, DType::U8, shape));  // one slot
  ResidencyManager rm(dev, ledger, Storage::Buffer, DType::U8, shape, 1);
  std::vector<std::byte> data(64);
  for (size_t i = 0; i < data.size(); ++i) data[i] = std::byte(i * 3);
  cl::Event done;
  cl::Memory& m = rm.upload(9, {4, 4, 4}, data.data(), &done);
  done.wait();
  EXPECT_EQ(rm.find(9), &m);
  EXPECT_EQ(rm.find(8), nullptr);
  std::vector<std::byte> back(64);
  dev.queue().enqueueReadBuffer(static_cast<cl::Buffer&>(m), CL_TRUE, 0, 64, back.data());
  EXPECT_EQ(back, data);
  EXPECT_EQ(rm.bytesUploaded(), 64u);
}

}  // namespace
}  // namespace clvr
