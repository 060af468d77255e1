// Error types by audience: user input (InputError), invariants (CHECK) and
// device errors (src/cl/cl_error.h). main() and the tests catch them once.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace clvr {

/// Bad input from the user: a file, a flag or a header. The message is one line
/// that names the file or flag, the problem and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Stored data that fails its checksum: the render stops, or with
/// --skip-corrupt leaves out the block that holds it.
class CorruptDataError : public InputError {
 public:
  using InputError::InputError;
};

/// A budget (memory, device limits) that cannot be met.
class BudgetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
[[noreturn]] void checkFailed(const char* expr, const char* file, int line, const std::string& msg);
}  // namespace detail

/// Builds a one-line message from stream-able parts: fmt("dims ", x, " too large").
template <typename... Args>
std::string fmt(const Args&... args) {
  std::ostringstream s;
  if constexpr (sizeof...(Args) > 0) (s << ... << args);
  return s.str();
}

}  // namespace clvr

/// Invariant check, active in every build: a failure is a bug in clvr.
/// CLVR_CHECK(cond) or CLVR_CHECK(cond, parts...) with parts for the message.
/// (The extra "" lets C++17 -Wpedantic accept a check without message parts.)
#define CLVR_CHECK(...) CLVR_CHECK_IMPL_(__VA_ARGS__, "")
#define CLVR_CHECK_IMPL_(cond, ...)                                                \
  do {                                                                             \
    if (!(cond)) ::clvr::detail::checkFailed(#cond, __FILE__, __LINE__, ::clvr::fmt(__VA_ARGS__)); \
  } while (0)
