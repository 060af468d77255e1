// The MPI tests' driver, run by ctest under
//   mpirun --oversubscribe --allow-run-as-root -n P mpi_render_driver STORE
// (and once alone as `mpi_render_driver --make-store STORE` to write the
// 48^3 store of 16^3 bricks they share). Under mpirun, rank 0 renders each
// scene in one process first (the public API's single-process path), then
// every rank renders it distributed (renderSequence with renderDistributed
// installed, the path of `mpirun clvr render`) with each compositing scheme that runs on P ranks;
// rank 0 checks, printing each measured maximum:
//  - every pixel equals the single-process render within 1/255 (perspective,
//    orthographic, an eye inside the volume, an eye deep inside one rank's
//    region, an eye on a brick plane, a 3-frame turntable);
//  - the schemes give the same image (within float rounding of 'over');
//  - the ranks' regions are disjoint and cover the grid, and the ranks'
//    bytes read add up to the single-process bytes read;
//  - in the turntable, later frames read nothing (blocks stay resident).
// Exit status 1 on any failure (on rank 0; mpirun then fails too).
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/distributed_render.h"
#include "clvr/clvr.h"
#include "mpi/mpi_render.h"
#include "mpi/mpi_session.h"

namespace {

using clvr::Image;
using clvr::Options;
using json = nlohmann::json;

struct Scene {
  std::string name;
  Options flags;
  bool all_schemes = false;  ///< also render with every scheme and compare them
  bool check_bytes = false;  ///< light enough that nothing is occluded: bytes read must add up
};

Options base() {
  // Many blocks: a 212 KiB device budget holds the 64x64 frame and about two
  // 16^3 bricks, so one process renders 13 blocks of 9 sizes.
  return Options{{"size", "64x64"}, {"tf", "fire"}, {"device-mem", "212K"}};
}

std::vector<Scene> scenes() {
  std::vector<Scene> s;
  s.push_back({"perspective", base().set("orbit", "30,20"), true, false});
  s.push_back({"orthographic", base().set("orbit", "120,-35").set("ortho", "30"), false, false});
  s.push_back({"eye-inside-volume", base().set("eye", "23.5,23.5,23.5").set("center", "40,10,30").set("fov", "80"),
               false, false});
  // Deep inside brick (0,0,0): inside one rank's region, off every plane.
  s.push_back({"eye-inside-one-region", base().set("eye", "5,6,7").set("center", "40,40,40").set("fov", "70"),
               false, false});
  s.push_back({"eye-on-a-plane", base().set("eye", "16,20,30").set("center", "0,40,10").set("fov", "60"), false,
               false});
  s.push_back({"light-tf-bytes",
               base().set("tf", "[[0,0,0,0,0],[255,1,0.8,0.5,0.04]]").set("orbit", "200,40"), false, true});
  s.push_back({"mip", base().set("mode", "mip").set("orbit", "60,30"), true, false});
  s.push_back({"minip", base().set("mode", "minip").set("orbit", "-40,10").set("ortho", "30"), false, false});
  s.push_back({"average", base().set("mode", "average").set("eye", "5,6,7").set("center", "40,40,40"), false, false});
  s.push_back({"shaded", base().set("shading", "true").set("orbit", "-70,25"), false, false});
  s.push_back({"iso", base().set("mode", "iso").set("iso", "120").set("orbit", "150,-20"), true, false});
  s.push_back({"turntable", Options{{"size", "64x64"}, {"tf", "fire"}, {"device-mem", "8M"}, {"frames", "3"}},
               false, false});
  return s;
}

float maxDiff(const Image& a, const Image& b) {
  if (a.rgba.size() != b.rgba.size()) return INFINITY;
  float m = 0.0f;
  for (size_t i = 0; i < a.rgba.size(); ++i) m = std::max(m, std::abs(a.rgba[i] - b.rgba[i]));
  return m;
}

int64_t regionCount(const json& r) {
  int64_t n = 1;
  for (int a = 0; a < 3; ++a) n *= std::max<int64_t>(0, r["hi"][a].get<int64_t>() - r["lo"][a].get<int64_t>());
  return n;
}

bool overlap(const json& a, const json& b) {
  for (int k = 0; k < 3; ++k)
    if (std::max(a["lo"][k].get<int64_t>(), b["lo"][k].get<int64_t>()) >=
        std::min(a["hi"][k].get<int64_t>(), b["hi"][k].get<int64_t>()))
      return false;
  return true;
}

int makeStore(const std::string& dir) {
  namespace fs = std::filesystem;
  if (fs::exists(dir)) return 0;
  const int n = 48;
  const double c = (n - 1) / 2.0;
  std::vector<uint8_t> v(size_t(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double r = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
        const double f = 255.0 * (1.0 - r / (n * 0.5)) + 40.0 * std::sin(x / 5.0) * std::cos(y / 7.0);
        v[(size_t(z) * n + y) * n + x] = uint8_t(std::clamp(f, 0.0, 255.0));
      }
  const std::string raw = dir + ".raw";
  std::ofstream(raw, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size()));
  clvr::convert(raw, dir, Options{{"dims", "48,48,48"}, {"dtype", "uint8"}, {"brick", "16"}});
  fs::remove(raw);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--make-store") return makeStore(argv[2]);
  if (argc != 2) {
    std::fprintf(stderr, "usage: mpirun -n P mpi_render_driver STORE | mpi_render_driver --make-store STORE\n");
    return 2;
  }
  clvr::MpiSession session(&argc, &argv);
  if (!clvr::mpiActive()) {
    std::fprintf(stderr, "mpi_render_driver: run it under mpirun\n");
    return 2;
  }
  const int rank = clvr::worldRank(), size = clvr::worldSize();
  const clvr::Volume volume = clvr::Volume::open(argv[1]);
  std::vector<std::string> schemes{"radix-k", "direct-send"};
  if ((size & (size - 1)) == 0) schemes.insert(schemes.begin(), "binary-swap");
  bool ok = true;
  float worst = 0.0f;
  for (const Scene& scene : scenes()) {
    std::vector<Image> single;
    clvr::Stats single_stats;
    if (rank == 0) single = clvr::renderSequence(volume, scene.flags, nullptr, &single_stats);
    const std::vector<std::string> run = scene.all_schemes ? schemes : std::vector<std::string>{schemes.front()};
    std::vector<Image> first;
    for (const std::string& scheme : run) {
      Options flags = scene.flags;
      flags.set("composite", scheme);
      clvr::Stats st;
      std::vector<clvr::Stats> per_frame;
      // Through the public API, as `clvr render` under mpirun goes.
      clvr::setDistributedRender(clvr::renderDistributed);
      const std::vector<Image> images = clvr::renderSequence(volume, flags, &per_frame, &st);
      clvr::setDistributedRender({});
      if (rank != 0) continue;
      if (per_frame.size() != single.size()) {
        std::printf("P=%d %s: %zu frame stats for %zu frames (FAIL)\n", size, scene.name.c_str(), per_frame.size(),
                    single.size());
        ok = false;
      }
      float m = 0.0f;
      for (size_t k = 0; k < single.size(); ++k) m = std::max(m, k < images.size() ? maxDiff(images[k], single[k]) : INFINITY);
      const json j = json::parse(st.json);
      std::printf("P=%d %-22s %-12s max |mpi - single| = %.3g (%s), load imbalance %.2f, %lld pixels exchanged\n",
                  size, scene.name.c_str(), scheme.c_str(), double(m), m <= 1.0f / 255.0f ? "ok" : "FAIL",
                  j["mpi"]["load_imbalance"].get<double>(), (long long)j["mpi"]["pixels_exchanged"].get<int64_t>());
      worst = std::max(worst, m);
      ok = ok && m <= 1.0f / 255.0f && images.size() == single.size();
      if (first.empty()) {
        first = images;
      } else {
        float d = 0.0f;
        for (size_t k = 0; k < first.size(); ++k) d = std::max(d, maxDiff(first[k], images[k]));
        const bool same = d <= 1e-5f;
        std::printf("P=%d %-22s %-12s max |scheme - %s| = %.3g (%s)\n", size, scene.name.c_str(), scheme.c_str(),
                    run.front().c_str(), double(d), same ? "ok" : "FAIL");
        ok = ok && same;
      }
      // The regions: disjoint, covering every brick.
      const json& ranks = j["ranks"];
      int64_t covered = 0;
      for (size_t a = 0; a < ranks.size(); ++a) {
        covered += regionCount(ranks[a]["region"]);
        for (size_t b = a + 1; b < ranks.size(); ++b)
          if (overlap(ranks[a]["region"], ranks[b]["region"])) {
            std::printf("P=%d %s: the regions of ranks %zu and %zu overlap (FAIL)\n", size, scene.name.c_str(), a, b);
            ok = false;
          }
      }
      if (covered != 27) {
        std::printf("P=%d %s: the regions cover %lld of 27 bricks (FAIL)\n", size, scene.name.c_str(), (long long)covered);
        ok = false;
      }
      if (scene.check_bytes) {
        uint64_t sum = 0;
        for (const json& r : ranks) sum += r["bytes_read"].get<uint64_t>();
        const bool same = sum == single_stats.bytes_read;
        std::printf("P=%d %-22s bytes read: ranks %llu, single process %llu (%s)\n", size, scene.name.c_str(),
                    (unsigned long long)sum, (unsigned long long)single_stats.bytes_read, same ? "ok" : "FAIL");
        ok = ok && same;
      }
      if (j.contains("frames"))
        for (size_t f = 1; f < j["frames"].size(); ++f)
          for (const json& r : j["frames"][f]["ranks"])
            if (r["bytes_read"].get<uint64_t>() != 0) {
              std::printf("P=%d %s: frame %zu: rank %d read %llu bytes again (FAIL)\n", size, scene.name.c_str(), f,
                          r["rank"].get<int>(), (unsigned long long)r["bytes_read"].get<uint64_t>());
              ok = false;
            }
    }
  }
  if (rank == 0) std::printf("P=%d: largest difference from the single-process render %.3g: %s\n", size, double(worst), ok ? "passed" : "FAILED");
  return rank == 0 && !ok ? 1 : 0;
}
