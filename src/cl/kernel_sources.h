// Access to the kernel sources embedded at build time (cmake/EmbedKernels.cmake).
#pragma once

namespace clvr {

/// The text of kernels/NAME.cl with its shared headers inlined. Throws
/// std::logic_error for an unknown name.
const char* kernelSource(const char* name);

}  // namespace clvr
