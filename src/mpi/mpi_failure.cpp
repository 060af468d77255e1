// The collective failure check (mpi_failure.h).
#include "mpi/mpi_failure.h"

#include <chrono>
#include <exception>
#include <thread>
#include <vector>

#include <mpi.h>

#include "cl/cl_error.h"
#include "util/error.h"

namespace clvr {
namespace {

// Waits for `req`: spinning for the first millisecond (ranks that finish
// together go on together), then with short sleeps, so that a rank done
// early does not spin on a core that a rank still rendering on the same node
// needs (a sleep delays it by at most ~100 us).
void waitPolitely(MPI_Request& req) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int done = 0;;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) return;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(1))
      std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

}  // namespace

std::string currentErrorText() {
  try {
    throw;
  } catch (const RankFailure& e) {
    return e.what();
  } catch (const cl::Error& e) {
    return describeClError(e);
  } catch (const std::exception& e) {
    std::string m = e.what();
    while (!m.empty() && m.back() == '\n') m.pop_back();
    return m.empty() ? "unknown error" : m;
  } catch (...) {
    return "unknown error";
  }
}

void agree(const std::string& error) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // The lowest failing rank, or INT_MAX when none failed.
  int mine = error.empty() ? INT32_MAX : rank, first = INT32_MAX;
  MPI_Request req;
  MPI_Iallreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &req);
  waitPolitely(req);
  if (first == INT32_MAX) return;
  int len = rank == first ? int(error.size()) : 0;
  MPI_Bcast(&len, 1, MPI_INT, first, MPI_COMM_WORLD);
  std::vector<char> text(size_t(len) + 1, '\0');
  if (rank == first) std::copy(error.begin(), error.end(), text.begin());
  MPI_Bcast(text.data(), len, MPI_CHAR, first, MPI_COMM_WORLD);
  throw RankFailure(fmt("rank ", first, ": ", std::string(text.data(), size_t(len))), rank == 0);
}

void collectively(const std::function<void()>& work) {
  std::string error;
  try {
    work();
  } catch (...) {
    error = currentErrorText();
  }
  agree(error);
}

}  // namespace clvr
