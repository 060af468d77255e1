// Debris of killed conversions: `convert` builds OUT under `OUT.partial-PID`
// (level 0 and pyramid) and the divider under `<dir>.tmp-PID`, renamed into
// place on success. A conversion killed by SIGKILL cannot remove them; the
// next conversion to the same OUT removes those whose PID no longer runs.
#pragma once

#include <string>
#include <vector>

namespace clvr {

/// Removes `out.partial-PID`, `out.tmp-PID` and `out.partial-PID.tmp-PID`
/// siblings of `out` whose process PID no longer exists, and returns the
/// paths removed. Debris of a running process (another conversion in
/// progress) is left alone.
std::vector<std::string> removeStaleDebris(const std::string& out);

/// Whether process `pid` exists (kill(pid, 0) does not fail with ESRCH).
bool processExists(long pid);

}  // namespace clvr
