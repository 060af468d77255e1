// A rank's device (rank_device.h).
#include "mpi/rank_device.h"

#include <string>

#include "cl/device_context.h"

namespace clvr {

int deviceForRank(int requested, int local_rank, const std::vector<int>& gpus) {
  if (requested >= 0) return requested;
  if (gpus.empty()) return -1;
  return gpus[size_t(local_rank) % gpus.size()];
}

std::vector<int> gpuIndices() {
  std::vector<int> gpus;
  const std::vector<std::string> list = listDevices();
  for (size_t i = 0; i < list.size(); ++i)
    if (list[i].find(", GPU,") != std::string::npos) gpus.push_back(int(i));
  return gpus;
}

}  // namespace clvr
