// Setting an environment variable for the length of a test (the store cache
// tests point CLVR_CACHE_DIR at a temporary folder), restoring it after.
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace clvr::test {

/// Sets (or, with nullptr, unsets) `name` until destroyed.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value, 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_.c_str(), old_->c_str(), 1);
    else ::unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

}  // namespace clvr::test
