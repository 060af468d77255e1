// POSIX file handles with full-length transfers and path-naming errors.
#include "io/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "util/error.h"

namespace clvr {

std::string errnoText(int err) { return std::strerror(err); }

File File::openRead(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw InputError(fmt(path, ": cannot open for reading: ", errnoText(err)));
  }
  return File(fd, path);
}

File File::createNew(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw InputError(fmt(path, ": cannot create: ", errnoText(err)));
  }
  return File(fd, path);
}

File::File(File&& o) noexcept : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)) {}

File& File::operator=(File&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    path_ = std::move(o.path_);
  }
  return *this;
}

File::~File() {
  if (fd_ >= 0) ::close(fd_);
}

uint64_t File::size() const {
  CLVR_CHECK(fd_ >= 0, path_);
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    throw InputError(fmt(path_, ": cannot stat: ", errnoText(err)));
  }
  return uint64_t(st.st_size);
}

void File::willNeed(uint64_t offset, uint64_t n) const {
  if (fd_ >= 0 && n > 0) (void)::posix_fadvise(fd_, off_t(offset), off_t(n), POSIX_FADV_WILLNEED);
}

uint64_t File::readAt(uint64_t offset, void* buf, uint64_t n) const {
  CLVR_CHECK(fd_ >= 0, path_);
  auto* p = static_cast<char*>(buf);
  uint64_t done = 0;
  while (done < n) {
    // Linux transfers at most ~2 GiB per call, so large reads take several.
    const uint64_t chunk = std::min<uint64_t>(n - done, uint64_t(1) << 30);
    const ssize_t r = ::pread(fd_, p + done, size_t(chunk), off_t(offset + done));
    if (r < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      throw InputError(fmt(path_, ": read of ", chunk, " bytes at offset ", offset + done,
                           " failed: ", errnoText(err)));
    }
    if (r == 0) break;  // end of file
    done += uint64_t(r);
  }
  return done;
}

void File::write(const void* buf, uint64_t n) {
  CLVR_CHECK(fd_ >= 0, path_);
  const auto* p = static_cast<const char*>(buf);
  uint64_t done = 0;
  while (done < n) {
    const uint64_t chunk = std::min<uint64_t>(n - done, uint64_t(1) << 30);
    const ssize_t w = ::write(fd_, p + done, size_t(chunk));
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      throw InputError(fmt(path_, ": write of ", chunk, " bytes failed: ", errnoText(err)));
    }
    done += uint64_t(w);
  }
}

void File::sync() {
  CLVR_CHECK(fd_ >= 0, path_);
  if (::fsync(fd_) != 0) {
    const int err = errno;
    throw InputError(fmt(path_, ": fsync failed: ", errnoText(err)));
  }
}

void File::close() {
  if (fd_ < 0) return;
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) {
    const int err = errno;
    throw InputError(fmt(path_, ": close failed: ", errnoText(err)));
  }
}

void syncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw InputError(fmt(dir, ": cannot open directory to fsync it: ", errnoText(err)));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw InputError(fmt(dir, ": fsync of the directory failed: ", errnoText(err)));
}

}  // namespace clvr
