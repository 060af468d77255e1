// A conversion killed at any moment (SIGKILL: no handler, no cleanup) never
// leaves something at the output path that opens as a store: the store is
// built under a temporary name and renamed into place only when complete.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "io/memory_region_reader.h"
#include "store/store_source.h"
#include "store/volume_divider.h"
#include "support/expect_throw.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

// A reader that takes 1 ms per box, so a conversion lasts long enough to be
// killed at many different points (reading, writing bricks, the manifest).
class SlowReader : public RegionReader {
 public:
  explicit SlowReader(const RegionReader& in) : in_(in) {}
  const VolumeInfo& info() const override { return in_.info(); }
  void readBox(const Box3& box, std::byte* out) const override {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    in_.readBox(box, out);
  }
  std::string describe() const override { return "slow reader"; }

 private:
  const RegionReader& in_;
};

TEST(KilledConversion, NeverLeavesAValidStoreAtTheOutput) {
  test::TempDir dir;
  const VolumeInfo v = test::makeInfo(96, 96, 96, DType::U16);
  const auto data = test::randomVolume(v, 21);
  const MemoryRegionReader mem(data, v);
  // One 16^3 brick per tile: 216 reads, ~250 ms in all.
  const ConvertOptions opt{16, 2, 2 * 20 * 20 * 20 * 2};
  int killed = 0, finished = 0;
  for (int delay_ms : {0, 2, 10, 40, 90, 150, 200, 230, 260, 400}) {
    const std::string out = dir.file("out" + std::to_string(delay_ms));
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int rc = 1;
      try {
        convertToStore(SlowReader(mem), out, opt);
        rc = 0;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "child: %s\n", e.what());
      }
      ::_exit(rc);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    if (WIFSIGNALED(status) && fs::exists(out)) {
      // Killed after the rename, before the child exited: the store is complete.
      ++finished;
      const StoreSource s(out);
      std::vector<std::byte> b;
      for (int64_t i = 0; i < s.brickCount(); ++i) s.readBrick(i, b);
    } else if (WIFSIGNALED(status)) {
      ++killed;
      // Nothing at the output path, and opening it fails with a clear error.
      EXPECT_FALSE(fs::exists(out)) << "killed after " << delay_ms << " ms";
      const std::string msg = test::messageOf<InputError>([&] { StoreSource s(out); });
      EXPECT_NE(msg.find("not a clvr store"), std::string::npos) << msg;
      // The leftover is only ever the temporary name, which a new run replaces.
      for (const auto& e : fs::directory_iterator(dir.path())) {
        const std::string name = e.path().filename().string();
        EXPECT_TRUE(name.find(".tmp-") != std::string::npos || name.rfind("out", 0) == 0) << name;
      }
    } else {
      ++finished;
      ASSERT_TRUE(WIFEXITED(status));
      EXPECT_EQ(WEXITSTATUS(status), 0);
      const StoreSource s(out);  // complete: it must open and verify
      std::vector<std::byte> b;
      for (int64_t i = 0; i < s.brickCount(); ++i) s.readBrick(i, b);
    }
  }
  std::printf("killed %d conversions midway, %d finished before the kill\n", killed, finished);
  EXPECT_GE(killed, 6) << "the kills must land during the conversion, or the test proves nothing";
  // After all that, a conversion to a killed run's output path succeeds.
  convertToStore(mem, dir.file("out0"), opt);
  EXPECT_NO_THROW(StoreSource(dir.file("out0")));
}

}  // namespace
}  // namespace clvr
