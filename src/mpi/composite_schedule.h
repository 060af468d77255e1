// The compositing schemes as pixel schedules: which rank sends which
// rectangle of its partial image to which rank in each round, computed the
// same way on every rank from what all ranks know (the ranks' screen
// footprints and their front-to-back order), so no message carries a header
// and a rank with nothing for a peer sends nothing.
//
// Every scheme is radix-k (Peterka et al. 2009) over the ranks' positions in
// visibility order, with a list of factors k_0 * k_1 * ... = P: binary swap is
// all 2s (P a power of two), direct send is the one factor P, and radix-k
// takes factors of 4 where it can (then the prime factors left; 2s pair into
// 4s). With position p = d_0 + k_0 (d_1 + k_1 (d_2 + ...)), round i's groups
// are the ranks that share every digit but d_i: each group holds partial
// images of runs of ranks that are contiguous in visibility order, adjacent,
// and ordered by d_i, so 'over' (associative) composites them front to back
// whatever the shape of the tree, and max/min/sum need no order at all. In
// round i a group's common region (the bounding rectangle of all footprints,
// cut by earlier rounds) is cut into k_i bands along its longer side; member
// j gets band j, and every member sends it the part of its own pixels that
// overlaps band j. After the last round each rank holds one band of the
// final image; rank 0 gathers them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace clvr {

/// A rectangle of pixels [x0, x0+w) x [y0, y0+h); empty when w or h is 0.
struct PixelRect {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  bool empty() const { return w <= 0 || h <= 0; }
  int64_t pixels() const { return empty() ? 0 : int64_t(w) * int64_t(h); }
  bool operator==(const PixelRect& o) const { return x0 == o.x0 && y0 == o.y0 && w == o.w && h == o.h; }
};
PixelRect intersect(const PixelRect& a, const PixelRect& b);
/// The bounding rectangle of both (either may be empty).
PixelRect bound(const PixelRect& a, const PixelRect& b);
/// Band `j` of `k` of `r`, cut along its longer side (rows when h >= w).
PixelRect band(const PixelRect& r, int j, int k);

enum class CompositeScheme { BinarySwap, RadixK, DirectSend };
/// Parses --composite: binary-swap, radix-k or direct-send; throws InputError.
CompositeScheme parseCompositeScheme(const std::string& text);
std::string compositeSchemeName(CompositeScheme s);
/// The factors of P the scheme's rounds use; throws InputError for binary
/// swap when P is not a power of two.
std::vector<int> schemeFactors(CompositeScheme s, int ranks);

/// One message of a round: to (or from) `peer`, the pixels of `rect`.
struct PixelTransfer {
  int peer = 0;
  PixelRect rect;
};

struct CompositeRound {
  /// Per rank: its messages out, and in (front to back, itself included as
  /// peer == the rank, whose pixels stay in place).
  std::vector<std::vector<PixelTransfer>> sends, parts;
  std::vector<PixelRect> valid;  ///< per rank: the pixels it holds after the round
};

struct CompositeSchedule {
  std::vector<CompositeRound> rounds;
  std::vector<PixelRect> initial;  ///< per rank: its footprint within the image
  std::vector<PixelRect> result;   ///< per rank: its pixels of the final image (rank 0 gathers them)
  std::vector<int64_t> pixels_sent, pixels_received;  ///< per rank, over all rounds (not the gather)
  int64_t pixelsSent() const;
};

/// The schedule for ranks whose partial images cover `footprint[r]` (image
/// pixels), front to back in `order` (order[0] is the nearest rank).
CompositeSchedule planComposite(int width, int height, const std::vector<int>& order,
                                const std::vector<PixelRect>& footprint, const std::vector<int>& factors);

}  // namespace clvr
