// `clvr verify`: checks a store end to end without rendering it -- every
// level's manifest (readManifest's full validation) and every brick's bytes
// against its XXH3-64 hash, reading bricks.bin sequentially in large chunks
// so that the check runs at disk speed -- and the stored value histogram, if
// any, against its hash and level 0's sample count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace clvr {

/// One brick that failed its check.
struct BadBrick {
  int level = 0;
  int64_t index = 0;
  std::string reason;  ///< "XXH3-64 <got>, manifest says <want>" or "file ends inside it"
};

/// What verifyStore found.
struct VerifyReport {
  int levels = 0;                 ///< levels checked (level 0 and each lod<l>)
  int64_t bricks = 0;             ///< bricks checked over all levels
  uint64_t bytes = 0;             ///< brick bytes read and hashed
  std::vector<BadBrick> bad;      ///< every brick that failed
  std::vector<std::string> problems;  ///< store-level problems (manifest, sizes, histogram)
  bool histogram = false;         ///< level 0 has a histogram.json, and it was checked
  double seconds = 0.0;
  bool ok() const { return bad.empty() && problems.empty(); }
};

/// Verifies the store at `dir` and its pyramid levels. Never throws for a
/// damaged store: each problem is recorded in the report (a store that is not
/// a store at all, e.g. a missing directory, still throws InputError).
/// `on_bad` (optional) is called as each bad brick is found.
VerifyReport verifyStore(const std::string& dir, const std::function<void(const BadBrick&)>& on_bad = {});

}  // namespace clvr
