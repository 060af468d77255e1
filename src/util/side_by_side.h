// Times of candidates measured side by side in rounds (every candidate once
// per round, in a shuffled order), as the benchmarks compare partitions.
#pragma once

#include <vector>

namespace clvr {

/// The median of `v` (the mean of the middle two for an even count; 0 for none).
double median(std::vector<double> v);

/// Per candidate k, of times[k][r] (seconds, > 0) over the rounds r that
/// every candidate has: the median over the rounds of its time over that
/// round's geometric mean of all candidates, times the median round's
/// geometric mean. Load that slows a whole round scales every candidate of
/// it alike and cancels; a per-candidate median of raw times does not,
/// where the machine's speed changes between rounds (these shared machines
/// ran the same kernels 1.6x apart in consecutive rounds, and two identical
/// partitions' medians then differed by 47%). Empty where no round is
/// complete.
std::vector<double> pairedMedians(const std::vector<std::vector<double>>& times);

}  // namespace clvr
