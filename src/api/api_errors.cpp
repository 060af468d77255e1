// Internal exceptions as clvr::Error.
#include "api/api_errors.h"

#include "cl/cl_error.h"
#include "cl/opencl.h"
#include "util/error.h"

namespace clvr {
namespace {

/// One line: a trailing newline some messages carry is dropped.
std::string oneLine(std::string m) {
  while (!m.empty() && m.back() == '\n') m.pop_back();
  return m;
}

}  // namespace

Error currentError() {
  try {
    throw;
  } catch (const Error& e) {
    return e;
  } catch (const InputError& e) {
    return Error(Error::Kind::Input, oneLine(e.what()));
  } catch (const BudgetError& e) {
    return Error(Error::Kind::Budget, oneLine(e.what()));
  } catch (const cl::Error& e) {
    return Error(Error::Kind::Device, oneLine(describeClError(e)));
  } catch (const std::exception& e) {
    return Error(Error::Kind::Other, oneLine(e.what()));
  } catch (...) {
    return Error(Error::Kind::Other, "unknown error");
  }
}

}  // namespace clvr
