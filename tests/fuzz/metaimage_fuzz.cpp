// libFuzzer target: MetaImage headers (parseMetaImageHeader), and for small
// LOCAL volumes the open-and-read path, raw or zlib, through a scratch file.
#include <vector>

#include "fuzz_support.h"
#include "io/metaimage_reader.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const clvr::MetaImageHeader h = clvr::parseMetaImageHeader(text, "fuzz.mha");
    if (!h.local || h.desc.info.voxelCount() > clvr::fuzz::kMaxReadVoxels) return 0;
    const std::string path = clvr::fuzz::writeScratch(data, size, ".mha");
    const auto r = clvr::openMetaImage(path);
    std::vector<std::byte> out(r->info().bytes());
    r->readBox(clvr::Box3{{0, 0, 0}, r->info().dims}, out.data());
  } catch (const clvr::InputError&) {
  }
  return 0;
}
