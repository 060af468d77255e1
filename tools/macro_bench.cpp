// Benchmark: the host work of empty-space skipping per block, old way against
// new, side by side in one run. Writes an N^3 uint16 demo volume to a store,
// cuts it into blocks of 4^3 bricks (what --device-mem 64M gives a 512^3
// store), and for every non-empty block times
//   old: macroRanges over the block's samples + occupancy by the O(size)
//        table scan (transparentOverByScan), as before format version 2;
//   new: blockMacroRanges from the bricks' stored ranges (macro.bin) +
//        occupancy by prefix counts (macroOccupancy),
// checks that both give the same ranges and occupancy, and prints the times
// and their ratio, for the plain and the pre-integrated table. Reading the
// bricks is not timed (the renderer does it either way).
//   macro_bench [--size N] [--dir DIR] [--quick]   (quick: N = 64)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cache/block_assembly.h"
#include "io/memory_region_reader.h"
#include "io/procedural.h"
#include "partition/alternatives.h"
#include "partition/empty_space.h"
#include "render/opencl/macro_cells.h"
#include "render/scene/preintegration.h"
#include "store/store_source.h"
#include "store/volume_divider.h"
#include "tool_args.h"

using namespace clvr;

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::vector<uint8_t> occupancyByScan(const MacroRanges& r, const TfTable& table) {
  std::vector<uint8_t> occ(r.lo.size());
  for (size_t i = 0; i < occ.size(); ++i)
    occ[i] = r.lo[i] <= r.hi[i] && !transparentOverByScan(table, r.lo[i], r.hi[i]);
  return occ;
}

struct Times {
  double ranges = 0, occupancy = 0;
  double total() const { return ranges + occupancy; }
};

}  // namespace

int main(int argc, char** argv) {
  int64_t n = 512;
  std::string dir = std::filesystem::temp_directory_path().string() + "/macro_bench";
  bool quick = false;
  CLI::App app("The host work of empty-space skipping per block: cell ranges from the stored brick ranges against a scan of the samples.", "macro_bench");
  CLI::Option* size_given =
      app.add_option("--size", n, "volume edge in voxels (default 512)")->check(CLI::Range(int64_t(16), int64_t(4096)));
  app.add_option("--dir", dir, "where the store is written");
  app.add_flag("--quick", quick, "CI's quick mode: 64^3 (unless --size is given)");
  if (const auto stop = parseToolArgs(app, argc, argv)) return *stop;
  if (quick && !size_given->count()) n = 64;
  VolumeInfo v;
  v.dims = {n, n, n};
  v.dtype = DType::U16;
  std::filesystem::remove_all(dir);
  const auto t_make = std::chrono::steady_clock::now();
  convertToStore(MemoryRegionReader(sampleField(v, demoField), v), dir, ConvertOptions{});
  std::printf("store %s: %lld^3 uint16, bricks of 64, written in %.1f s\n", dir.c_str(), (long long)n, since(t_make));
  const StoreSource src(dir);

  const TransferFunction tf = loadTransferFunction("demo", 0.0, 65535.0);
  const TfTable plain = buildTfTable(tf, 0.5), preint = buildPreintTable(tf, 0.5);
  const BspTree tree = buildUniform(src, 4 * src.brickSize(), transparentBricks(src, plain));
  BrickCache cache(src, 1ull << 30);
  std::vector<std::byte> samples;
  Times old_plain, new_plain, old_pre, new_pre;
  int blocks = 0;
  uint64_t cells = 0;
  for (const BspLeaf& leaf : tree.leaves) {
    if (leaf.empty) continue;
    samples.resize(size_t(leaf.data.count()) * 2);
    assembleBlockFromBricks(cache, src, leaf.bricks, leaf.data, samples.data());
    auto t = std::chrono::steady_clock::now();
    const MacroRanges before = macroRanges(samples.data(), leaf.data, leaf.core, v.dtype);
    old_plain.ranges += since(t);
    t = std::chrono::steady_clock::now();
    const MacroRanges after = blockMacroRanges(src, samples.data(), leaf.data, leaf.core);
    new_plain.ranges += since(t);
    old_pre.ranges = old_plain.ranges, new_pre.ranges = new_plain.ranges;
    if (before.lo != after.lo || before.hi != after.hi) {
      std::fprintf(stderr, "macro_bench: block ranges differ from the samples' ranges\n");
      return 1;
    }
    for (const auto& [table, old_t, new_t] :
         {std::tuple{&plain, &old_plain, &new_plain}, std::tuple{&preint, &old_pre, &new_pre}}) {
      t = std::chrono::steady_clock::now();
      const std::vector<uint8_t> a = occupancyByScan(before, *table);
      old_t->occupancy += since(t);
      t = std::chrono::steady_clock::now();
      const std::vector<uint8_t> b = macroOccupancy(after, *table);
      new_t->occupancy += since(t);
      if (a != b) {
        std::fprintf(stderr, "macro_bench: occupancy differs from the scan's\n");
        return 1;
      }
    }
    ++blocks;
    cells += before.lo.size();
  }
  std::printf("%d non-empty blocks of 4^3 bricks, %llu macro-cells\n", blocks, (unsigned long long)cells);
  std::printf("%-15s %12s %12s %12s\n", "table", "ranges_s", "occupancy_s", "total_s");
  for (const auto& [name, t] : {std::pair{"plain old", &old_plain}, std::pair{"plain new", &new_plain},
                                std::pair{"preint old", &old_pre}, std::pair{"preint new", &new_pre}})
    std::printf("%-15s %12.4f %12.4f %12.4f\n", name, t->ranges, t->occupancy, t->total());
  std::printf("speed-up (old / new): plain %.0fx, pre-integrated %.0fx\n", old_plain.total() / new_plain.total(),
              old_pre.total() / new_pre.total());
  std::filesystem::remove_all(dir);
  return 0;
}
