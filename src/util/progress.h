// Progress of long passes (a conversion's bytes, a render's blocks) as a
// plain callback the library calls, and the stderr bar the CLI draws from it.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace clvr {

/// `done` of `total` units of one pass so far, called by the thread doing the
/// work (often, so keep it cheap); done == total at the end of the pass.
using ProgressFn = std::function<void(uint64_t done, uint64_t total)>;

/// How the CLI shows progress: nothing, a bar redrawn in place (stderr is a
/// terminal), or plain lines (forced with --progress into a file or pipe).
enum class ProgressMode { Off, Bar, Lines };

/// Off when quiet; Bar on a terminal; Lines when forced; else Off.
ProgressMode progressModeFor(bool is_tty, bool forced, bool quiet);

/// One line of progress: "convert  45% 12.0/27.0 MiB  105 MB/s  ETA 0:02" for
/// units "bytes", "render  12/40 blocks  20 blocks/s  ETA 0:01" otherwise;
/// `bar_width` > 0 adds a [####....] bar. Rate and ETA need seconds > 0.
std::string formatProgress(const std::string& label, const std::string& unit, uint64_t done, uint64_t total,
                           double seconds, int bar_width);

/// Draws one pass's progress on `out`: Bar mode redraws one line with '\r'
/// (at most 10 times a second) and ends it with a newline; Lines mode prints
/// a line at every 10% and at the end. Off draws nothing.
class ProgressBar {
 public:
  ProgressBar(ProgressMode mode, std::string label, std::string unit, std::FILE* out = stderr);
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(uint64_t done, uint64_t total);
  /// Ends the line (Bar) once; later updates start a new one.
  void finish();
  /// Restarts the clock and the label for the next pass (e.g. the next frame).
  void restart(std::string label);

 private:
  ProgressMode mode_;
  std::string label_, unit_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_decile_ = -1;
  bool open_line_ = false;
  uint64_t done_ = 0, total_ = 0;
};

}  // namespace clvr
