// Progress on stderr: the bar's text, a bar redrawn in place when stderr is a
// terminal (a pseudo-terminal here), nothing when it is a file unless
// --progress asks for plain lines, and nothing but errors with --quiet.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "support/run_clvr.h"
#include "support/temp_dir.h"
#include "support/test_volumes.h"
#include "util/progress.h"

namespace clvr {
namespace {

TEST(Progress, FormatsBytesRateAndEta) {
  // 512 of 1024 MiB in 2 s: 268 MB/s, 2 s to go.
  EXPECT_EQ(formatProgress("convert", "bytes", 512ull << 20, 1024ull << 20, 2.0, 10),
            "convert [#####.....]  50% 512.0/1024.0 MiB  268 MB/s  ETA 0:02");
  EXPECT_EQ(formatProgress("render frame 2/3", "blocks", 10, 40, 4.0, 0),
            "render frame 2/3  25% 10/40 blocks  2.5 blocks/s  ETA 0:12");
  EXPECT_EQ(formatProgress("render", "blocks", 40, 40, 4.0, 0), "render 100% 40/40 blocks  10.0 blocks/s  in 0:04");
  // No rate in the first moments; no ETA without a rate.
  EXPECT_EQ(formatProgress("render", "blocks", 1, 40, 0.01, 0), "render   2% 1/40 blocks");
}

TEST(Progress, ModeFollowsTerminalFlagAndQuiet) {
  EXPECT_EQ(progressModeFor(true, false, false), ProgressMode::Bar);
  EXPECT_EQ(progressModeFor(false, false, false), ProgressMode::Off);
  EXPECT_EQ(progressModeFor(false, true, false), ProgressMode::Lines);
  EXPECT_EQ(progressModeFor(true, true, true), ProgressMode::Off);
}

/// A 96x80x72 uint8 raw file and the flags that describe it.
std::vector<std::string> convertArgs(const test::TempDir& dir, const std::string& out) {
  const VolumeInfo v = test::makeInfo(96, 80, 72, DType::U8);
  const std::vector<std::byte> data = test::randomVolume(v, 7);
  std::ofstream(dir.file("v.raw"), std::ios::binary).write(reinterpret_cast<const char*>(data.data()), data.size());
  return {"convert", dir.file("v.raw"), dir.file(out), "--dims", "96,80,72", "--dtype", "uint8", "--brick", "16"};
}

TEST(ProgressCli, ConvertDrawsABarOnATerminal) {
  test::TempDir dir;
  const auto r = test::runClvrOnPty(convertArgs(dir, "s.clvr"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // Redrawn in place with '\r', ending at 100% with a newline, then the summary.
  EXPECT_NE(r.out.find("\rconvert ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("100% 0.5/0.5 MiB"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\rpyramid ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("clvr: wrote "), std::string::npos) << r.out;
  const size_t last_bar = r.out.rfind("\rpyramid [");
  EXPECT_LT(r.out.find('\n', last_bar), r.out.find("clvr: wrote")) << "the bar's line is not ended";
}

TEST(ProgressCli, NothingWhenStderrIsAFileUnlessAsked) {
  test::TempDir dir;
  const auto plain = test::runClvr(convertArgs(dir, "a.clvr"));
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.err.find("convert"), std::string::npos) << plain.err;
  EXPECT_EQ(std::count(plain.err.begin(), plain.err.end(), '\n'), 1) << plain.err;  // the summary only
  EXPECT_EQ(plain.err.find('\r'), std::string::npos);

  auto args = convertArgs(dir, "b.clvr");
  args.push_back("--progress");
  const auto forced = test::runClvr(args);
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(forced.err.find('\r'), std::string::npos) << "plain lines, no redraws";
  EXPECT_NE(forced.err.find("convert 100% 0.5/0.5 MiB"), std::string::npos) << forced.err;
  EXPECT_NE(forced.err.find("pyramid 100%"), std::string::npos) << forced.err;

  args = convertArgs(dir, "c.clvr");
  args.push_back("--quiet");
  const auto quiet = test::runClvrOnPty(args);
  ASSERT_EQ(quiet.exit_code, 0) << quiet.out;
  EXPECT_EQ(quiet.out, "");
}

TEST(ProgressCli, QuietStillReportsErrors) {
  test::TempDir dir;
  auto args = convertArgs(dir, "s.clvr");
  args.push_back("--quiet");
  args.push_back("--mem");
  args.push_back("1K");
  const auto r = test::runClvr(args);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.err.rfind("clvr: error: ", 0), 0u) << r.err;
}

}  // namespace
}  // namespace clvr
