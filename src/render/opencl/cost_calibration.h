// Measuring the partition's cost model (partition/cost_model.h) on the device
// at hand: a few small renders of synthetic blocks whose rays, samples and
// skipped samples are known, solved for the per-ray, per-sample and
// per-skipped-sample terms; the per-block term from launches alone; upload
// and page-cache read bandwidth from timed copies; disk bandwidth from
// O_DIRECT reads of the store being rendered. Measured once per device,
// kernel and configuration (~0.1-0.3 s) and kept, in the process and on disk
// in the cache root (util/cache_dir.h) under costs/, as the program binaries
// are; delete that folder to measure again.
#pragma once

#include <string>
#include <vector>

#include "cl/device_context.h"
#include "partition/cost_history.h"
#include "partition/cost_model.h"
#include "render/render_stats.h"
#include "render/scene/render_settings.h"

namespace clvr {

/// The cost model of `dev` for renders with `s`'s storage, filter,
/// classification, kernel and mode, of data in memory or (`src` anything but
/// a MemorySource, or null) from files, measured on first use and cached.
CostModel deviceCostModel(DeviceContext& dev, const RenderSettings& s, const BrickSource* src = nullptr);

/// Refines the cached model of `dev` and `s` by one frame's measured blocks
/// (`used`: the model that predicted them; `src`: the source read, for its
/// disk speed). The blocks join the model's history of blocks and the frame
/// its history of frames (cost_history.h): the per-block, per-ray,
/// per-sample and per-skip terms are fitted to the blocks with the probes,
/// the overlap and per-frame terms to the frames (`frame_s`: the frame's
/// wall time, 0 if unknown). Where the partition was the model's own choice
/// (`chosen`; not one forced for comparison), the page-cache, disk and
/// upload terms move too (refinedCostModel), the first frame replacing the
/// probes' figures, later ones making a running mean (refitWeight). The
/// disk cache is rewritten.
/// `read_ahead`: the frame's read-ahead (frameSample).
void refineDeviceCostModel(DeviceContext& dev, const RenderSettings& s, const CostModel& used,
                           const std::vector<BlockTiming>& blocks, const BrickSource* src = nullptr,
                           double frame_s = 0.0, bool chosen = true, const ReadAhead& read_ahead = {});

/// The blocks' casts as the history keeps them: predicted rays, samples and
/// skipped samples, and kernel + composite + host seconds, each of `weight`.
std::vector<CastSample> castSamples(const std::vector<BlockTiming>& blocks, double weight = 1.0);

/// How much a frame moves the byte terms: the running mean's weight for
/// frame `refits` (1 for the first, then 1/(n+1), at least 0.1), times the
/// frame's weight by its predicted work (frameWeight, cost_history.h).
double refitWeight(int refits, const CostModel& used, const std::vector<BlockTiming>& blocks);

/// The most a read from disk is taken to wait before its bytes (a spinning
/// disk's seek and rotation): refinedCostModel gives the rest of a slow
/// read to the bandwidth where its blocks cannot tell the two apart.
constexpr double kMaxReadLatencyS = 0.02;

/// The refinement's arithmetic for the page-cache, disk and upload terms:
/// `current` moved by `weight` (0..1) towards what `blocks` measured against
/// `used`'s predictions; `disk_fit` (if given) receives the disk's seconds
/// per byte the frame measured, 0 when it read nothing from disk. The disk
/// terms are timed by the blocks read mostly from disk. Where they counted
/// their reads, fitDiskTerms gives that figure and read_op_s; where that fit
/// fails, what the reads took over the disk's bandwidth, `used.read_byte_s`,
/// refits read_op_s per read (at most kMaxReadLatencyS, the rest raising
/// the bandwidth's figure), if they add up to one whole read or more.
CostModel refinedCostModel(const CostModel& current, const CostModel& used, const std::vector<BlockTiming>& blocks,
                           double weight, double* disk_fit = nullptr);

/// A frame as the frame terms' fit sees it (cost_history.h): the blocks'
/// measured reads (io_s) and casts (the rest) in cast order, serial and
/// through the ideal pipeline of `read_ahead` (pipelineEnd, each block
/// staging its bytes_uploaded), and `frame_s`, the frame's wall time, of
/// `weight`.
FrameSample frameSample(const std::vector<BlockTiming>& blocks, double frame_s, const ReadAhead& read_ahead,
                        double weight = 1.0);

/// The disk's terms from one frame's blocks read mostly from disk (no fewer
/// bytes from disk than from the page cache): each
/// block's read (io_s less its page-cache bytes at cache_byte_s) as
/// per_read * disk_reads + per_byte * bytes_read, least squares in relative
/// error (per_read >= 0, per_byte > 0). False unless three or more such
/// blocks of different reads and bytes determine them. refinedCostModel
/// uses it before the split into O_DIRECT bandwidth and latency per read:
/// cold reads of scattered bricks, with the kernel's read-ahead and another
/// thread's reads beside them, are neither.
bool fitDiskTerms(const std::vector<BlockTiming>& blocks, double cache_byte_s, double& per_read, double& per_byte);

/// The compute terms alone (block, ray, sample, skip, upload), measured now.
CostModel measureComputeCosts(DeviceContext& dev, const RenderSettings& s);

/// Seconds per byte of reading `path` from disk, bypassing the page cache
/// (O_DIRECT, up to 64 MiB from its start); 0 when O_DIRECT is not possible
/// there (e.g. tmpfs, whose "disk" is memory).
double measureDiskByteSeconds(const std::string& path);
/// measureDiskByteSeconds of `src`'s bricks.bin when it is a store, once per
/// store and process; `fallback` for other sources or where it cannot be
/// measured.
double sourceDiskByteSeconds(const BrickSource& src, double fallback);
/// Seconds per byte of copying from the page cache (pread of a resident file).
double measureCacheByteSeconds();

}  // namespace clvr
