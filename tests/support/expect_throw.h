// Catching an expected exception in a test and handing back its message, so
// the test can check the message for the words a user needs.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace clvr::test {

/// Runs `f`, records a failure unless it throws E, and returns the message.
template <typename E, typename F>
std::string messageOf(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return {};
}

}  // namespace clvr::test
