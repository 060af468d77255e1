// A fresh temporary directory for one test, removed with everything in it
// when the test ends.
#pragma once

#include <string>

namespace clvr::test {

/// Creates a unique directory under the system temp folder; the destructor
/// removes it recursively.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The directory.
  const std::string& path() const { return path_; }
  /// `name` inside the directory.
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Writes `text` to `path`, replacing it.
void writeTextFile(const std::string& path, const std::string& text);
/// Names in directory `dir`, sorted (to check nothing was left behind).
std::string listDir(const std::string& dir);

}  // namespace clvr::test
