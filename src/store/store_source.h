// Opening a brick store written by the volume divider (format in manifest.h)
// and reading its bricks with one positioned read each, checked by hash.
#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "io/file_io.h"
#include "store/brick_source.h"
#include "store/manifest.h"

namespace clvr {

/// Bytes of macro.bin a StoreSource reads at once (a 32^3 brick's record is 520).
constexpr uint64_t kCellChunkBytes = 64 << 10;

/// The BrickSource over a store directory: the out-of-core path.
class StoreSource : public BrickSource {
 public:
  /// Opens and validates the store at `dir` (see readManifest); throws
  /// InputError naming the store if it is missing, malformed, of another
  /// version, or its bricks.bin is shorter than the manifest says.
  explicit StoreSource(const std::string& dir);

  const VolumeInfo& info() const override { return manifest_.info; }
  int64_t brickSize() const override { return manifest_.brick_size; }
  int ghost() const override { return manifest_.ghost; }
  const BrickInfo& brick(int64_t index) const override;
  /// One pread of the brick's bytes, then an XXH3-64 check against the
  /// manifest; a mismatch throws InputError naming the brick and bricks.bin.
  /// Safe to call from several threads.
  void readBrick(int64_t index, std::vector<std::byte>& out) const override;
  void willNeed(const Box3& bricks) const override;
  /// The brick's record in macro.bin, checked by its hash (a mismatch
  /// throws CorruptDataError), from the last chunk of the file read (one
  /// pread of kCellChunkBytes serves the records after it: a plan's passes
  /// over every brick read in brick order); computed from the brick once and
  /// kept when the store has none (storesCellRanges() false). Safe to call
  /// from several threads.
  MacroRanges cellRanges(int64_t index) const override;
  bool cellRangesReady(int64_t index) const override { return cells_file_ || computed_.known(*this, index); }
  void keepCellRanges(int64_t index, const MacroRanges& r) const override {
    if (!cells_file_) computed_.keep(*this, index, r);
  }
  std::string describe() const override;
  /// The divider and the pyramid builder record each brick's range (null:
  /// all NaN).
  bool rangesRecorded() const override { return true; }
  /// Whether the store holds its bricks' cell ranges (format version 2 with
  /// this clvr's kMacroCell). The CLI notes when it does not.
  bool storesCellRanges() const { return cells_file_.has_value(); }
  /// What the manifest says (version, grid, bricks).
  const Manifest& manifest() const { return manifest_; }
  /// The store directory.
  const std::string& path() const { return dir_; }

 private:
  void openCells();

  std::string dir_;
  File data_;
  Manifest manifest_;
  std::optional<File> cells_file_;      ///< macro.bin, when stored
  std::vector<uint64_t> cell_offsets_;  ///< each brick's record in it
  ComputedCellRanges computed_;         ///< otherwise
  /// The chunk of macro.bin read last, from `chunk_offset_`: one pread a
  /// record had cost a plan of 360 bricks 0.9 ms of its 4.6 (shell + core,
  /// 256^3 in 32^3 bricks, page cache warm).
  mutable std::mutex chunk_mutex_;
  mutable std::vector<std::byte> chunk_;
  mutable uint64_t chunk_offset_ = 0;
};

/// True if `path` is a directory holding a manifest.json, i.e. looks like a
/// store; StoreSource still validates it. Lets the CLI tell stores from raw files.
bool isStore(const std::string& path);

}  // namespace clvr
