// Reading bricks from a store directory.
#include "store/store_source.h"

#include <algorithm>
#include <filesystem>

#include <xxhash.h>

#include "util/error.h"

namespace clvr {

namespace fs = std::filesystem;

bool isStore(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::is_regular_file(fs::path(path) / kManifestFile, ec);
}

StoreSource::StoreSource(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  if (!fs::is_directory(dir_, ec))
    throw InputError(fmt(dir_, ": not a clvr store (expected a directory holding ", kManifestFile, " and ",
                         kBricksFile, ")"));
  const std::string manifest_path = (fs::path(dir_) / kManifestFile).string();
  const std::string data_path = (fs::path(dir_) / kBricksFile).string();
  if (!fs::exists(manifest_path, ec))
    throw InputError(fmt(dir_, ": not a clvr store (no ", kManifestFile, " in it)"));
  data_ = File::openRead(data_path);
  manifest_ = readManifest(manifest_path, data_path, data_.size());
  if (manifest_.version >= 2 && manifest_.macro_cell == kMacroCell) openCells();
}

void StoreSource::openCells() {
  const std::string path = (fs::path(dir_) / kMacroFile).string();
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(fmt(dir_, ": incomplete clvr store (no ", kMacroFile, " in it; manifest.json says version ",
                         manifest_.version, ")"));
  File f = File::openRead(path);
  uint64_t offset = 0;
  cell_offsets_.reserve(manifest_.bricks.size());
  for (const BrickInfo& b : manifest_.bricks) {
    cell_offsets_.push_back(offset);
    offset += cellRecordBytes(b.core);
  }
  if (f.size() != offset)
    throw InputError(fmt(path, ": file is ", f.size(), " bytes (expected ", offset, " for ", manifest_.bricks.size(),
                         " bricks; truncated store?)"));
  cells_file_ = std::move(f);
}

MacroRanges StoreSource::cellRanges(int64_t index) const {
  if (!cells_file_) return computed_.get(*this, index);
  const BrickInfo& b = brick(index);
  const uint64_t n = cellRecordBytes(b.core), offset = cell_offsets_[size_t(index)];
  std::lock_guard<std::mutex> lock(chunk_mutex_);
  if (offset < chunk_offset_ || offset + n > chunk_offset_ + chunk_.size()) {
    chunk_.clear();  // nothing kept if the read throws
    std::vector<std::byte> read(std::max(n, kCellChunkBytes));
    read.resize(cells_file_->readAt(offset, read.data(), read.size()));
    if (read.size() < n)
      throw InputError(fmt(cells_file_->path(), ": file ended inside the record of brick ", index,
                           " (truncated after the store was opened?)"));
    chunk_ = std::move(read);
    chunk_offset_ = offset;
  }
  return decodeCellRecord(chunk_.data() + (offset - chunk_offset_), b.core,
                          [&] { return fmt(cells_file_->path(), ": brick ", index, "'s cell ranges"); });
}

std::string StoreSource::describe() const { return fmt("store '", dir_, "'"); }

const BrickInfo& StoreSource::brick(int64_t index) const {
  CLVR_CHECK(index >= 0 && index < int64_t(manifest_.bricks.size()), index);
  return manifest_.bricks[size_t(index)];
}

void StoreSource::willNeed(const Box3& bricks) const {
  // Runs of bricks that follow one another in bricks.bin, one hint each;
  // constant bricks are never read (cache/block_assembly.h).
  uint64_t start = 0, end = 0;
  for (int64_t z = bricks.lo[2]; z < bricks.hi[2]; ++z)
    for (int64_t y = bricks.lo[1]; y < bricks.hi[1]; ++y)
      for (int64_t x = bricks.lo[0]; x < bricks.hi[0]; ++x) {
        const BrickInfo& b = brick(brickIndex({x, y, z}));
        if (isConstantBrick(b, info().dtype)) continue;
        if (b.offset != end) {
          data_.willNeed(start, end - start);
          start = b.offset;
        }
        end = b.offset + b.bytes;
      }
  data_.willNeed(start, end - start);
}

void StoreSource::readBrick(int64_t index, std::vector<std::byte>& out) const {
  const BrickInfo& b = brick(index);
  out.resize(b.bytes);
  const uint64_t got = data_.readAt(b.offset, out.data(), b.bytes);
  if (got != b.bytes)
    throw InputError(fmt(data_.path(), ": file ended at byte ", b.offset + got, " inside brick ", index,
                         " (truncated after the store was opened?)"));
  const uint64_t hash = XXH3_64bits(out.data(), size_t(b.bytes));
  if (hash != b.hash)
    throw CorruptDataError(fmt(data_.path(), ": brick ", index, " is corrupt (XXH3-64 ", hashHex(hash),
                         ", manifest says ", hashHex(b.hash), "); reconvert the volume"));
}

}  // namespace clvr
