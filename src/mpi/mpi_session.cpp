// MPI start and end for the clvr executable (mpi_session.h).
#include "mpi/mpi_session.h"

#include <cstdlib>

#include <mpi.h>

namespace clvr {

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!launchedByMpi()) return;
  int provided = 0;
  // The read-ahead threads never call MPI: only the main thread does.
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
}

MpiSession::~MpiSession() {
  if (mpiActive()) MPI_Finalize();
}

bool mpiActive() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}

int worldRank() {
  int r = 0;
  if (mpiActive()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int worldSize() {
  int n = 1;
  if (mpiActive()) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

int localRank() {
  const char* v = std::getenv("OMPI_COMM_WORLD_LOCAL_RANK");
  return v ? std::atoi(v) : 0;
}

}  // namespace clvr
