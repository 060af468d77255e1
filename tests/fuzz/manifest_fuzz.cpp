// libFuzzer target: store manifests (readManifest, streaming brick by brick)
// read from a scratch file, against a bricks.bin of 1 GiB that never exists
// (readManifest only compares offsets with its size).
#include "fuzz_support.h"
#include "store/manifest.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = clvr::fuzz::writeScratch(data, size, ".manifest.json");
  try {
    clvr::readManifest(path, "bricks.bin", uint64_t(1) << 30);
  } catch (const clvr::InputError&) {
  }
  return 0;
}
