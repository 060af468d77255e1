// Shared by the libFuzzer targets: a per-process scratch file for parsers
// that read a path, and the rule that only clvr::InputError is an expected
// outcome (anything else escaping a target is a crash libFuzzer reports).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace clvr::fuzz {

/// Writes `size` bytes to a file unique to this process with extension
/// `ext` and returns its path.
inline std::string writeScratch(const uint8_t* data, size_t size, const std::string& ext) {
  const std::string path = "/tmp/clvr-fuzz-" + std::to_string(::getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

/// Inputs declaring more samples than this are only parsed, not read, so a
/// fuzzer spends its time in the parsers rather than in huge reads.
constexpr int64_t kMaxReadVoxels = 1 << 16;

}  // namespace clvr::fuzz
