// MPI compositing benchmark (README "MPI"), three modes:
//
//   mpirun -n P mpi_bench measure STORE [--size WxH] [--frames N] [--csv FILE]
//     Renders an N-frame turntable of STORE distributed over P ranks with
//     every scheme that runs on P, and appends one CSV row per scheme: the
//     compositing time per frame (the slowest rank's rounds and gather), the
//     bytes each rank sent, its messages, and the time the cost model below
//     predicts for the same schedules. With P >= 2 it first measures the
//     model's terms: per message (alpha) and per byte (beta) by ping-pong
//     between ranks 0 and 1, per merged pixel (gamma) by timing the merge.
//   mpi_bench model --alpha A --beta B --gamma G [--size WxH] [--csv FILE]
//     The model for P = 64 ... 4096 (no MPI needed): a cube of 64^3-voxel
//     bricks cut into P regions by the rank partition, seen from the default
//     orbit; each scheme's schedule (the same code the ranks run) gives every
//     rank's messages, bytes sent and pixels merged, and
//       T = sum over rounds of the busiest rank's
//           messages * alpha + max(bytes sent, received) * beta + pixels merged * gamma
//     with rank 0's gather of the final image as the last round (rounds_s
//     leaves it out).
//   --quick (either mode): small sizes, for the ctest.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clvr/clvr.h"
#include "mpi/composite_schedule.h"
#include "mpi/mpi_exchange.h"
#include "mpi/mpi_render.h"
#include "mpi/mpi_session.h"
#include "mpi/rank_partition.h"
#include "mpi/tile_merge.h"
#include "render/opencl/footprint.h"
#include "util/error.h"
#include "util/image_size.h"
#include "tool_args.h"

namespace {

using namespace clvr;
using json = nlohmann::json;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Costs {
  double alpha = 0, beta = 0, gamma = 0;
};

// Half the round trip of `bytes` between ranks 0 and 1, best of `reps`.
double pingPong(int rank, size_t bytes, int reps) {
  std::vector<char> buf(std::max<size_t>(bytes, 1));
  double best = 1e30;
  for (int i = 0; i < reps; ++i) {
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = now();
    if (rank == 0) {
      MPI_Send(buf.data(), int(bytes), MPI_CHAR, 1, 0, MPI_COMM_WORLD);
      MPI_Recv(buf.data(), int(bytes), MPI_CHAR, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    } else if (rank == 1) {
      MPI_Recv(buf.data(), int(bytes), MPI_CHAR, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      MPI_Send(buf.data(), int(bytes), MPI_CHAR, 0, 0, MPI_COMM_WORLD);
    }
    best = std::min(best, (now() - t0) / 2);
  }
  return best;
}

Costs measureCosts(int rank, bool quick) {
  Costs c;
  const size_t big = quick ? (1u << 20) : (8u << 20);
  const double small = pingPong(rank, 16, quick ? 20 : 200);
  const double large = pingPong(rank, big, quick ? 3 : 10);
  c.alpha = small;
  c.beta = std::max(0.0, (large - small) / double(big));
  // gamma: 'over' of one tile behind another, per pixel.
  const PixelRect r{0, 0, 1024, quick ? 128 : 1024};
  Tile acc = blankTile(r, MergeRule::Over);
  std::vector<float> part(size_t(r.pixels()) * 4, 0.25f);
  double best = 1e30;
  for (int i = 0; i < 5; ++i) {
    const double t0 = now();
    mergeBehind(MergeRule::Over, acc, r, part.data());
    best = std::min(best, now() - t0);
  }
  c.gamma = best / double(r.pixels());
  double v[3] = {c.alpha, c.beta, c.gamma};
  MPI_Bcast(v, 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return {v[0], v[1], v[2]};
}

// traffic[r][i]: rank r's messages, pixels sent and received in round i (the
// gather last). Rounds wait on each other, so a round takes as long as its
// busiest rank: T = sum over rounds of max over ranks of
//   messages * alpha + max(bytes sent, bytes received) * beta + pixels received * gamma.
using Traffic = std::vector<std::vector<RoundTraffic>>;
double predict(const Costs& c, const Traffic& traffic) {
  double t = 0;
  const size_t rounds = traffic.empty() ? 0 : traffic.front().size();
  for (size_t i = 0; i < rounds; ++i) {
    double slowest = 0;
    for (const auto& rank : traffic) {
      const RoundTraffic& x = rank[i];
      slowest = std::max(slowest, double(x.messages) * c.alpha +
                                      double(std::max(x.pixels_sent, x.pixels_received)) * 16.0 * c.beta +
                                      double(x.pixels_received) * c.gamma);
    }
    t += slowest;
  }
  return t;
}

std::vector<std::string> schemesFor(int p) {
  std::vector<std::string> s;
  if ((p & (p - 1)) == 0) s.push_back("binary-swap");
  s.push_back("radix-k");
  s.push_back("direct-send");
  return s;
}

void appendCsv(const std::string& path, const std::string& header, const std::string& row) {
  std::ifstream probe(path);
  const bool fresh = !probe.good() || probe.peek() == std::ifstream::traits_type::eof();
  std::ofstream out(path, std::ios::app);
  if (fresh) out << header << "\n";
  out << row << "\n";
}

int measure(const std::string& store, const std::string& size, int frames, const std::string& csv, bool quick) {
  const int rank = worldRank(), p = worldSize();
  Costs c;
  if (p >= 2) c = measureCosts(rank, quick);
  const Volume volume = Volume::open(store);
  if (rank == 0 && p >= 2)
    std::printf("P=%d costs: alpha %.3g s/message, beta %.3g s/byte (%.2f GB/s), gamma %.3g s/pixel\n", p, c.alpha,
                c.beta, c.beta > 0 ? 1e-9 / c.beta : 0.0, c.gamma);
  for (const std::string& scheme : schemesFor(p)) {
    Stats st;
    renderDistributed(volume, Options{{"size", size}, {"tf", "fire"}, {"frames", std::to_string(frames)},
                                      {"composite", scheme}},
                      &st);
    if (rank != 0) continue;
    const json j = json::parse(st.json);
    double composite = 0, predicted = 0, max_sent = 0, mean_sent = 0, max_msgs = 0, total = 0;
    for (const json& f : j["frames"]) {
      composite += f["mpi"]["composite_s"].get<double>();
      std::vector<int64_t> m, s;
      Traffic traffic;
      for (const json& r : f["ranks"]) {
        m.push_back(r["messages_sent"].get<int64_t>());
        s.push_back(r["pixels_sent"].get<int64_t>());
        traffic.emplace_back();
        for (const json& x : r["rounds"])
          traffic.back().push_back({x[0].get<int>(), x[1].get<int64_t>(), x[2].get<int64_t>()});
      }
      predicted += predict(c, traffic);
      max_sent += 16.0 * double(*std::max_element(s.begin(), s.end()));
      double sum = 0;
      for (const int64_t v : s) sum += double(v);
      mean_sent += 16.0 * sum / p;
      total += 16.0 * sum;
      max_msgs += double(*std::max_element(m.begin(), m.end()));
    }
    const double n = double(j["frames"].size());
    char row[512];
    std::snprintf(row, sizeof row, "%d,%s,%s,%.6g,%.6g,%.0f,%.0f,%.1f,%.0f", p, scheme.c_str(), size.c_str(),
                  composite / n, predicted / n, max_sent / n, mean_sent / n, max_msgs / n, total / n);
    std::printf("measured %s\n", row);
    appendCsv(csv, "ranks,scheme,size,composite_s,predicted_s,max_rank_bytes_sent,mean_rank_bytes_sent,max_rank_messages,bytes_exchanged", row);
  }
  return 0;
}

int model(const Costs& c, int w, int h, const std::string& csv, bool quick) {
  const std::vector<int> counts = quick ? std::vector<int>{64, 96} : std::vector<int>{64, 96, 256, 384, 1024, 1536, 4096};
  std::ofstream out(csv);
  out << "ranks,scheme,size,rounds,max_rank_messages,max_rank_bytes_sent,bytes_exchanged,rounds_s,predicted_s\n";
  for (const int p : counts) {
    int g = 1;
    while (g * g * g < 2 * p) ++g;  // at least two bricks per rank
    const int64_t brick = 64;
    const Index3 grid{g, g, g};
    const RankPartition part = cutRanks(grid, brick, std::vector<double>(size_t(g) * g * g, 1.0),
                                        std::vector<double>(size_t(p), 1.0));
    VolumeInfo v;
    v.dims = {g * brick, g * brick, g * brick};
    const ResolvedCamera cam = resolveCamera(CameraSpec{}, v, w, h);
    std::vector<PixelRect> fp(static_cast<size_t>(p));
    for (int r = 0; r < p; ++r) {
      const Box3& b = part.region(r);
      if (b.empty()) continue;
      glm::dvec3 lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[a] = double(b.lo[a] * brick);
        hi[a] = double(std::min(b.hi[a] * brick, v.dims[a] - 1));
      }
      const Footprint f = blockFootprint(cam, lo, hi);
      fp[size_t(r)] = {f.x0, f.y0, f.w, f.h};
    }
    const std::vector<int> order = rankOrder(part, cam, v);
    for (const std::string& name : schemesFor(p)) {
      const CompositeScheme s = parseCompositeScheme(name);
      const std::vector<int> factors = schemeFactors(s, p);
      const CompositeSchedule sch = planComposite(w, h, order, fp, factors);
      Traffic traffic(static_cast<size_t>(p), std::vector<RoundTraffic>(sch.rounds.size() + 1));
      for (size_t i = 0; i < sch.rounds.size(); ++i)
        for (int r = 0; r < p; ++r) {
          RoundTraffic& x = traffic[size_t(r)][i];
          for (const PixelTransfer& t : sch.rounds[i].sends[size_t(r)]) x.messages++, x.pixels_sent += t.rect.pixels();
          for (const PixelTransfer& t : sch.rounds[i].parts[size_t(r)])
            if (t.peer != r) x.pixels_received += t.rect.pixels();
        }
      for (int r = 1; r < p; ++r)  // the gather, as exchangeAndMerge counts it
        if (!sch.result[size_t(r)].empty()) {
          traffic[size_t(r)].back().messages++;
          traffic[size_t(r)].back().pixels_sent += sch.result[size_t(r)].pixels();
          traffic[0].back().pixels_received += sch.result[size_t(r)].pixels();
        }
      std::vector<int64_t> m(size_t(p), 0), sent(size_t(p), 0);
      int64_t total = 0;
      for (int r = 0; r < p; ++r)
        for (const RoundTraffic& x : traffic[size_t(r)]) {
          m[size_t(r)] += x.messages;
          sent[size_t(r)] += x.pixels_sent;
          total += x.pixels_sent;
        }
      const double t = predict(c, traffic);
      Traffic rounds_only = traffic;
      for (auto& rank : rounds_only) rank.pop_back();
      const double t_rounds = predict(c, rounds_only);
      char row[512];
      std::snprintf(row, sizeof row, "%d,%s,%dx%d,%zu,%lld,%lld,%lld,%.6g,%.6g", p, name.c_str(), w, h,
                    factors.size(), (long long)*std::max_element(m.begin(), m.end()),
                    (long long)(16 * *std::max_element(sent.begin(), sent.end())), (long long)(16 * total), t_rounds,
                    t);
      std::printf("model %s\n", row);
      out << row << "\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("MPI compositing: each scheme measured under mpirun, or the cost model's schedules for 64-4096 ranks.",
               "mpi_bench");
  app.require_subcommand(1);
  bool quick = false;
  std::string store, size, csv;
  int frames = 0;
  Costs c{1e-6, 1e-10, 2e-9};
  CLI::App* measure_cmd = app.add_subcommand("measure", "under mpirun -n P: every scheme that runs on P ranks");
  measure_cmd->add_option("store", store, "the store to render")->required();
  measure_cmd->add_option("--frames", frames, "turntable frames (default 8; 2 with --quick)")->check(CLI::Range(1, 10000));
  CLI::App* model_cmd = app.add_subcommand("model", "the cost model for P = 64 ... 4096 (no MPI needed)");
  model_cmd->add_option("--alpha", c.alpha, "seconds per message (default 1e-6)")->check(CLI::Range(0.0, 1.0));
  model_cmd->add_option("--beta", c.beta, "seconds per byte (default 1e-10)")->check(CLI::Range(0.0, 1.0));
  model_cmd->add_option("--gamma", c.gamma, "seconds per merged pixel (default 2e-9)")->check(CLI::Range(0.0, 1.0));
  for (CLI::App* cmd : {measure_cmd, model_cmd}) {
    cmd->add_option("--size", size, "image WxH");
    cmd->add_option("--csv", csv, "the CSV to append to");
    cmd->add_flag("--quick", quick, "small sizes, for the ctest");
  }
  if (const auto stop = parseToolArgs(app, argc, argv)) return *stop;
  if (model_cmd->parsed()) {
    int w = 0, h = 0;
    try {
      parseImageSize(size.empty() ? (quick ? "256x256" : "2048x2048") : size, "--size", w, h);
    } catch (const InputError& e) {
      std::fprintf(stderr, "mpi_bench: %s\n", e.what());
      return 2;
    }
    return model(c, w, h, csv.empty() ? "mpi_model.csv" : csv, quick);
  }
  MpiSession session(&argc, &argv);
  if (!mpiActive()) {
    std::fprintf(stderr, "mpi_bench measure: run it under mpirun\n");
    return 2;
  }
  return measure(store, size.empty() ? (quick ? "64x64" : "512x512") : size, frames > 0 ? frames : quick ? 2 : 8,
                 csv.empty() ? "mpi_bench.csv" : csv, quick);
}
