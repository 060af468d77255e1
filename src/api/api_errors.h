// Internal exceptions (InputError, BudgetError, cl::Error, ...) as the
// public clvr::Error, with the message `clvr` prints after "clvr: error: ".
#pragma once

#include <exception>
#include <string>
#include <utility>

#include "clvr/clvr.h"

namespace clvr {

/// The clvr::Error for the exception being handled (call inside a catch).
Error currentError();

/// Runs `f`, turning any exception but clvr::Error into one.
template <typename F>
auto translateErrors(F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const Error&) {
    throw;
  } catch (...) {
    throw currentError();
  }
}

}  // namespace clvr
