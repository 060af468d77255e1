// libFuzzer target: transfer-function files -- clvr's {"points": ...} and
// ParaView colour-map arrays (every colour space, opacity Points) -- read
// from a scratch file, by entry name and with a window, then sampled into
// the classification table.
#include "fuzz_support.h"
#include "render/scene/transfer_function.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = clvr::fuzz::writeScratch(data, size, ".tf.json");
  for (const char* name : {"", "a"}) {
    try {
      const clvr::TransferFunction tf =
          clvr::loadTransferFunction(path, name, std::array<double, 2>{-1.0, 1.0}, 0.0, 255.0);
      clvr::buildTfTable(tf, 0.5, 64);
    } catch (const clvr::InputError&) {
    }
  }
  return 0;
}
