// Gathering and combining the ranks' stats (mpi_stats.h).
#include "mpi/mpi_stats.h"

#include <algorithm>

#include <mpi.h>

#include "util/error.h"

namespace clvr {
namespace {

using json = nlohmann::json;

double num(const json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0; }

// Adds the numbers of `add` into `acc` key by key (objects recursively).
void addNumbers(json& acc, const json& add) {
  for (auto it = add.begin(); it != add.end(); ++it) {
    if (it->is_number()) {
      const bool has = acc.contains(it.key()) && acc[it.key()].is_number();
      // Counts stay integers; times add as doubles.
      if (it->is_number_integer() && (!has || acc[it.key()].is_number_integer()))
        acc[it.key()] = (has ? acc[it.key()].get<int64_t>() : 0) + it->get<int64_t>();
      else
        acc[it.key()] = (has ? acc[it.key()].get<double>() : 0.0) + it->get<double>();
    } else if (it->is_object()) {
      if (!acc.contains(it.key()) || !acc[it.key()].is_object()) acc[it.key()] = json::object();
      addNumbers(acc[it.key()], *it);
    }
  }
}

double maxOf(const std::vector<json>& items, const char* key) {
  double m = 0.0;
  for (const json& j : items) m = std::max(m, num(j, key));
  return m;
}

json imbalance(const json& ranks) {
  double mx = 0.0, sum = 0.0;
  for (const json& r : ranks) {
    const double t = r["time_s"]["render"].get<double>();
    mx = std::max(mx, t);
    sum += t;
  }
  const double mean = sum / double(std::max<size_t>(ranks.size(), 1));
  return mean > 0.0 ? mx / mean : 1.0;
}

}  // namespace

json rankFrameJson(int rank, const std::string& device, const Box3& region, const RenderStats& st, double render_s,
                   const ExchangeStats& ex, double frame_s) {
  json s = st.toJson();
  s["blocks"].erase("times");  // per block: too much to gather every frame
  json rounds = json::array();  // [messages, pixels sent, pixels received] per round, the gather last
  for (const RoundTraffic& t : ex.rounds) rounds.push_back({t.messages, t.pixels_sent, t.pixels_received});
  return {{"rounds", rounds},
          {"rank", rank},
          {"device", device},
          {"region", {{"lo", region.lo}, {"hi", region.hi}}},
          {"stats", s},
          {"time_s", {{"render", render_s}, {"composite", ex.seconds}, {"frame", frame_s}}},
          {"pixels_sent", ex.pixels_sent},
          {"pixels_received", ex.pixels_received},
          {"messages_sent", ex.messages_sent}};
}

json combineRanks(const std::vector<json>& ranks, const std::string& scheme) {
  CLVR_CHECK(!ranks.empty());
  json out = ranks.front()["stats"];
  // Start from rank 0's object; sum the additive figures of the others.
  for (size_t i = 1; i < ranks.size(); ++i) {
    const json& s = ranks[i]["stats"];
    json add = json::object();
    add["time_s"] = s["time_s"];
    for (const char* k : {"bytes_read", "bricks_filled", "bytes_uploaded", "bytes_contributing", "samples"}) add[k] = s[k];
    add["blocks"] = {{"total", s["blocks"]["total"]},     {"rendered", s["blocks"]["rendered"]},
                     {"contributing", s["blocks"]["contributing"]}, {"culled", s["blocks"]["culled"]},
                     {"lod", s["blocks"]["lod"]},         {"sizes", s["blocks"]["sizes"]}};
    add["cost"] = {{"predicted_s", s["cost"]["predicted_s"]},
                   {"frame_predicted_s", s["cost"]["frame_predicted_s"]},
                   {"measured_s", s["cost"]["measured_s"]}};
    addNumbers(out, add);
    for (const char* k : {"device_mem_peak", "device_mem_limit", "host_mem_peak", "slots"})
      out[k] = std::max(num(out, k), num(s, k));
    // A warning every rank gives (a --lod past the store's levels) once.
    for (const json& w : s["warnings"])
      if (std::find(out["warnings"].begin(), out["warnings"].end(), w) == out["warnings"].end())
        out["warnings"].push_back(w);
  }
  std::vector<json> times;
  json per_rank = json::array();
  int64_t exchanged = 0;
  for (const json& r : ranks) {
    times.push_back(r["time_s"]);
    exchanged += r["pixels_sent"].get<int64_t>();
    const json& s = r["stats"];
    per_rank.push_back({{"rank", r["rank"]},
                        {"device", r["device"]},
                        {"region", r["region"]},
                        {"time_s", r["time_s"]},
                        {"bytes_read", s["bytes_read"]},
                        {"blocks", {{"total", s["blocks"]["total"]}, {"rendered", s["blocks"]["rendered"]}}},
                        {"samples", s["samples"]},
                        {"pixels_sent", r["pixels_sent"]},
                        {"pixels_received", r["pixels_received"]},
                        {"messages_sent", r["messages_sent"]},
                        {"rounds", r["rounds"]},
                        {"device_mem_peak", s["device_mem_peak"]},
                        {"host_mem_peak", s["host_mem_peak"]}});
  }
  // The frame took as long as its slowest rank (render, wait, composite).
  out["time_s"]["total"] = maxOf(times, "frame");
  out["mpi"] = {{"ranks", ranks.size()},
                {"scheme", scheme},
                {"load_imbalance", imbalance(per_rank)},
                {"composite_s", maxOf(times, "composite")},
                {"pixels_exchanged", exchanged}};
  out["ranks"] = per_rank;
  return out;
}

json combineFrames(const std::vector<json>& frames) {
  CLVR_CHECK(!frames.empty());
  json out = frames.front();
  for (size_t f = 1; f < frames.size(); ++f) {
    const json& j = frames[f];
    json add = json::object();
    add["time_s"] = j["time_s"];
    for (const char* k : {"bytes_read", "bricks_filled", "bytes_uploaded", "bytes_contributing", "samples"}) add[k] = j[k];
    add["blocks"] = {{"rendered", j["blocks"]["rendered"]}, {"contributing", j["blocks"]["contributing"]},
                     {"culled", j["blocks"]["culled"]}, {"lod", j["blocks"]["lod"]}};
    add["mpi"] = {{"composite_s", j["mpi"]["composite_s"]}, {"pixels_exchanged", j["mpi"]["pixels_exchanged"]}};
    addNumbers(out, add);
    for (const char* k : {"device_mem_peak", "host_mem_peak"}) out[k] = std::max(num(out, k), num(j, k));
    for (size_t r = 0; r < out["ranks"].size(); ++r) {
      json& o = out["ranks"][r];
      const json& a = j["ranks"][r];
      json radd = {{"time_s", a["time_s"]},         {"bytes_read", a["bytes_read"]},
                   {"samples", a["samples"]},       {"pixels_sent", a["pixels_sent"]},
                   {"pixels_received", a["pixels_received"]}, {"messages_sent", a["messages_sent"]},
                   {"blocks", {{"rendered", a["blocks"]["rendered"]}}}};
      addNumbers(o, radd);
    }
  }
  out["mpi"]["load_imbalance"] = imbalance(out["ranks"]);
  out["frames"] = frames;
  return out;
}

void RankRun::addFrame(const RenderStats& st, double render_s, const ExchangeStats& ex, double frame_s) {
  frames_.push_back(rankFrameJson(rank_, device_, region_, st, render_s, ex, frame_s));
}

std::string RankRun::gather(bool sequence, InputMode mode, uint64_t bytes_decoded) const {
  const std::string mine = json(frames_).dump();
  int len = int(mine.size());
  std::vector<int> lens(static_cast<size_t>(size_)), offsets(size_t(size_), 0);
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<char> all;
  if (rank_ == 0) {
    for (int r = 1; r < size_; ++r) offsets[size_t(r)] = offsets[size_t(r) - 1] + lens[size_t(r) - 1];
    all.resize(size_t(offsets.back() + lens.back()));
  }
  MPI_Gatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  if (rank_ != 0) return "";
  std::vector<json> per_rank;  // [rank][frame]
  for (int r = 0; r < size_; ++r)
    per_rank.push_back(json::parse(all.begin() + offsets[size_t(r)], all.begin() + offsets[size_t(r)] + lens[size_t(r)]));
  std::vector<json> frames;
  for (size_t f = 0; f < frames_.size(); ++f) {
    std::vector<json> ranks;
    for (int r = 0; r < size_; ++r) ranks.push_back(per_rank[size_t(r)][f]);
    json one = combineRanks(ranks, scheme_);
    one["input"] = {{"mode", inputModeName(mode)}, {"bytes_decoded", f == 0 ? bytes_decoded : 0}};
    frames.push_back(std::move(one));
  }
  return (sequence ? combineFrames(frames) : frames.front()).dump();
}

}  // namespace clvr
