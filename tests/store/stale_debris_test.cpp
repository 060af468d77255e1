// removeStaleDebris removes a killed conversion's partial and temporary
// directories next to OUT, and leaves those of running processes, OUT
// itself and unrelated names alone.
#include <gtest/gtest.h>

#include <filesystem>

#include <sys/wait.h>
#include <unistd.h>

#include "store/stale_debris.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

/// The PID of a child that has exited and been reaped: a PID no process has.
long deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return long(child);
}

TEST(StaleDebris, RemovesDebrisOfDeadProcessesOnly) {
  test::TempDir dir;
  const long dead = deadPid(), alive = long(::getpid());
  ASSERT_FALSE(processExists(dead));
  ASSERT_TRUE(processExists(alive));
  const std::string out = dir.file("ct.clvr");
  const auto make = [&](const std::string& name) {
    fs::create_directories(dir.file(name));
    test::writeTextFile(dir.file(name) + "/bricks.bin", "x");
  };
  make("ct.clvr");  // a finished store: never touched
  make("ct.clvr.partial-" + std::to_string(dead));
  make("ct.clvr.tmp-" + std::to_string(dead));
  make("ct.clvr.partial-" + std::to_string(dead) + ".tmp-" + std::to_string(dead));
  make("ct.clvr.partial-" + std::to_string(alive));  // a conversion in progress
  make("ct.clvr.partial-" + std::to_string(dead) + ".tmp-" + std::to_string(alive));
  make("other.clvr.partial-" + std::to_string(dead));  // another output's
  make("ct.clvr.partial-12x");                          // not a PID
  const std::vector<std::string> removed = removeStaleDebris(out);
  EXPECT_EQ(removed.size(), 3u);
  EXPECT_TRUE(fs::exists(out + "/bricks.bin"));
  EXPECT_FALSE(fs::exists(out + ".partial-" + std::to_string(dead)));
  EXPECT_FALSE(fs::exists(out + ".tmp-" + std::to_string(dead)));
  EXPECT_TRUE(fs::exists(out + ".partial-" + std::to_string(alive)));
  EXPECT_TRUE(fs::exists(out + ".partial-" + std::to_string(dead) + ".tmp-" + std::to_string(alive)));
  EXPECT_TRUE(fs::exists(dir.file("other.clvr.partial-" + std::to_string(dead))));
  EXPECT_TRUE(fs::exists(dir.file("ct.clvr.partial-12x")));
  EXPECT_TRUE(removeStaleDebris(out).empty());
}

}  // namespace
}  // namespace clvr
