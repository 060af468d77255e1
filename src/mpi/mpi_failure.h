// The failure protocol: a rank never waits in a point-to-point exchange for a
// peer that has failed. Work that may fail (opening the volume and the
// device, planning under the budgets, reading and casting a frame's blocks)
// runs inside collectively(), which catches the rank's error and ends in a
// collective check every rank reaches: an all-reduce of the error flags and,
// if any is set, the first failing rank's message to everyone. Then every
// rank throws RankFailure together; rank 0 reports the one line ("rank R:
// reason"), the others stay quiet, and all exit non-zero before any output
// is written. MPI_Abort is left for errors outside these points (the
// executable's last resort in main()).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace clvr {

/// Some rank failed; what() is "rank R: reason" on every rank.
class RankFailure : public std::runtime_error {
 public:
  RankFailure(const std::string& what, bool report) : std::runtime_error(what), report_(report) {}
  /// True on the rank that prints the line (rank 0).
  bool report() const { return report_; }

 private:
  bool report_;
};

/// The collective check: `error` is this rank's failure ("" for none).
/// Throws RankFailure on every rank when any rank failed.
void agree(const std::string& error);

/// Runs `work`, turning what it throws into this rank's error, then agree().
void collectively(const std::function<void()>& work);

/// The one-line text of the exception being handled (OpenCL errors by name).
std::string currentErrorText();

}  // namespace clvr
