// The seam between the public API and the MPI stage (src/mpi): a program
// started by mpirun that links clvr_mpi (the clvr executable) installs the
// distributed render here, and from then on clvr::renderSequence renders
// across the ranks (rank 0 gets the frames; the others get none). The API
// itself never links MPI, so libclvr.so and the Python module stay
// single-process.
#pragma once

#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "clvr/clvr.h"

namespace clvr {

/// Renders the frames of `settings` across the ranks; fills `total` on rank 0.
using DistributedRender = std::function<std::vector<Image>(const Volume&, const Options&, Stats*)>;

/// Installs (or, with an empty function, removes) the distributed render.
void setDistributedRender(DistributedRender render);

/// The Stats of one --stats object (a distributed render's, or one of its frames).
Stats statsFromJson(const nlohmann::json& j);

}  // namespace clvr
