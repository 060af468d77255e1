// Runs the built `clvr` executable as a user would, capturing its exit code
// and output, so tests can check what the command line does with bad input.
#pragma once

#include <string>
#include <vector>

namespace clvr::test {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

/// Runs clvr with `args` (no shell), with standard input closed.
CommandResult runClvr(const std::vector<std::string>& args);

/// Runs clvr with stdin, stdout and stderr on a new pseudo-terminal (as in
/// a user's shell); `out` holds everything it wrote there, `err` is empty.
CommandResult runClvrOnPty(const std::vector<std::string>& args);

}  // namespace clvr::test
