// The device error path: OpenCL error codes by name, one-line descriptions of
// cl::Error, and the out-of-device-memory check the residency manager uses.
#pragma once

#include <string>

#include "cl/opencl.h"

namespace clvr {

/// "CL_OUT_OF_RESOURCES" for -5; "CL_UNKNOWN_ERROR" for codes it does not know.
const char* clErrorName(cl_int code);
/// "OpenCL call clCreateImage failed: CL_INVALID_IMAGE_SIZE (-40)".
std::string describeClError(const cl::Error& e);
/// Whether `code` says the device ran out of memory for an object.
bool isOutOfDeviceMemory(cl_int code);

/// A device build failure, carrying the full build log.
class KernelBuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace clvr
