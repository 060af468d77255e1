// The benchmarks' command lines: CLI11, as the clvr CLI's, with the exits a
// run of many minutes needs: --help prints the usage (exit 0), and an
// unknown option, a missing value or a malformed number is one line on
// stderr and exit 2, before any work starts.
#pragma once

#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>

namespace clvr {

/// Parses argv into `app`: nothing when the tool should run, else the exit code to stop with.
inline std::optional<int> parseToolArgs(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s (see --help)\n", app.get_name().c_str(), e.what());
    return 2;
  }
}

}  // namespace clvr
