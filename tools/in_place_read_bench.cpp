// In-place read speed from the page cache: every 32^3 brick of a raw uint8
// volume read through RegionSource, brick by brick (strided row reads, the
// old path) against tiles of brick rows (one large read per slice), in brick
// order, in blocks of 4^3 bricks taken in a shuffled order (as a render's
// blocks read them) and in a shuffled brick order, side by side in one run.
//   in_place_read_bench [--dims X,Y,Z] [--quick]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "io/header_text.h"
#include "io/open_volume.h"
#include "io/procedural.h"
#include "store/input_source.h"
#include "store/region_source.h"
#include "util/error.h"
#include "tool_args.h"

using namespace clvr;

namespace {

double readAll(const RegionSource& src, const std::vector<int64_t>& order, uint64_t* bytes) {
  std::vector<std::byte> buf;
  const auto t0 = std::chrono::steady_clock::now();
  *bytes = 0;
  for (const int64_t i : order) {
    src.readBrick(i, buf);
    *bytes += buf.size();
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Bricks block by block (4^3 bricks each, blocks shuffled), x fastest inside.
std::vector<int64_t> blockOrder(const RegionSource& src) {
  const Index3 g = src.brickGrid();
  std::vector<Index3> blocks;
  for (int64_t z = 0; z < g[2]; z += 4)
    for (int64_t y = 0; y < g[1]; y += 4)
      for (int64_t x = 0; x < g[0]; x += 4) blocks.push_back({x, y, z});
  std::shuffle(blocks.begin(), blocks.end(), std::mt19937(9));
  std::vector<int64_t> order;
  for (const Index3& b : blocks)
    for (int64_t z = b[2]; z < std::min(g[2], b[2] + 4); ++z)
      for (int64_t y = b[1]; y < std::min(g[1], b[1] + 4); ++y)
        for (int64_t x = b[0]; x < std::min(g[0], b[0] + 4); ++x) order.push_back(src.brickIndex({x, y, z}));
  return order;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dims = "512,512,384";
  bool quick = false;
  CLI::App app("In-place read speed from the page cache: a raw volume's bricks read brick by brick against tiles of brick rows.", "in_place_read_bench");
  CLI::Option* dims_given = app.add_option("--dims", dims, "the raw volume's X,Y,Z (default 512,512,384)");
  app.add_flag("--quick", quick, "CI's quick mode: 96,80,72 (unless --dims is given)");
  if (const auto stop = parseToolArgs(app, argc, argv)) return *stop;
  if (quick && !dims_given->count()) dims = "96,80,72";
  try {
    RawFlags flags;
    flags.dims = dims;
    flags.dtype = "uint8";
    VolumeInfo v;
    {
      const glm::dvec3 d = parseVec3(dims, "--dims");
      v.dims = {int64_t(d.x), int64_t(d.y), int64_t(d.z)};
    }
    const std::string path =
        (std::filesystem::temp_directory_path() / ("clvr-in-place-" + std::to_string(::getpid()) + ".raw")).string();
    {
      const std::vector<std::byte> data = sampleField(v, smoothField);
      FILE* f = std::fopen(path.c_str(), "wb");
      if (!f || std::fwrite(data.data(), 1, data.size(), f) != data.size() || std::fclose(f) != 0)
        throw InputError(fmt(path, ": cannot write the volume"));
    }
    std::printf("volume %s uint8 (%.1f MB), 32^3 bricks with 2 ghosts, from the page cache\n", dims.c_str(),
                double(v.bytes()) / 1e6);
    std::printf("%-10s %-9s %10s %10s\n", "reads", "order", "seconds", "MB/s");
    for (const char* order_name : {"brick", "blocks", "shuffled"}) {
      for (const uint64_t tile : {uint64_t(0), kInPlaceTileBytes}) {
        const RegionSource src(openVolume(path, flags), kInputBrick, 2, tile);
        std::vector<int64_t> order(size_t(src.brickCount()));
        for (size_t i = 0; i < order.size(); ++i) order[i] = int64_t(i);
        if (order_name[0] == 's') std::shuffle(order.begin(), order.end(), std::mt19937(5));
        if (order_name[0] == 'b' && order_name[1] == 'l') order = blockOrder(src);
        uint64_t bytes = 0;
        readAll(src, order, &bytes);  // warm the page cache and the allocator
        const double s = readAll(src, order, &bytes);
        std::printf("%-10s %-9s %10.3f %10.0f\n", tile ? "tiles" : "per-brick", order_name, s, double(bytes) / s / 1e6);
      }
    }
    std::filesystem::remove(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "in_place_read_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
