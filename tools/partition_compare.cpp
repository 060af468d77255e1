// Benchmark: the semi-adaptive cost-model BSP against uniform blocks of fixed
// sizes and a fully adaptive octree-style subdivision, on the same data and
// views. Prints, per scene and partition: blocks (rendered/total), bytes read,
// ghost overhead (stored bytes of rendered blocks over their owned bytes),
// samples, and the render time of repeated rounds, all measured side by side
// in one run (each round every partition once, in a shuffled order; times
// are paired medians, util/side_by_side.h: a round's slowdown cancels), and
// in how many rounds each partition rendered the semi-adaptive partition's
// own blocks (blocksKey: a tie). Also prints bytes read by culling reason
// on a sparse and an occluded scene, and the ratio of bytes read to
// contributing blocks.
// With --ooc DIR it instead writes each scene (and --real FILE, a real volume
// converted once) as a store under DIR and renders an 8-frame turntable per
// partition from disk with a cold page cache (caches dropped before each
// partition when /proc/sys/vm/drop_caches is writable), --host-mem a quarter
// of the store: first-frame and turntable time (paired medians of --repeats
// rounds, 1 unless given, each round every partition in turn), bytes read and
// uploaded, and the model's errors: per block (median over blocks) and per
// frame, of the cold first frame and over all the turntable's frames; and
// in how many rounds a partition rendered the same blocks as the
// semi-adaptive one (which takes a regular grid where the model prices it
// cheapest): those times differ by the machine's noise alone.
// With --blocks it also prints every rendered block's predicted and measured
// terms for the semi-adaptive partition (where the model errs) and for every
// partition of at most 16 blocks, and out of core every round of every
// partition; --scene S keeps the scenes whose name
// contains S (out of core). --stats FILE writes every frame's --stats JSON,
// one line a frame, with its scene, partition and round (out of core also
// its frame of the turntable). --iso V (out of core) renders every scene as
// its shaded isosurface at V instead, with the cost model's iso hits.
//   partition_compare [--size N] [--repeats R] [--quick] [--blocks] [--csv FILE] [--stats FILE]
//                     [--ooc DIR [--real FILE] [--frames F] [--scene S] [--iso V] [--csv FILE] [--stats FILE]]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "cl/device_context.h"
#include "io/memory_region_reader.h"
#include "io/open_volume.h"
#include "io/procedural.h"
#include "render/scene/camera_path.h"
#include "render/opencl/cl_renderer.h"
#include "render/opencl/cost_calibration.h"
#include "render/opencl/renderer.h"
#include "store/memory_source.h"
#include "store/store_source.h"
#include "store/store_writer.h"
#include "util/error.h"
#include "util/side_by_side.h"
#include "tool_args.h"

using namespace clvr;

namespace {

struct Scene {
  std::string name;
  std::unique_ptr<MemorySource> src;
  TransferFunction tf;
  CameraSpec camera;
};

double blobs(double x, double y, double z) {
  const double c[][3] = {{-0.6, -0.5, -0.4}, {0.5, -0.6, 0.3}, {0.1, 0.55, -0.5}, {-0.4, 0.4, 0.6}, {0.6, 0.5, 0.55}, {0, 0, 0}};
  double f = 0;
  for (const auto& p : c) f = std::max(f, std::exp(-((x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]) + (z - p[2]) * (z - p[2])) / (2 * 0.06 * 0.06)));
  return f;
}

// A CT-like scene: a dense shell (skin/bone) with sparse interior structure.
double shell(double x, double y, double z) {
  const double r = std::sqrt(x * x + y * y + z * z);
  const double wall = std::exp(-std::pow((r - 0.85) / 0.04, 2.0));
  return std::max(wall, 0.7 * marschnerLobb(x, y, z) * (r < 0.5 ? 1.0 : 0.0));
}

TransferFunction windowTf() {
  TransferFunction tf;
  tf.points = {{0, 0, 0, 0, 0}, {40, 0.2, 0.4, 1.0, 0.0}, {120, 1.0, 0.6, 0.2, 0.3}, {255, 1, 1, 1, 0.9}};
  tf.unit_distance = 2.0;
  return tf;
}

Scene makeScene(const std::string& name, int64_t n, double (*f)(double, double, double), TransferFunction tf) {
  VolumeInfo v;
  v.dims = {n, n, n};
  Scene s{name, std::make_unique<MemorySource>(sampleField(v, f), v, 32, 2), tf, {}};
  s.camera.azimuth = 35;
  s.camera.elevation = 25;
  return s;
}

int culled(const RenderStats& st, const char* why) { return st.blocks_culled.count(why) ? st.blocks_culled.at(why) : 0; }

/// |predicted - measured| / measured of each rendered block, appended to `e`.
void addBlockErrors(const RenderStats& st, std::vector<double>& e) {
  for (const BlockTiming& b : st.block_times)
    if (b.measured_s > 0) e.push_back(std::abs(b.predicted_s - b.measured_s) / b.measured_s);
}

/// Median over the rendered blocks of |predicted - measured| / measured.
double medianBlockError(const RenderStats& st) {
  std::vector<double> e;
  addBlockErrors(st, e);
  return median(e);
}

/// |frame prediction - frame| / frame, the frame as the model prices it:
/// from its first block's set-up to the image, without the partition's
/// planning (time_s.partition) or the program's load (time_s.setup), which
/// are measured, not predicted.
double frameError(const RenderStats& st) {
  const double frame = st.total_s - st.partition_s - st.setup_s;
  return frame > 0.0 ? std::abs(st.frame_predicted_s - frame) / frame : 0.0;
}

/// The frame's measured block time: what the model predicts (blocks' kernel,
/// compositing, reads and uploads), without the frame's fixed set-up.
double measuredBlocks(const RenderStats& st) {
  double m = 0;
  for (const BlockTiming& b : st.block_times) m += b.measured_s;
  return m;
}

/// The samples the model predicted for the rendered blocks (taken, not skipped).
double predictedSamples(const RenderStats& st) {
  double n = 0;
  for (const BlockTiming& b : st.block_times) n += b.samples;
  return n;
}

/// What tells one frame's blocks from another's: their sizes (sorted) and
/// the bytes they read and uploaded. Two partitions with equal keys
/// rendered the same blocks, so their times differ by the machine alone.
std::string blocksKey(const RenderStats& st) {
  std::vector<std::array<int64_t, 3>> sizes = st.block_sizes;
  std::sort(sizes.begin(), sizes.end());
  std::string key = fmt(st.bytes_read, "|", st.bytes_uploaded);
  for (const auto& d : sizes) key += fmt("|", d[0], "x", d[1], "x", d[2]);
  return key;
}

/// In how many rounds partition k's key equals partition 0's (the
/// semi-adaptive one's); keys[k][r] empty where round r failed.
int roundsSameAsSemi(const std::vector<std::vector<std::string>>& keys, size_t k) {
  int same = 0;
  for (size_t r = 0; r < keys[k].size() && r < keys[0].size(); ++r)
    same += !keys[k][r].empty() && keys[k][r] == keys[0][r];
  return same;
}

/// Each rendered block's prediction against its measured parts.
void printBlocks(const RenderStats& st) {
  std::printf("    frame %.1f ms: partition %.1f, blocks measured %.1f (kernel %.1f, composite %.1f, upload %.1f), "
              "waits for read-ahead %.1f, assembly %.1f, macro-cells %.1f\n",
              st.total_s * 1e3, st.partition_s * 1e3, measuredBlocks(st) * 1e3, st.kernel_s * 1e3,
              st.composite_s * 1e3, st.upload_s * 1e3, st.fetch_wait_s * 1e3, st.assemble_s * 1e3, st.cells_s * 1e3);
  std::printf("    %5s %9s %9s %9s %9s %9s %9s %11s %11s %11s\n", "leaf", "pred us", "meas us", "kernel us", "io us",
              "upload us", "rays", "samples", "skipped", "bytes");
  for (const BlockTiming& b : st.block_times)
    std::printf("    %5d %9.0f %9.0f %9.0f %9.0f %9.0f %9.0f %11.0f %11.0f %11llu\n", b.leaf, b.predicted_s * 1e6,
                b.measured_s * 1e6, b.kernel_s * 1e6, b.io_s * 1e6, b.upload_s * 1e6, b.rays, b.samples, b.skipped,
                (unsigned long long)b.bytes);
}

/// How much the same block's measured time varies from round to round:
/// the median over blocks and rounds of |measured - that block's median| /
/// that median, over the blocks (by leaf) rendered in three or more rounds.
/// The floor under any model's block error on this machine.
double blockSpread(const std::vector<RenderStats>& rounds) {
  std::map<int, std::vector<double>> by_leaf;
  for (const RenderStats& st : rounds)
    for (const BlockTiming& b : st.block_times)
      if (b.measured_s > 0) by_leaf[b.leaf].push_back(b.measured_s);
  std::vector<double> spread;
  for (const auto& [leaf, times] : by_leaf) {
    if (times.size() < 3) continue;
    const double m = median(times);
    for (const double t : times) spread.push_back(std::abs(t - m) / m);
  }
  return median(spread);
}

/// The order of `n` partitions in round `round`: a shuffle seeded by the
/// round, the same in every run.
std::vector<size_t> roundOrder(size_t n, int round) {
  std::vector<size_t> order(n);
  for (size_t k = 0; k < n; ++k) order[k] = k;
  std::mt19937 rng(uint32_t(round) * 2654435761u + 1u);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

/// Drops the page cache (root only); says whether it could.
bool dropCaches() {
  ::sync();
  std::ofstream f("/proc/sys/vm/drop_caches");
  f << "3\n";
  return bool(f);
}

/// A store at `dir` for `volume` (kept between runs: written once).
std::unique_ptr<StoreSource> storeOf(const std::string& dir, const RegionReader& volume) {
  if (!isStore(dir)) {
    ConvertOptions opt;
    opt.brick_size = 32;
    writeStore(volume, dir, opt, -1);
  }
  return std::make_unique<StoreSource>(dir);
}

/// The out-of-core comparison: each scene from disk, every partition, an
/// F-frame turntable, cold page cache per partition; with `iso`, every scene
/// as its shaded isosurface at that value instead of composited.
int runOutOfCore(const std::string& dir, const std::string& real, int64_t n, int frames, int repeats,
                 const std::string& csv_path, const std::string& only, bool print_rounds,
                 std::FILE* stats_file, std::optional<double> iso) {
  const auto setMode = [&iso](RenderSettings& s) {
    if (iso) s.mode = RenderMode::Iso, s.iso = *iso, s.shading = true;
  };
  DeviceContext dev;
  std::filesystem::create_directories(dir);
  struct OocScene {
    std::string name;
    std::unique_ptr<StoreSource> store;
    TransferFunction tf;
  };
  std::vector<OocScene> scenes;
  const auto procedural = [&](const std::string& name, double (*f)(double, double, double), TransferFunction tf) {
    VolumeInfo v;
    v.dims = {n, n, n};
    const MemoryRegionReader reader(sampleField(v, f), v);
    scenes.push_back({name, storeOf(fmt(dir, "/", name, "-", n, ".clvr"), reader), tf});
  };
  procedural("sparse-blobs", blobs, windowTf());
  procedural("shell-core", shell, windowTf());
  procedural("marschner-lobb", marschnerLobb, loadTransferFunction("fire", 0, 255));
  if (!real.empty()) {
    const auto reader = openVolume(real, RawFlags{});
    TransferFunction tf;
    tf.points = {{0, 0, 0, 0, 0}, {40, 0.9, 0.6, 0.5, 0.0}, {90, 1.0, 0.8, 0.7, 0.15}, {255, 1, 1, 1, 0.9}};
    scenes.push_back({std::filesystem::path(real).stem().stem().string(),
                      storeOf(fmt(dir, "/", std::filesystem::path(real).stem().stem().string(), ".clvr"), *reader), tf});
  }
  std::FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (csv) std::fprintf(csv, "scene,partition,blocks,first_s,turntable_s,bytes_read,bytes_uploaded,frame_predicted_s,measured_s,block_err,frame_err,first_raw_s,turntable_raw_s,turntable_block_err,turntable_frame_err,rounds_same_as_semi\n");
  const bool cold = dropCaches();
  std::printf("out of core: %s page cache; stores of 32^3 bricks; %d-frame turntable at 256x256; --host-mem a "
              "quarter of the store, --device-mem half; paired medians of %d rounds\n\n",
              cold ? "cold (dropped before each partition)" : "WARM (cannot drop caches)", frames, repeats);
  if (iso) std::printf("every scene as its shaded isosurface at %g\n\n", *iso);
  // block err, frame err: the cold first frame's; tt: over the turntable's frames.
  std::printf("%-16s %-12s %7s %9s %12s %13s %13s %9s %9s %9s %9s %9s %9s %9s\n", "scene", "partition", "blocks",
              "first s", "turntable s", "bytes read", "uploaded", "frame pred", "blk meas", "block err", "frame err",
              "tt blk", "tt frame", "as semi");
  std::vector<std::string> partitions{"semi", "octree"};
  for (const int64_t e : {32, 64, 128}) partitions.push_back("uniform:" + std::to_string(e));
  {
    // One untimed frame first: the process's first render loads the
    // programs and the cost model, which no partition should be charged.
    RenderSettings s;
    s.width = s.height = 64;
    s.tf = scenes.front().tf;
    setMode(s);
    StoreSource store(scenes.front().store->path());
    Renderer(std::vector<const BrickSource*>{&store}, dev, s).render(s.camera, nullptr);
  }
  // One turntable of partition p on scene sc from a cold page cache.
  struct Run {
    bool ok = false;
    std::string error;
    int blocks = 0;
    double first = 0, all = 0, pred = 0, meas = 0, err = 0, frame_err = 0;
    // Every frame's: the turntable's blocks and frames (resident blocks,
    // page-cache reads), where the first frame is the cold one.
    std::vector<double> turntable_block_errs, turntable_frame_errs;
    uint64_t read = 0, uploaded = 0;
    std::string blocks_key;  ///< blocksKey of its first frame
  };
  const auto turntableRun = [&](const OocScene& sc, const std::string& p, int round) {
    const uint64_t bytes = sc.store->info().bytes();
    RenderSettings s;
    s.width = s.height = 256;
    s.tf = sc.tf;
    s.partition = p;
    s.camera.azimuth = 35;
    s.camera.elevation = 25;
    setMode(s);
    s.host_mem = std::max<uint64_t>(bytes / 4, 4u << 20);
    s.device_mem = std::max<uint64_t>(bytes / 2, 8u << 20);
    const std::vector<CameraSpec> cams = turntable(s.camera, frames);
    if (cold) dropCaches();
    StoreSource store(sc.store->path());  // a fresh source: no ranges kept from the last run
    Run run;
    try {
      Renderer r({&store}, dev, s);
      for (size_t k = 0; k < cams.size(); ++k) {
        RenderStats st;
        r.render(cams[k], &st);
        if (print_rounds && p == "semi" && k < 2) printBlocks(st);
        if (stats_file) {
          nlohmann::json j = st.toJson();
          j["scene"] = sc.name, j["partition"] = p, j["round"] = round, j["frame"] = k;
          std::fprintf(stats_file, "%s\n", j.dump().c_str());
        }
        if (k == 0) run.first = st.total_s, run.blocks = st.blocks_rendered, run.pred = st.frame_predicted_s,
                    run.meas = measuredBlocks(st), run.err = medianBlockError(st), run.frame_err = frameError(st),
                    run.blocks_key = blocksKey(st);
        addBlockErrors(st, run.turntable_block_errs);
        run.turntable_frame_errs.push_back(frameError(st));
        run.all += st.total_s;
        run.read += st.bytes_read;
        run.uploaded += st.bytes_uploaded;
      }
      run.ok = true;
    } catch (const std::exception& e) {
      run.error = e.what();
    }
    return run;
  };
  for (const OocScene& sc : scenes) {
    if (sc.name.find(only) == std::string::npos) continue;
    // The disk's speed is measured (or read from the cache) on a store's first
    // plan: do it now, so that it is not charged to the first partition run.
    sourceDiskByteSeconds(*sc.store, 0.0);
    // Rounds over all partitions in turn (as in core): load that comes and
    // goes falls on every partition alike; each time is the median of rounds.
    std::vector<std::vector<Run>> runs(partitions.size());
    // Each round in its own order (as in core).
    for (int round = 0; round < repeats; ++round)
      for (const size_t k : roundOrder(partitions.size(), round)) {
        runs[k].push_back(turntableRun(sc, partitions[k], round));
        const Run& r = runs[k].back();
        if (print_rounds)
          std::printf("  round %d %-12s %3d blocks, first %.4f s (predicted %.4f), turntable %.4f s, %llu B read, "
                      "%llu B uploaded\n", round, partitions[k].c_str(), r.blocks, r.first, r.pred, r.all,
                      (unsigned long long)r.read, (unsigned long long)r.uploaded);
      }
    // The times side by side (pairedMedians, as in core) over the partitions
    // whose every round ran; the raw medians too, in the CSV.
    std::vector<std::vector<double>> firsts, turntables;
    std::vector<size_t> complete;
    for (size_t k = 0; k < partitions.size(); ++k) {
      if (!std::all_of(runs[k].begin(), runs[k].end(), [](const Run& r) { return r.ok; })) continue;
      complete.push_back(k);
      firsts.emplace_back(), turntables.emplace_back();
      for (const Run& r : runs[k]) firsts.back().push_back(r.first), turntables.back().push_back(r.all);
    }
    const std::vector<double> paired_first = pairedMedians(firsts), paired_all = pairedMedians(turntables);
    // Rounds in which a partition rendered the semi-adaptive partition's
    // blocks (it picks a grid where the model prices that cheapest): their
    // times differ by the machine's noise alone, a tie.
    std::vector<std::vector<std::string>> keys(partitions.size());
    for (size_t k = 0; k < partitions.size(); ++k)
      for (const Run& r : runs[k]) keys[k].push_back(r.ok ? r.blocks_key : std::string());
    for (size_t k = 0; k < partitions.size(); ++k) {
      const std::string& p = partitions[k];
      const Run& last = runs[k].back();
      const auto at = std::find(complete.begin(), complete.end(), k);
      if (at == complete.end()) {
        const auto failed = std::find_if(runs[k].begin(), runs[k].end(), [](const Run& r) { return !r.ok; });
        std::printf("%-16s %-12s %s\n", sc.name.c_str(), p.c_str(), failed->error.c_str());
        continue;
      }
      // Medians over the rounds; pred, meas and block err are the first frame's.
      std::vector<double> first, all, pred, meas, err, frame_err, tt_block, tt_frame;
      for (const Run& r : runs[k]) {
        first.push_back(r.first), all.push_back(r.all), pred.push_back(r.pred), meas.push_back(r.meas),
            err.push_back(r.err), frame_err.push_back(r.frame_err);
        tt_block.insert(tt_block.end(), r.turntable_block_errs.begin(), r.turntable_block_errs.end());
        tt_frame.insert(tt_frame.end(), r.turntable_frame_errs.begin(), r.turntable_frame_errs.end());
      }
      const size_t j = size_t(at - complete.begin());
      const int same = k == 0 ? 0 : roundsSameAsSemi(keys, k);
      std::printf("%-16s %-12s %7d %9.3f %12.3f %13llu %13llu %9.3f %9.3f %8.1f%% %8.1f%% %8.1f%% %8.1f%% %9s\n",
                  sc.name.c_str(), p.c_str(), last.blocks, paired_first[j], paired_all[j],
                  (unsigned long long)last.read, (unsigned long long)last.uploaded, median(pred), median(meas),
                  100.0 * median(err), 100.0 * median(frame_err), 100.0 * median(tt_block), 100.0 * median(tt_frame),
                  same > 0 ? fmt(same, "/", runs[k].size()).c_str() : "");
      if (csv)
        std::fprintf(csv, "%s,%s,%d,%.6f,%.6f,%llu,%llu,%.6f,%.6f,%.4f,%.4f,%.6f,%.6f,%.4f,%.4f,%d\n", sc.name.c_str(),
                     p.c_str(), last.blocks, paired_first[j], paired_all[j], (unsigned long long)last.read,
                     (unsigned long long)last.uploaded, median(pred), median(meas), median(err), median(frame_err),
                     median(first), median(all), median(tt_block), median(tt_frame), same);
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  if (csv) std::fclose(csv);
  return 0;
}

}  // namespace

static int compareMain(int argc, char** argv) {
  int64_t n = 256;
  int repeats = 3, frames = 8, ooc_repeats = 1;
  bool print_blocks = false, quick = false;
  std::string ooc, real, csv, only, stats;
  std::optional<double> iso;
  CLI::App app("The semi-adaptive partition against uniform blocks and an octree, side by side: in core, or with "
               "--ooc from stores on disk with a cold page cache.",
               "partition_compare");
  app.add_flag("--quick", quick, "CI's quick mode: 64^3 scenes, 1 round, a 2-frame turntable (unless given)");
  app.add_flag("--blocks", print_blocks, "print every rendered block's predicted and measured terms");
  CLI::Option* size_given = app.add_option("--size", n, "scene edge in voxels (default 256)")->check(CLI::Range(int64_t(16), int64_t(4096)));
  CLI::Option* repeats_given = app.add_option("--repeats", repeats, "rounds, each partition once in each (default 3; 1 with --ooc)")
                            ->check(CLI::Range(1, 1000));
  CLI::Option* frames_given = app.add_option("--frames", frames, "frames of the out-of-core turntable (default 8)")
                               ->check(CLI::Range(1, 1000));
  app.add_option("--ooc", ooc, "render from stores written under DIR (kept between runs)");
  app.add_option("--real", real, "with --ooc: also a real volume, converted once");
  app.add_option("--scene", only, "with --ooc: only the scenes whose name contains S");
  app.add_option("--iso", iso, "with --ooc: render every scene as its shaded isosurface at V (uint8 values)");
  app.add_option("--csv", csv, "write the table as CSV");
  app.add_option("--stats", stats, "write every frame's --stats JSON, one line a frame");
  if (const auto stop = parseToolArgs(app, argc, argv)) return *stop;
  if (quick) {
    if (!size_given->count()) n = 64;
    if (!repeats_given->count()) repeats = 1;
    if (!frames_given->count()) frames = 2;
  }
  if (repeats_given->count()) ooc_repeats = repeats;
  for (const auto& [given, flag] : {std::pair{!real.empty(), "--real"}, {!only.empty(), "--scene"}, {iso.has_value(), "--iso"}})
    if (given && ooc.empty()) throw InputError(fmt(flag, " is for the out-of-core comparison: give --ooc DIR too"));
  // Before any store is written under DIR: a missing real volume stops the run at once.
  if (!real.empty() && !std::filesystem::is_regular_file(real))
    throw InputError(fmt("--real '", real, "': no such file"));
  std::FILE* stats_file = stats.empty() ? nullptr : std::fopen(stats.c_str(), "w");
  if (!stats.empty() && !stats_file) throw InputError(fmt("--stats '", stats, "': cannot write"));
  if (!ooc.empty()) {
    const int rc = runOutOfCore(ooc, real, n, frames, ooc_repeats, csv, only, print_blocks, stats_file, iso);
    if (stats_file) std::fclose(stats_file);
    return rc;
  }
  std::FILE* csv_file = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (csv_file)
    std::fprintf(csv_file, "scene,partition,blocks,bytes_read,samples,time_s,predicted_s,measured_s,block_err,frame_predicted_s,frame_err,block_spread,time_raw_s,rounds_same_as_semi\n");
  DeviceContext dev;
  std::printf("device: %s; volume %lld^3 uint8, bricks 32^3 + 2 ghosts; image 256x256; paired medians of %d rounds\n",
              dev.limits().name.c_str(), (long long)n, repeats);
  std::printf("block overhead measured on the device: %.1f us\n\n", dev.blockOverheadSeconds() * 1e6);

  std::vector<Scene> scenes;
  scenes.push_back(makeScene("sparse blobs", n, blobs, windowTf()));
  scenes.push_back(makeScene("shell + core", n, shell, windowTf()));
  scenes.push_back(makeScene("marschner-lobb", n, marschnerLobb, loadTransferFunction("fire", 0, 255)));

  std::vector<std::string> partitions{"semi", "octree"};
  for (int64_t e = 32; e <= n; e *= 2) partitions.push_back("uniform:" + std::to_string(e));
  // time ms: the frame (median); frame pred: the model's pipelined frame;
  // blocks pred / meas: sums over the blocks (the last round's); block err:
  // median over blocks; frame err: |frame pred - time| / time (both medians
  // over the rounds); spread: the same block's measured time from round to
  // round (blockSpread), what any model's block error is measured against;
  // as semi: the rounds in which it rendered the semi-adaptive blocks (a tie).
  std::printf("%-15s %-12s %8s %8s %12s %8s %12s %12s %9s %9s %9s %9s %9s %9s %9s %9s\n", "scene", "partition",
              "blocks", "of", "bytes read", "ghost", "samples", "pred samples", "time ms", "frame pred", "blk pred",
              "blk meas", "block err", "frame err", "spread", "as semi");
  for (const Scene& sc : scenes) {
    {
      // One untimed render first: the scene's first render computes and keeps
      // the in-memory bricks' macro-cell ranges, which would otherwise be
      // charged to whichever partition runs first.
      RenderSettings warm;
      warm.width = warm.height = 256;
      warm.tf = sc.tf;
      warm.camera = sc.camera;
      warm.device_mem = 256ull << 20;
      renderOpenCL(*sc.src, dev, warm, nullptr);
    }
    // Rounds over all partitions in turn, so that load that comes and goes
    // falls on every partition alike (machines here are shared and noisy).
    const auto settingsFor = [&](const std::string& p) {
      RenderSettings s;
      s.width = s.height = 256;
      s.tf = sc.tf;
      s.camera = sc.camera;
      s.partition = p;
      s.device_mem = 256ull << 20;
      return s;
    };
    std::vector<std::vector<double>> round_times(partitions.size()), round_errors(partitions.size()),
        round_frame_errors(partitions.size());
    std::vector<std::vector<RenderStats>> rounds(partitions.size());
    std::vector<RenderStats> last(partitions.size());
    // Each round in its own order (shuffled, seeded by the round): what a
    // render leaves behind (freed images and buffers move glibc's mmap
    // threshold) changes the next one's first-touch costs, and in a fixed
    // cycle every partition always followed the same one (semi followed one
    // 256^3 block and ran 7-10% behind the identical 128^3 grid).
    for (int r = 0; r < repeats; ++r)
      for (const size_t k : roundOrder(partitions.size(), r)) {
        renderOpenCL(*sc.src, dev, settingsFor(partitions[k]), &last[k]);
        round_times[k].push_back(last[k].total_s);
        round_errors[k].push_back(medianBlockError(last[k]));
        round_frame_errors[k].push_back(frameError(last[k]));
        rounds[k].push_back(last[k]);
        if (stats_file) {
          nlohmann::json j = last[k].toJson();
          j["scene"] = sc.name, j["partition"] = partitions[k], j["round"] = r;
          std::fprintf(stats_file, "%s\n", j.dump().c_str());
        }
      }
    // The time side by side (pairedMedians: each round's times over that
    // round's mean); the raw median too, in the CSV.
    const std::vector<double> paired = pairedMedians(round_times);
    std::vector<std::vector<std::string>> keys(partitions.size());
    for (size_t k = 0; k < partitions.size(); ++k)
      for (const RenderStats& st : rounds[k]) keys[k].push_back(blocksKey(st));
    for (size_t k = 0; k < partitions.size(); ++k) {
      const std::string& p = partitions[k];
      const RenderSettings s = settingsFor(p);
      const RenderStats& st = last[k];
      // Medians over the rounds: the blocks' median error and the frame
      // prediction's error (one round's errors swing by 2x here).
      const double time = paired[k], block_err = median(round_errors[k]),
                   frame_err = median(round_frame_errors[k]), spread = blockSpread(rounds[k]);
      // Ghost overhead: stored bytes of the rendered blocks over their owned bytes.
      const RenderPlan plan = planRender(*sc.src, dev, s, buildTfTable(s.tf, s.stepFor(sc.src->info().spacing)));
      double stored = 0, owned = 0;
      for (const BspLeaf& l : plan.tree.leaves)
        if (!l.empty) {
          stored += double(l.bytes);
          owned += double(l.core.count());
        }
      const int same = k == 0 ? 0 : roundsSameAsSemi(keys, k);
      std::printf("%-15s %-12s %8d %8d %12llu %7.1f%% %12llu %12.0f %9.1f %9.1f %9.1f %9.1f %8.1f%% %8.1f%% %8.1f%% %9s\n",
                  sc.name.c_str(), p.c_str(), st.blocks_rendered, st.blocks_total, (unsigned long long)st.bytes_read,
                  owned > 0 ? 100.0 * (stored / owned - 1.0) : 0.0, (unsigned long long)st.samples, predictedSamples(st),
                  time * 1e3, st.frame_predicted_s * 1e3, st.predicted_s * 1e3, measuredBlocks(st) * 1e3,
                  100.0 * block_err, 100.0 * frame_err, 100.0 * spread,
                  same > 0 ? fmt(same, "/", rounds[k].size()).c_str() : "");
      if (csv_file)
        std::fprintf(csv_file, "%s,%s,%d,%llu,%llu,%.6f,%.6f,%.6f,%.4f,%.6f,%.4f,%.4f,%.6f,%d\n", sc.name.c_str(),
                     p.c_str(), st.blocks_rendered, (unsigned long long)st.bytes_read, (unsigned long long)st.samples,
                     time, st.predicted_s, measuredBlocks(st), block_err, st.frame_predicted_s, frame_err, spread,
                     median(round_times[k]), same);
      if (print_blocks && (p == "semi" || st.blocks_rendered <= 16)) printBlocks(st);
    }
    std::printf("\n");
  }

  // Bytes by culling reason, semi-adaptive partition, default 64^3 bricks, a
  // tight budget.
  std::printf("%-22s %7s %7s %7s %8s %9s %13s %13s %7s\n", "scene (64^3 bricks)", "blocks", "empty", "frustum",
              "occluded", "rendered", "bytes read", "contributing", "ratio");
  const auto report = [&](const char* name, const BrickSource& src, RenderSettings s) {
    RenderStats on, off;
    renderOpenCL(src, dev, s, &on);
    s.cull = false;
    renderOpenCL(src, dev, s, &off);
    std::printf("%-22s %7d %7d %7d %8d %9d %13llu %13llu %7.3f   (no culling: %llu bytes)\n", name, on.blocks_total,
                culled(on, "empty"), culled(on, "frustum"), culled(on, "occluded"), on.blocks_rendered,
                (unsigned long long)on.bytes_read, (unsigned long long)on.bytes_contributing,
                double(on.bytes_read) / double(std::max<uint64_t>(1, on.bytes_contributing)),
                (unsigned long long)off.bytes_read);
  };
  {
    RenderSettings s;
    s.width = s.height = 256;
    s.tf = windowTf();
    s.camera = scenes[0].camera;
    s.device_mem = 4u << 20;
    VolumeInfo v;
    v.dims = {n, n, n};
    MemorySource src(sampleField(v, blobs), v, 64, 2);
    report("sparse blobs", src, s);
  }
  {
    VolumeInfo v;
    v.dims = {n, n, n};
    const auto front = [](double x, double y, double z) {
      return x < -0.85 ? 1.0 : 0.5 + 0.3 * std::sin(5 * y) * std::cos(4 * z);
    };
    MemorySource src(sampleField(v, front), v, 64, 2);
    RenderSettings s;
    s.width = s.height = 256;
    s.tf.points = {{0, 0, 0, 0, 0}, {100, 0.3, 0.3, 0.8, 0.2}, {250, 1, 0.5, 0.2, 0.6}, {255, 1, 0.9, 0.7, 1.0}};
    const double c = 0.5 * double(n - 1);
    s.camera.eye = glm::dvec3(-4.0 * n, c, c);
    s.camera.center = glm::dvec3(c, c, c);
    s.camera.up = glm::dvec3(0, 0, 1);
    s.camera.ortho_half_height = c;
    s.device_mem = 4u << 20;
    report("dense front hides back", src, s);
  }
  if (stats_file) std::fclose(stats_file);
  return 0;
}

int main(int argc, char** argv) {
  try {
    return compareMain(argc, argv);
  } catch (const std::exception& e) {  // a missing --real file, a full disk: one line, not an abort
    std::fprintf(stderr, "partition_compare: error: %s\n", e.what());
    return 1;
  }
}
