// Page-cache residency of store bricks by mincore().
#include "cache/page_residency.h"

#include <algorithm>
#include <filesystem>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "store/store_source.h"

namespace clvr {
namespace {

/// A read-only mapping of a whole file and its per-page residency.
struct Residency {
  std::vector<unsigned char> pages;
  uint64_t page = 4096;
  bool ok = false;

  explicit Residency(const std::string& path) {
    page = uint64_t(::sysconf(_SC_PAGESIZE));
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* map = ::mmap(nullptr, size_t(st.st_size), PROT_READ, MAP_SHARED, fd, 0);
      if (map != MAP_FAILED) {
        pages.resize((uint64_t(st.st_size) + page - 1) / page);
        ok = ::mincore(map, size_t(st.st_size), pages.data()) == 0;
        ::munmap(map, size_t(st.st_size));
      }
    }
    ::close(fd);
  }

  double cached(uint64_t offset, uint64_t bytes) const {
    if (!ok || bytes == 0) return 1.0;
    const uint64_t first = offset / page, last = std::min<uint64_t>(pages.size(), (offset + bytes + page - 1) / page);
    if (first >= last) return 1.0;
    uint64_t in = 0;
    for (uint64_t p = first; p < last; ++p) in += pages[p] & 1u;
    return double(in) / double(last - first);
  }
};

}  // namespace

double cachedFraction(const std::string& path, uint64_t offset, uint64_t bytes) {
  const Residency r(path);
  return r.ok ? r.cached(offset, bytes) : -1.0;
}

std::vector<float> brickBytesOnDisk(const BrickSource& src) {
  const auto* store = dynamic_cast<const StoreSource*>(&src);
  if (!store) return {};
  const Residency r((std::filesystem::path(store->path()) / kBricksFile).string());
  if (!r.ok) return {};
  std::vector<float> out(size_t(src.brickCount()));
  for (int64_t i = 0; i < src.brickCount(); ++i) {
    const BrickInfo& b = src.brick(i);
    out[size_t(i)] = float(1.0 - r.cached(b.offset, b.bytes));
  }
  return out;
}

}  // namespace clvr
