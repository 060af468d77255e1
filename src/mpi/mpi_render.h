// The distributed render behind `mpirun -n P clvr render ...`: every rank
// opens the same volume (a store on a shared filesystem), the ranks agree on
// one region each (rank_partition.h), each renders its region's blocks on
// its own device under its own budgets with one Renderer for all frames,
// and the partial images are composited in the BSP's visibility order
// (composite_schedule.h over mpi_exchange.h). Rank 0 gets the frames and the
// stats (with per-rank figures under "ranks"); every step that can fail ends
// in the collective check of mpi_failure.h.
#pragma once

#include <vector>

#include "clvr/clvr.h"

namespace clvr {

/// Renders the frames `settings` asks for (one, a turntable or a camera
/// path) across MPI_COMM_WORLD. On rank 0 returns the frames and fills
/// `total` (as renderSequence does, plus "mpi" and "ranks"); elsewhere
/// returns no frames. Throws RankFailure on every rank when any rank fails.
std::vector<Image> renderDistributed(const Volume& volume, const Options& settings, Stats* total);

}  // namespace clvr
