// The MPI session of one clvr process: MPI_Init when the process was started
// by mpirun (Open MPI's environment says so; a plain `clvr` never pays for
// MPI), the world's rank and size, and the rank on this node that picks the
// device.
#pragma once

#include <string>

namespace clvr {

/// True when this process was launched by mpirun / an MPI launcher.
bool launchedByMpi();

/// Initializes MPI on construction when launchedByMpi(), finalizes on destruction.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

/// True between MpiSession's MPI_Init and MPI_Finalize.
bool mpiActive();
int worldRank();
int worldSize();
/// The rank among this node's ranks (OMPI_COMM_WORLD_LOCAL_RANK; 0 if unset).
int localRank();

}  // namespace clvr
