// Store verification: manifest validation, then one sequential pass over each
// level's bricks.bin, hashing every brick.
#include "store/store_verify.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <numeric>

#include <xxhash.h>

#include "io/file_io.h"
#include "store/manifest.h"
#include "store/store_source.h"
#include "store/value_histogram.h"
#include "util/error.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;

// Bricks are read in runs of consecutive offsets up to this many bytes: large
// enough for full disk bandwidth, small enough that the reused buffer stays in
// cache (64 MiB runs were 1.7x slower from the page cache: first-touch faults
// and a cold buffer).
constexpr uint64_t kChunkBytes = uint64_t(8) << 20;

// histogram.json (optional): its hash, and as many counts as level 0 has
// samples (integers: all of them; float32: at most, NaNs are not counted).
void verifyHistogram(const fs::path& dir, const VolumeInfo& v, VerifyReport& r) {
  try {
    const std::optional<ValueHistogram> h = readHistogramFile(dir.string());
    if (!h) return;
    r.histogram = true;
    const uint64_t total = h->total(), samples = uint64_t(v.voxelCount());
    if (v.dtype == DType::F32 ? total > samples : total != samples)
      r.problems.push_back(fmt(kHistogramFile, ": counts ", total, " samples, level 0 has ", samples));
  } catch (const InputError& e) {
    r.problems.push_back(e.what());
  }
}

void verifyLevel(const fs::path& dir, int level, VerifyReport& r, const std::function<void(const BadBrick&)>& on_bad) {
  const std::string manifest_path = (dir / kManifestFile).string();
  const std::string data_path = (dir / kBricksFile).string();
  File data;
  Manifest m;
  try {
    data = File::openRead(data_path);
    m = readManifest(manifest_path, data_path, data.size());
  } catch (const InputError& e) {
    r.problems.push_back(fmt("level ", level, ": ", e.what()));
    return;
  }
  ++r.levels;
  if (level == 0) verifyHistogram(dir, m.info, r);
  std::vector<size_t> order(m.bricks.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return m.bricks[a].offset < m.bricks[b].offset; });
  std::vector<std::byte> chunk;
  const auto bad = [&](int64_t index, std::string reason) {
    r.bad.push_back({level, index, std::move(reason)});
    if (on_bad) on_bad(r.bad.back());
  };
  for (size_t i = 0; i < order.size();) {
    // A run of bricks stored back to back, at most kChunkBytes (or one brick).
    const uint64_t start = m.bricks[order[i]].offset;
    uint64_t end = start + m.bricks[order[i]].bytes;
    size_t j = i + 1;
    while (j < order.size() && m.bricks[order[j]].offset == end && end - start + m.bricks[order[j]].bytes <= kChunkBytes)
      end += m.bricks[order[j++]].bytes;
    chunk.resize(size_t(end - start));
    const uint64_t got = data.readAt(start, chunk.data(), end - start);
    for (size_t k = i; k < j; ++k) {
      const BrickInfo& b = m.bricks[order[k]];
      const uint64_t at = b.offset - start;
      ++r.bricks;
      if (at + b.bytes > got) {
        bad(int64_t(order[k]), fmt("bricks.bin ends at byte ", start + got, " inside it"));
        continue;
      }
      r.bytes += b.bytes;
      const uint64_t hash = XXH3_64bits(chunk.data() + at, size_t(b.bytes));
      if (hash != b.hash) bad(int64_t(order[k]), fmt("XXH3-64 ", hashHex(hash), ", manifest says ", hashHex(b.hash)));
    }
    i = j;
  }
}

}  // namespace

VerifyReport verifyStore(const std::string& dir, const std::function<void(const BadBrick&)>& on_bad) {
  if (!isStore(dir))
    throw InputError(fmt("verify '", dir, "': not a clvr store (expected a directory holding ", kManifestFile, ")"));
  const auto t0 = std::chrono::steady_clock::now();
  VerifyReport r;
  verifyLevel(dir, 0, r, on_bad);
  // Levels as openPyramid discovers them: lod1, lod2, ... up to the first missing.
  for (int l = 1; isStore((fs::path(dir) / fmt("lod", l)).string()); ++l) verifyLevel(fs::path(dir) / fmt("lod", l), l, r, on_bad);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace clvr
