// The render-time input policy: store, memory, cached store or in place.
#include "store/input_source.h"

#include <algorithm>

#include "io/slab_stream_reader.h"
#include "store/memory_source.h"
#include "store/pyramid.h"
#include "store/region_source.h"
#include "store/store_cache.h"
#include "store/store_source.h"
#include "util/error.h"

namespace clvr {

const char* inputModeName(InputMode m) {
  switch (m) {
    case InputMode::Store: return "store";
    case InputMode::Memory: return "memory";
    case InputMode::CachedStore: return "cached-store";
    case InputMode::InPlace: return "in-place";
  }
  return "?";
}

std::vector<std::byte> decodeVolume(const RegionReader& in, uint64_t slab_bytes) {
  const VolumeInfo& v = in.info();
  const uint64_t slice = uint64_t(v.dims[0]) * uint64_t(v.dims[1]) * uint64_t(dtypeBytes(v.dtype));
  const int64_t step = std::max<int64_t>(1, int64_t(slab_bytes / slice));
  std::vector<std::byte> data(v.bytes());
  for (int64_t z = 0; z < v.dims[2]; z += step) {
    const Box3 slab{{0, 0, z}, {v.dims[0], v.dims[1], std::min(v.dims[2], z + step)}};
    in.readBox(slab, data.data() + uint64_t(z) * slice);
  }
  return data;
}

namespace {

std::string rawFlagsKey(const RawFlags& f) {
  return fmt(f.dims, "|", f.dtype, "|", f.spacing, "|", f.origin, "|", f.header_bytes, "|", f.big_endian);
}

void openInPlace(InputSource& s, std::unique_ptr<RegionReader> reader) {
  s.mode = InputMode::InPlace;
  s.live = reader->sampleReader();
  s.levels.push_back(std::make_unique<RegionSource>(std::move(reader), kInputBrick, 2));
}

// The cached store of a large input that cannot seek: reused, or made now.
void openCached(InputSource& s, const std::string& path, const RawFlags& flags, std::unique_ptr<RegionReader> reader,
                uint64_t host_mem) {
  const StoreCache cache(storeCacheConfigFromEnv());
  const SampleReader& samples = *reader->sampleReader();
  if (!cache.enabled()) {
    s.notes.push_back(fmt("no store cache (CLVR_STORE_CACHE=0 or no cache directory): reading '", path,
                          "' in place, which decompresses it again for every brick; 'clvr convert' it once instead"));
    return openInPlace(s, std::move(reader));
  }
  std::vector<std::string> files = samples.files();
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec) && std::find(files.begin(), files.end(), path) == files.end())
    files.insert(files.begin(), path);  // a detached header (.nhdr, .mhd) changes the samples too
  const std::string key = storeCacheKey(files, rawFlagsKey(flags));
  s.cached_store = cache.storePath(key);
  if (cache.lookup(key)) {
    s.mode = InputMode::CachedStore;
    s.cache_hit = true;
    s.notes.push_back(fmt("rendering the cached store ", s.cached_store, " of '", path,
                          "' (made by an earlier render; delete ", cache.dir().string(), " to clear the cache)"));
    for (auto& l : openPyramid(s.cached_store)) s.levels.push_back(std::move(l));
    return;
  }
  ConvertOptions opt;
  // The conversion runs before the render allocates anything: it may use the whole host budget.
  opt.mem_bytes = std::clamp<uint64_t>(host_mem, minConvertMemory(reader->info(), opt), opt.mem_bytes);
  const uint64_t need = expectedStoreBytes(reader->info(), opt);
  if (!cache.makeRoom(need)) {
    s.notes.push_back(fmt("the store of '", path, "' (", need, " bytes) exceeds the store cache budget of ",
                          cache.budget(), " bytes (CLVR_STORE_CACHE): reading it in place, which decompresses it "
                          "again for every brick; 'clvr convert' it once instead"));
    s.cached_store.clear();
    return openInPlace(s, std::move(reader));
  }
  const SlabStreamReader stream(*reader);  // overlapping z-slabs and tiles decode once
  cache.create(key, stream, opt);
  s.mode = InputMode::CachedStore;
  s.decoded = samples.bytesDecoded();
  s.notes.push_back(fmt("converted '", path, "' once into the cached store ", s.cached_store,
                        " for this and later renders of the unchanged file (delete ", cache.dir().string(),
                        " to clear the cache)"));
  for (auto& l : openPyramid(s.cached_store)) s.levels.push_back(std::move(l));
}

}  // namespace

InputSource openInput(const std::string& path, const RawFlags& flags, uint64_t host_mem) {
  InputSource s;
  if (isStore(path)) {
    for (auto& l : openPyramid(path)) {
      if (s.levels.empty() && !l->storesCellRanges())
        s.notes.push_back(fmt(l->describe(), " is an older format (version ", l->manifest().version,
                              ", no stored macro-cell ranges): computing them as its bricks are first read; convert "
                              "it again to store them"));
      s.levels.push_back(std::move(l));
    }
    return s;
  }
  std::unique_ptr<RegionReader> reader = openVolume(path, flags);
  const VolumeInfo v = reader->info();
  const SampleReader* samples = reader->sampleReader();
  if (v.bytes() <= host_mem / 2) {
    s.mode = InputMode::Memory;
    std::vector<std::byte> data = decodeVolume(*reader);
    s.decoded = samples ? samples->bytesDecoded() : 0;
    s.memory_bytes = data.size();
    s.levels.push_back(std::make_unique<MemorySource>(std::move(data), v, kInputBrick, 2));
    return s;
  }
  if (!samples || samples->seekable()) {
    openInPlace(s, std::move(reader));
    return s;
  }
  openCached(s, path, flags, std::move(reader), host_mem);
  return s;
}

}  // namespace clvr
