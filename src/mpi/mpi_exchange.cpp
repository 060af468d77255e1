// The MPI side of compositing (mpi_exchange.h).
#include "mpi/mpi_exchange.h"

#include <chrono>
#include <vector>

#include <mpi.h>

#include "util/error.h"

namespace clvr {

ImageRGBA exchangeAndMerge(const CompositeSchedule& s, Tile mine, MergeRule rule, int width, int height,
                           ExchangeStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  CLVR_CHECK(int(s.initial.size()) == size);
  CLVR_CHECK(mine.rect == s.initial[size_t(rank)]);
  ExchangeStats st;
  int tag = 0;
  for (const CompositeRound& round : s.rounds) {
    RoundTraffic traffic;
    const auto& parts = round.parts[size_t(rank)];
    const auto& sends = round.sends[size_t(rank)];
    std::vector<std::vector<float>> in(parts.size()), out(sends.size());
    std::vector<MPI_Request> reqs;
    for (size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].peer == rank) continue;
      in[i].resize(size_t(parts[i].rect.pixels()) * 4);
      reqs.emplace_back();
      MPI_Irecv(in[i].data(), int(in[i].size()), MPI_FLOAT, parts[i].peer, tag, MPI_COMM_WORLD, &reqs.back());
      traffic.pixels_received += parts[i].rect.pixels();
    }
    for (size_t i = 0; i < sends.size(); ++i) {
      out[i] = extract(mine, sends[i].rect);
      reqs.emplace_back();
      MPI_Isend(out[i].data(), int(out[i].size()), MPI_FLOAT, sends[i].peer, tag, MPI_COMM_WORLD, &reqs.back());
      traffic.pixels_sent += sends[i].rect.pixels();
      traffic.messages++;
    }
    st.rounds.push_back(traffic);
    MPI_Waitall(int(reqs.size()), reqs.data(), MPI_STATUSES_IGNORE);
    Tile next = blankTile(round.valid[size_t(rank)], rule);
    for (size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].peer == rank) {
        const std::vector<float> own = extract(mine, parts[i].rect);
        mergeBehind(rule, next, parts[i].rect, own.data());
      } else {
        mergeBehind(rule, next, parts[i].rect, in[i].data());
      }
    }
    mine = std::move(next);
    ++tag;
  }
  ImageRGBA img;
  RoundTraffic gather;
  const PixelRect& result = s.result[size_t(rank)];
  if (rank == 0) {
    img = ImageRGBA(width, height);
    pasteTile(mine, img);
    std::vector<std::vector<float>> in(static_cast<size_t>(size));
    std::vector<MPI_Request> reqs;
    for (int r = 1; r < size; ++r) {
      if (s.result[size_t(r)].empty()) continue;
      in[size_t(r)].resize(size_t(s.result[size_t(r)].pixels()) * 4);
      reqs.emplace_back();
      MPI_Irecv(in[size_t(r)].data(), int(in[size_t(r)].size()), MPI_FLOAT, r, tag, MPI_COMM_WORLD, &reqs.back());
      gather.pixels_received += s.result[size_t(r)].pixels();
    }
    MPI_Waitall(int(reqs.size()), reqs.data(), MPI_STATUSES_IGNORE);
    for (int r = 1; r < size; ++r)
      if (!s.result[size_t(r)].empty()) pasteTile(Tile{s.result[size_t(r)], std::move(in[size_t(r)])}, img);
  } else if (!result.empty()) {
    CLVR_CHECK(mine.rect == result);
    MPI_Send(mine.rgba.data(), int(mine.rgba.size()), MPI_FLOAT, 0, tag, MPI_COMM_WORLD);
    gather.pixels_sent += result.pixels();
    gather.messages++;
  }
  st.rounds.push_back(gather);
  for (const RoundTraffic& t : st.rounds) {
    st.pixels_sent += t.pixels_sent;
    st.pixels_received += t.pixels_received;
    st.messages_sent += t.messages;
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return img;
}

}  // namespace clvr
