// Which device a rank opens: --device when given, else the node's GPUs
// round-robin by the rank's place on its node (OMPI_COMM_WORLD_LOCAL_RANK),
// so `mpirun -n G` on a node with G GPUs puts one rank on each.
#pragma once

#include <vector>

namespace clvr {

/// `requested` (--device, -1 if not given), else gpus[local_rank % gpus.size()];
/// -1 (the default device) when there is no GPU.
int deviceForRank(int requested, int local_rank, const std::vector<int>& gpus);

/// The indices in listDevices() of the GPUs.
std::vector<int> gpuIndices();

}  // namespace clvr
