// The progress line's text and its drawing on stderr.
#include "util/progress.h"

#include <cinttypes>
#include <cmath>
#include <sstream>
#include <utility>

namespace clvr {
namespace {

std::string mib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", double(bytes) / (1024.0 * 1024.0));
  return buf;
}

std::string clock(double s) {
  const int64_t t = int64_t(std::llround(s));
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%" PRId64 ":%02d:%02d", t / 3600, int(t / 60 % 60), int(t % 60));
  else
    std::snprintf(buf, sizeof buf, "%d:%02d", int(t / 60), int(t % 60));
  return buf;
}

}  // namespace

ProgressMode progressModeFor(bool is_tty, bool forced, bool quiet) {
  if (quiet) return ProgressMode::Off;
  if (is_tty) return ProgressMode::Bar;
  return forced ? ProgressMode::Lines : ProgressMode::Off;
}

std::string formatProgress(const std::string& label, const std::string& unit, uint64_t done, uint64_t total,
                           double seconds, int bar_width) {
  const double frac = total > 0 ? std::min(1.0, double(done) / double(total)) : 1.0;
  std::ostringstream s;
  s << label << " ";
  if (bar_width > 0) {
    const int full = int(frac * bar_width);
    s << "[" << std::string(size_t(full), '#') << std::string(size_t(bar_width - full), '.') << "] ";
  }
  char pct[8];
  std::snprintf(pct, sizeof pct, "%3d%%", int(frac * 100.0));
  s << pct << " ";
  const bool bytes = unit == "bytes";
  if (bytes) s << mib(done) << "/" << mib(total) << " MiB";
  else s << done << "/" << total << " " << unit;
  // The first moments give no rate worth showing.
  if (done > 0 && (seconds > 0.2 || (done >= total && seconds > 0))) {
    const double rate = double(done) / seconds;
    char r[32];
    if (bytes) std::snprintf(r, sizeof r, "%.0f MB/s", rate / 1e6);
    else std::snprintf(r, sizeof r, "%.1f %s/s", rate, unit.c_str());
    s << "  " << r;
    if (done < total) s << "  ETA " << clock(double(total - done) / rate);
    else s << "  in " << clock(seconds);
  }
  return s.str();
}

ProgressBar::ProgressBar(ProgressMode mode, std::string label, std::string unit, std::FILE* out)
    : mode_(mode), label_(std::move(label)), unit_(std::move(unit)), out_(out),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(uint64_t done, uint64_t total) {
  if (mode_ == ProgressMode::Off) return;
  done_ = done, total_ = total;
  const auto now = std::chrono::steady_clock::now();
  const double secs = std::chrono::duration<double>(now - start_).count();
  const bool end = done >= total;
  if (mode_ == ProgressMode::Bar) {
    if (!end && open_line_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    // \033[K clears what a longer previous line left at the end.
    std::fprintf(out_, "\r%s\033[K", formatProgress(label_, unit_, done, total, secs, 24).c_str());
    open_line_ = true;
    if (end) finish();
    std::fflush(out_);
    return;
  }
  const int decile = total > 0 ? int(10 * std::min(done, total) / total) : 10;
  if (decile == last_decile_) return;
  last_decile_ = decile;
  std::fprintf(out_, "%s\n", formatProgress(label_, unit_, done, total, secs, 0).c_str());
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (mode_ == ProgressMode::Bar && open_line_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  open_line_ = false;
}

void ProgressBar::restart(std::string label) {
  finish();
  label_ = std::move(label);
  start_ = std::chrono::steady_clock::now();
  last_decile_ = -1;
}

}  // namespace clvr
