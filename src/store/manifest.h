// The on-disk store format, version 2: a directory holding `manifest.json`
// (grid, brick layout, and each brick's offset, size, value range and hash),
// `bricks.bin` (every brick's data box, x fastest, back to back in brick
// index order) and `macro.bin` (every brick's macro-cell ranges, one record
// per brick in brick index order, see cellRecordBytes in cell_ranges.h).
// Version 1 is version 2 without macro.bin and "macro_cell"; it still opens,
// its cell ranges computed from the bricks as they are first used. Writing and validating the manifest live here so that the
// divider that writes stores and the source that reads them share one format.
//
// manifest.json, one brick per line so a store can be inspected with a pager:
//   {"format":"clvr-store","version":1,"dims":[nx,ny,nz],"dtype":"uint16",
//    "spacing":[sx,sy,sz],"origin":[ox,oy,oz],"brick_size":64,"ghost":2,
//    "macro_cell":8,"bricks":[
//   {"core":[x0,y0,z0,x1,y1,z1],"offset":0,"bytes":628864,"range":[lo,hi],"hash":"<16 hex digits>"},
//   ...]}
// "core" is the half-open box of samples the brick owns; its data box is the
// core grown by "ghost" and clamped to the volume (layoutBricks). "range" is
// null when the brick has no value (all float32 NaN); an infinite bound is
// written as the string "inf" or "-inf". "hash" is XXH3-64 of the brick's bytes.
// "macro_cell" is the macro-cell edge macro.bin was written with; a store
// whose edge is not this clvr's kMacroCell is read like a version 1 store.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/file_io.h"
#include "store/brick_source.h"

namespace clvr {

constexpr const char* kManifestFile = "manifest.json";
constexpr const char* kBricksFile = "bricks.bin";
constexpr const char* kMacroFile = "macro.bin";
constexpr const char* kStoreFormat = "clvr-store";
constexpr int kStoreVersion = 2;
/// The oldest version this clvr opens.
constexpr int kOldestStoreVersion = 1;

/// Everything a store's manifest says.
struct Manifest {
  VolumeInfo info;
  int64_t brick_size = 64;
  int ghost = 2;
  int version = kStoreVersion;  ///< written as is; kOldestStoreVersion..kStoreVersion
  int macro_cell = kMacroCell;  ///< cell edge of macro.bin (version 2; not written for 1)
  std::vector<BrickInfo> bricks;  ///< in brick index order, with offset, bytes, range and hash
};

/// Writes `m` as manifest text to `out` in chunks, so memory stays a small
/// constant beyond `m` itself however many bricks there are.
void writeManifest(const Manifest& m, File& out);

/// Reads the manifest at `manifest_path` and checks all of it: format name,
/// version (kOldestStoreVersion..kStoreVersion), grid (validateVolumeInfo), brick parameters, every brick's core
/// and size against layoutBricks, and every brick inside the `data_bytes`
/// bytes of `data_path`. Throws InputError naming the file on any mismatch.
Manifest readManifest(const std::string& manifest_path, const std::string& data_path, uint64_t data_bytes);

/// A hash as the manifest spells it: 16 lowercase hex digits.
std::string hashHex(uint64_t hash);

}  // namespace clvr
