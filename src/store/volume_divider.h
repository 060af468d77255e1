// The volume divider: one streaming pass that cuts a volume read through any
// RegionReader into a brick store (format in manifest.h), within a memory
// budget, creating the store atomically.
//
// Memory bound. The pass walks z-slabs of bricks; within a slab it reads one
// tile of bricks at a time (several rows of bricks when a whole row fits,
// else part of one row) with a single readBox of the tile's data box, cuts
// each brick from it into a brick buffer, hashes it and appends it to
// bricks.bin. planTiles sizes the tile so that read buffer + brick buffer
// <= mem_bytes. Besides those two buffers the pass keeps one BrickInfo per
// brick for the manifest (~100 bytes each, 100 KiB for a 1000-brick volume)
// and a 1 MiB manifest write buffer, so peak resident memory is about
// mem_bytes + a small constant (a few MiB beyond the process's code and
// libraries; the clvr executable's baseline is ~130 MiB). Input is read
// with pread and output written with write, through the page cache, which is
// not the process's memory.
#pragma once

#include <cstdint>
#include <string>

#include "io/region_reader.h"
#include "store/manifest.h"
#include "util/progress.h"

namespace clvr {

/// How to cut the volume, and the memory the pass may use.
struct ConvertOptions {
  int64_t brick_size = 64;            ///< brick core edge in samples
  int ghost = 2;                      ///< ghost width stored on every inner face
  uint64_t mem_bytes = 256ull << 20;  ///< read buffer + brick buffer budget
  /// Format version to write: kStoreVersion, or 1 (no macro.bin), which
  /// tests use to make the stores an older clvr wrote.
  int store_version = kStoreVersion;
  /// Whether to store the value histogram (histogram.json, value_histogram.h):
  /// level 0 does; pyramid levels do not need one, and version 1 stores
  /// (as the clvr before it wrote) have none.
  bool histogram = true;
  /// Called with (bytes of the volume done, its bytes) after each tile;
  /// buildPyramid reports over all its levels together.
  ProgressFn progress;
};

/// How the pass tiles each z-slab of bricks.
struct TilePlan {
  int64_t tile_x = 1;        ///< bricks per tile along x
  int64_t tile_y = 1;        ///< bricks per tile along y (> 1 only when a tile spans all of x)
  uint64_t read_bytes = 0;   ///< read buffer: an upper bound on any tile's data box
  uint64_t brick_bytes = 0;  ///< brick buffer: the largest brick's data box
};

/// What a conversion did.
struct ConvertReport {
  uint64_t bytes_read = 0;     ///< bytes delivered by readBox (ghosts between tiles are read twice)
  uint64_t bytes_written = 0;  ///< bricks.bin, macro.bin, manifest.json and histogram.json
  int64_t bricks = 0;
  double seconds = 0.0;
  TilePlan plan;
};

/// The smallest mem_bytes convertToStore accepts for `v` and `opt`: one
/// brick's data box to read into plus one to cut into.
uint64_t minConvertMemory(const VolumeInfo& v, const ConvertOptions& opt);

/// The largest tiles whose buffers fit opt.mem_bytes: whole rows of bricks
/// (contiguous reads) when one row fits, else as many bricks of a row as fit.
/// Throws BudgetError, naming the minimum, if mem_bytes < minConvertMemory.
TilePlan planTiles(const VolumeInfo& v, const ConvertOptions& opt);

/// Converts `in` into a new store directory `out_dir` in one pass (see the
/// memory bound above). Bricks are written in index order with their value
/// range (float32 NaNs ignored, see computeRange) and XXH3-64 hash, and
/// (version 2) each brick's macro-cell ranges into macro.bin, computed from
/// the brick while it is in memory.
/// The store is built in the sibling directory `out_dir.tmp-<pid>`, fsynced
/// and renamed into place, so `out_dir` either appears complete or not at all;
/// on any error the temporary directory is removed. Never modifies the input.
/// Throws InputError if `out_dir` exists or cannot be created, or the input or
/// options are invalid; BudgetError if mem_bytes is too small.
ConvertReport convertToStore(const RegionReader& in, const std::string& out_dir, const ConvertOptions& opt);

}  // namespace clvr
