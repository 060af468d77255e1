// Checks the cost model's rule for how a device deals a cast's work-groups
// to its threads (partition/cost_model.h: CastSchedule, scheduledSpread)
// against the device: a kernel whose work-group g spins for work[g]
// iterations, launched in groups of 2 x 2 work-items as the CPU ray caster
// is, over patterns of work that the rule spreads differently (even; in the
// first run of groups; in the second half; heavy in front of light; beyond
// 256 T^2 groups, where the runs grow). For each it prints the measured
// spread (the pattern's kernel time over the even pattern's, scaled by
// their work) beside the rule's for the device's compute units.
//
//   schedule_probe [--device N] [--repeats N] [--iterations N]
//
// The best of --repeats launches counts. On PoCL's CPU device (2 cores,
// 2026-12-24) the measured spreads were within 3% of the rule's.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "cl/device_context.h"
#include "partition/cost_model.h"
#include "util/error.h"
#include "tool_args.h"

using namespace clvr;

namespace {

const char* kSpin = R"CLC(
__kernel void spin(__global const int* work, __global float* out) {
  const size_t g = get_group_id(1) * get_num_groups(0) + get_group_id(0);
  float x = (float)get_global_id(0) * 0.001f;
  for (int i = 0; i < work[g]; ++i) x = x * 0.9999f + 0.5f;
  out[get_global_id(1) * get_global_size(0) + get_global_id(0)] = x;
}
)CLC";

struct Pattern {
  std::string name;
  std::vector<double> work;  // iterations per group
};

std::vector<Pattern> patterns(size_t groups, int iterations) {
  const double u = double(iterations);
  std::vector<Pattern> out;
  const auto make = [&](const std::string& name, auto f) {
    Pattern p{name, std::vector<double>(groups)};
    for (size_t g = 0; g < groups; ++g) p.work[g] = f(g);
    out.push_back(p);
  };
  make("even", [&](size_t) { return u; });
  make("first half", [&](size_t g) { return g < groups / 2 ? 2 * u : 0.0; });
  make("second half", [&](size_t g) { return g >= groups / 2 ? 2 * u : 0.0; });
  make("first quarter", [&](size_t g) { return g < groups / 4 ? 4 * u : 0.0; });
  make("heavy front", [&](size_t g) { return g < groups / 2 ? 1.8 * u : 0.2 * u; });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The cost model's rule for dealing work-groups to a device's threads, against the device."};
  int device = -1, repeats = 5, iterations = 20000;
  app.add_option("--device", device, "OpenCL device index (clvr devices)");
  app.add_option("--repeats", repeats, "launches per pattern; the best counts")->check(CLI::Range(1, 100));
  app.add_option("--iterations", iterations, "spin iterations of an even group")->check(CLI::Range(1, 10000000));
  if (const auto exit = parseToolArgs(app, argc, argv)) return *exit;
  try {
    DeviceContext dev(device);
    const int threads = int(dev.limits().compute_units);
    cl::Program program(dev.context(), std::string(kSpin));
    program.build({dev.device()});
    cl::Kernel kernel(program, "spin");
    std::printf("device: %s, %d compute units\n", dev.limits().name.c_str(), threads);
    std::printf("%8s  %-14s %10s %10s %10s\n", "groups", "pattern", "time ms", "measured", "rule");
    for (const size_t edge : {size_t(12), size_t(48)}) {  // 144 groups, and 2304 beyond 256 T^2 for T = 2
      const size_t groups = edge * edge;
      double even_s = 0.0, even_work = 0.0;
      for (const Pattern& p : patterns(groups, edge > 12 ? iterations / 16 : iterations)) {
        std::vector<cl_int> work(p.work.begin(), p.work.end());
        cl::Buffer w(dev.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, work.size() * sizeof(cl_int), work.data());
        cl::Buffer out(dev.context(), CL_MEM_WRITE_ONLY, groups * 4 * sizeof(float));
        kernel.setArg(0, w);
        kernel.setArg(1, out);
        double best = 1e300;
        for (int r = 0; r < repeats; ++r) {
          cl::Event done;
          dev.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(2 * edge, 2 * edge), cl::NDRange(2, 2),
                                           nullptr, &done);
          done.wait();
          best = std::min(best, 1e-9 * double(done.getProfilingInfo<CL_PROFILING_COMMAND_END>() -
                                              done.getProfilingInfo<CL_PROFILING_COMMAND_START>()));
        }
        double total = 0.0;
        for (const double x : p.work) total += x;
        if (p.name == "even") even_s = best, even_work = total;
        const double measured = best / (even_s * total / even_work);
        std::printf("%8zu  %-14s %10.2f %10.2f %10.2f\n", groups, p.name.c_str(), best * 1e3, measured,
                    scheduledSpread(p.work, threads));
      }
    }
    return 0;
  } catch (const cl::Error& e) {
    std::fprintf(stderr, "schedule_probe: OpenCL error %d in %s\n", e.err(), e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "schedule_probe: %s\n", e.what());
  }
  return 1;
}
