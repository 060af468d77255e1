// Finding and removing the debris of killed conversions.
#include "store/stale_debris.h"

#include <cerrno>
#include <filesystem>
#include <regex>

#include <signal.h>

namespace clvr {

namespace fs = std::filesystem;

bool processExists(long pid) {
  if (pid <= 0) return false;
  return ::kill(pid_t(pid), 0) == 0 || errno != ESRCH;
}

std::vector<std::string> removeStaleDebris(const std::string& out) {
  std::vector<std::string> removed;
  const fs::path target = fs::absolute(fs::path(out)).lexically_normal();
  const fs::path dir = target.parent_path();
  const std::string name = target.filename().string();
  if (name.empty()) return removed;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return removed;
  // NAME.partial-PID, NAME.tmp-PID, NAME.partial-PID.tmp-PID (the divider's
  // own temporary inside convert's partial name); every PID must be gone.
  const std::regex pattern("\\.(partial|tmp)-([0-9]{1,9})(\\.tmp-([0-9]{1,9}))?");
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.size() <= name.size() || entry.compare(0, name.size(), name) != 0) continue;
    std::smatch m;
    const std::string rest = entry.substr(name.size());
    if (!std::regex_match(rest, m, pattern)) continue;
    if (processExists(std::stol(m[2])) || (m[4].matched && processExists(std::stol(m[4])))) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);
    if (!rm) removed.push_back(it->path().string());
  }
  return removed;
}

}  // namespace clvr
