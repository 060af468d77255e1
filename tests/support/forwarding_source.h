// A BrickSource that forwards every call to another: tests derive from it
// and override the calls they count, slow down or break.
#pragma once

#include <string>
#include <vector>

#include "store/brick_source.h"

namespace clvr::test {

class ForwardingSource : public BrickSource {
 public:
  explicit ForwardingSource(const BrickSource& inner) : inner_(inner) {}
  const VolumeInfo& info() const override { return inner_.info(); }
  int64_t brickSize() const override { return inner_.brickSize(); }
  int ghost() const override { return inner_.ghost(); }
  const BrickInfo& brick(int64_t i) const override { return inner_.brick(i); }
  void readBrick(int64_t i, std::vector<std::byte>& out) const override { inner_.readBrick(i, out); }
  MacroRanges cellRanges(int64_t i) const override { return inner_.cellRanges(i); }
  bool cellRangesReady(int64_t i) const override { return inner_.cellRangesReady(i); }
  void keepCellRanges(int64_t i, const MacroRanges& r) const override { inner_.keepCellRanges(i, r); }
  std::string describe() const override { return inner_.describe(); }

 protected:
  const BrickSource& inner_;
};

}  // namespace clvr::test
