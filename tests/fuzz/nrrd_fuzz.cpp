// libFuzzer target: NRRD headers (parseNrrdHeader), and for small volumes the
// whole open-and-read path, raw or gzip, through a scratch file.
#include <vector>

#include "fuzz_support.h"
#include "io/nrrd_reader.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const clvr::NrrdHeader h = clvr::parseNrrdHeader(text, "fuzz.nrrd");
    if (h.detached || h.desc.info.voxelCount() > clvr::fuzz::kMaxReadVoxels) return 0;
    const std::string path = clvr::fuzz::writeScratch(data, size, ".nrrd");
    const auto r = clvr::openNrrd(path);
    std::vector<std::byte> out(r->info().bytes());
    r->readBox(clvr::Box3{{0, 0, 0}, r->info().dims}, out.data());
  } catch (const clvr::InputError&) {
    // Expected: a clear one-line error for a bad header or data.
  }
  return 0;
}
