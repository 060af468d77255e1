// The input policy of `clvr render` (and of any later library or Python
// entry): how a path becomes the brick sources a render reads, so that every
// input is read at most once per render.
//
//   store             opened as it is, with its pyramid             "store"
//   decoded volume <= host_mem / 2
//                     decoded once, in order, into memory            "memory"
//   larger, and compressed or image slices (cannot seek cheaply)
//                     converted once into the store cache (store_cache.h),
//                     reused while the files are unchanged            "cached-store"
//   larger and uncompressed, or no room in the store cache
//                     read in place, brick by brick                  "in-place"
//
// Uncompressed inputs too big for memory are read in place rather than
// copied into the cache: a seek costs nothing there, and a copy would cost a
// full pass and the volume's size in disk. In memory mode the decoded volume
// counts against --host-mem: the brick cache gets what is left.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/open_volume.h"
#include "io/sample_reader.h"
#include "store/brick_source.h"

namespace clvr {

/// Which path openInput took (the --stats key input.mode).
enum class InputMode { Store, Memory, CachedStore, InPlace };
/// "store", "memory", "cached-store" or "in-place".
const char* inputModeName(InputMode m);

/// Virtual brick edge of inputs in memory or read in place: small enough for
/// tight device budgets (a store keeps the bricks it was written with).
constexpr int64_t kInputBrick = 32;

/// The brick sources of an input and how they were made.
struct InputSource {
  std::vector<std::unique_ptr<BrickSource>> levels;  ///< level 0 first, then any pyramid levels
  InputMode mode = InputMode::Store;
  uint64_t memory_bytes = 0;       ///< host memory the decoded volume holds (memory mode)
  std::string cached_store;        ///< cached-store mode: the store's directory
  bool cache_hit = false;          ///< cached-store mode: made by an earlier render
  std::vector<std::string> notes;  ///< one line each for the user (what was cached, and why not)

  /// Bytes read or decompressed from the input's files by this render so far
  /// (in place: grows as bricks are read).
  uint64_t bytesDecoded() const { return decoded + (live ? live->bytesDecoded() : 0); }

  uint64_t decoded = 0;                ///< bytes decoded while opening
  const SampleReader* live = nullptr;  ///< in place: the reader still reading (owned by levels[0])
};

/// Opens `path` (a store, or any input openVolume reads, with `flags`) by the
/// policy above for a render whose host budget is `host_mem` bytes.
/// Throws InputError on bad input; a failed conversion leaves no cache entry.
InputSource openInput(const std::string& path, const RawFlags& flags, uint64_t host_mem);

/// Decodes all of `in` into memory with one pass of full-slice reads of at
/// most `slab_bytes` each (so compressed data is inflated once, in order).
std::vector<std::byte> decodeVolume(const RegionReader& in, uint64_t slab_bytes = 64ull << 20);

}  // namespace clvr
