// Which bricks of a store sit in the operating system's page cache, so the
// cost model can price each brick's read at page-cache or at disk speed.
// mincore() over a read-only mapping answers without reading or faulting in
// a page.
#pragma once

#include <string>
#include <vector>

#include "store/brick_source.h"

namespace clvr {

/// For each brick of `src`, the fraction of its bytes not in the page cache
/// (0: all cached, 1: all on disk). A source that is not a store on disk
/// (memory, in-place files) gives an empty vector: everything counts as cached.
std::vector<float> brickBytesOnDisk(const BrickSource& src);

/// Fraction of the bytes [offset, offset + bytes) of `path` in the page
/// cache; -1 if the file cannot be mapped.
double cachedFraction(const std::string& path, uint64_t offset, uint64_t bytes);

}  // namespace clvr
