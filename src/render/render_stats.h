// What a render measured, written by --stats as one JSON object with the
// keys CONVENTIONS.md names ("Outputs of clvr render").
#pragma once

#include <cstdint>
#include <array>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace clvr {

/// One rendered block: what the cost model predicted and what it measured.
struct BlockTiming {
  int leaf = 0;
  double predicted_s = 0.0;  ///< the model's total (compute, read, upload)
  double measured_s = 0.0;   ///< kernel + composite (device events) + io + upload + host of this block
  double host_s = 0.0;       ///< the cast loop's own time on the block (staging hand-over, enqueues)
  double kernel_s = 0.0, composite_s = 0.0, io_s = 0.0, upload_s = 0.0;
  double read_from_s = 0.0, read_to_s = 0.0;  ///< when its bricks were read and copied, from the frame's start (0, 0: resident)
  double hinted_at_s = 0.0;  ///< when its bricks were hinted to the source (the read before it, or its own read's start)
  double rays = 0.0, samples = 0.0, skipped = 0.0, hits = 0.0;  ///< predicted work (hits: iso mode)
  double spread = 1.0;  ///< predicted spread of that work over the device's threads (BlockWork::spread)
  /// The samples the kernel counted for the block (its own counters; each
  /// of the CLVR_LEAF_COUNTERS wraps past 2^32, some 17 G samples a block).
  uint64_t samples_taken = 0;
  uint64_t bytes_read = 0, bytes_cached = 0, bytes_uploaded = 0;  ///< predicted bytes (0 when resident)
  double disk_reads = 0.0;  ///< predicted reads from disk: the share of its bricks on disk (0 when resident)
  uint64_t bytes = 0;
};

struct RenderStats {
  double total_s = 0, io_s = 0, upload_s = 0, kernel_s = 0, composite_s = 0, partition_s = 0;
  double assemble_s = 0, cells_s = 0;  ///< read-ahead threads: blocks assembled (reads included), macro-cells made
  double fetch_wait_s = 0;  ///< the cast loop waiting for the read-ahead (the device may starve meanwhile)
  double setup_s = 0;  ///< one-time set-up in the frame (the ray-casting program loaded: a renderer's first frame), outside the blocks' times and the model's refit
  uint64_t bytes_read = 0;
  int64_t bricks_filled = 0;         ///< bricks holding one value, written from their range instead of read
  uint64_t bytes_uploaded = 0;       ///< block bytes written to the device
  int blocks_total = 0;
  int blocks_rendered = 0;
  int blocks_contributing = 0;       ///< rendered blocks that gave some pixel opacity
  int blocks_ungated = 0;            ///< blocks in front could hide them, but the model expects rays to reach them: read without waiting for an occlusion test
  uint64_t bytes_contributing = 0;   ///< data bytes (with ghosts) of those blocks
  std::map<std::string, int> blocks_culled;  ///< by reason: "empty", "frustum", "occluded"
  std::map<int, int> blocks_by_lod;
  std::vector<std::string> warnings;  ///< what a render left out and why (e.g. corrupt bricks)  ///< rendered blocks per pyramid level
  uint64_t device_mem_peak = 0;
  uint64_t device_mem_limit = 0;
  uint64_t host_mem_peak = 0;
  uint64_t samples = 0;
  std::string device;
  std::string storage;
  std::string kernel;  ///< the ray caster used: "cpu" or "gpu" (empty for the reference)
  int slots = 0;
  std::vector<std::array<int64_t, 3>> block_sizes;  ///< data-box voxels of every leaf
  std::string input_mode;            ///< input.mode: store, memory, cached-store or in-place (input_source.h)
  uint64_t input_bytes_decoded = 0;  ///< input.bytes_decoded: bytes read or decompressed from the input file
  std::vector<BlockTiming> block_times;             ///< every rendered block, in render order
  nlohmann::json cost_model;                        ///< the terms the partition used
  double predicted_s = 0.0;                         ///< sum of the rendered blocks' predictions
  double frame_predicted_s = 0.0;  ///< pipelinedSeconds of the rendered blocks in cast order: the frame's prediction
  int read_threads = 0;            ///< the read-ahead's threads in the frame (readAheadThreads; a sequence: the most)

  nlohmann::json toJson() const;
};

/// The stats of a sequence as one object: the keys of RenderStats::toJson
/// summed over the frames (times, bytes, samples, block counts; peaks are
/// the largest), and `frames`, each frame's own object.
nlohmann::json sequenceJson(const std::vector<RenderStats>& frames);

}  // namespace clvr
