// libFuzzer target: raw-volume JSON sidecars (readRawSidecar and
// readRawSidecarData) read from a scratch file.
#include "fuzz_support.h"
#include "io/raw_volume.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = clvr::fuzz::writeScratch(data, size, ".json");
  try {
    clvr::readRawSidecarData(path);
  } catch (const clvr::InputError&) {
  }
  try {
    clvr::readRawSidecar(path);
  } catch (const clvr::InputError&) {
  }
  return 0;
}
