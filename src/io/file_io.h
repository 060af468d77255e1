// POSIX file handles for the io and store stages: full-length positioned reads,
// appending writes and fsync, with errors that name the path. Reads use pread
// rather than mmap so that what a conversion reads never counts towards its
// resident memory.
#pragma once

#include <cstdint>
#include <string>

namespace clvr {

/// An open file descriptor that closes itself. Transfers loop over short
/// reads/writes and EINTR; failures throw InputError naming the path.
class File {
 public:
  /// Opens an existing file read-only; throws InputError if it cannot.
  static File openRead(const std::string& path);
  /// Creates a new file for writing; throws InputError if it exists or cannot be made.
  static File createNew(const std::string& path);

  File() = default;
  File(File&& o) noexcept;
  File& operator=(File&& o) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File();

  /// Current size of the file in bytes.
  uint64_t size() const;
  /// Reads up to `n` bytes at `offset` into `buf`; returns the bytes read,
  /// fewer than `n` only at the end of the file. Safe to call from many threads.
  uint64_t readAt(uint64_t offset, void* buf, uint64_t n) const;
  /// Hints that bytes [offset, offset + n) will be read soon, so the kernel
  /// starts reading them into the page cache now (POSIX_FADV_WILLNEED) and
  /// returns; a hint only, whose failure changes nothing.
  void willNeed(uint64_t offset, uint64_t n) const;
  /// Appends `n` bytes at the current position.
  void write(const void* buf, uint64_t n);
  /// Flushes the file's data and metadata to stable storage (fsync).
  void sync();
  /// Closes now, reporting a failed close (deferred write errors) as InputError.
  void close();

  bool isOpen() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  File(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

/// fsyncs a directory so that entries created or renamed in it are durable.
void syncDirectory(const std::string& dir);

/// The text of errno `err` ("No such file or directory").
std::string errnoText(int err);

}  // namespace clvr
