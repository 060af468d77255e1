// libFuzzer target: NIfTI-1 headers (parseNiftiHeader, both byte orders),
// and for small volumes the open-and-read path of .nii through a scratch file.
#include <vector>

#include "fuzz_support.h"
#include "io/nifti_reader.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const clvr::DataDesc d =
        clvr::parseNiftiHeader(reinterpret_cast<const std::byte*>(data), size, "fuzz.nii", false);
    clvr::parseNiftiHeader(reinterpret_cast<const std::byte*>(data), size, "fuzz.nii.gz", true);
    if (d.info.voxelCount() > clvr::fuzz::kMaxReadVoxels) return 0;
    const std::string path = clvr::fuzz::writeScratch(data, size, ".nii");
    const auto r = clvr::openNifti(path);
    std::vector<std::byte> out(r->info().bytes());
    r->readBox(clvr::Box3{{0, 0, 0}, r->info().dims}, out.data());
  } catch (const clvr::InputError&) {
  }
  return 0;
}
