// The partition's cost model: what one block costs to render, in seconds, as
// a sum of terms each measured on the device at hand (render/cost_calibration.h)
//   block_s                        launches, compositing, queue latency
// + rays      * ray_s              rays set up over the block's footprint rectangle
// + samples   * sample_s           samples taken in occupied macro-cells
// + skipped   * skip_s             samples jumped over in empty macro-cells
// + hits      * hit_s              isosurface hits: bisection, gradient, shading (iso mode)
// (the four work terms times the block's spread over the device's threads)
// + bytes_read * read_byte_s       bytes read from disk
// + bytes_cached * cache_byte_s    bytes read from the page cache
// + bytes_uploaded * upload_byte_s bytes copied to the device
// + disk_reads * read_op_s         reads from disk: one a block, its bricks hinted together (latency)
// and the per-view estimate of a block's work that the terms multiply. The
// BSP (bsp.h) chooses its planes and its number of blocks by this cost.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/volume_info.h"
#include "render/scene/camera.h"

namespace clvr {

class BrickSource;

/// Seconds per unit of each kind of work (see the file comment).
struct CostModel {
  double block_s = 1e-4;
  double ray_s = 0.0;
  double sample_s = 0.0;
  double skip_s = 0.0;
  double read_byte_s = 1e-9;
  double cache_byte_s = 1e-9;
  double upload_byte_s = 0.0;
  /// Per read from disk (a run of bricks contiguous in the store's file): the
  /// latency a cold read pays over its bytes (a block of one small brick is
  /// latency, a long run bandwidth).
  double read_op_s = 0.0;
  /// How much of the read-cast overlap a frame gets, 0..1 (pipelinedSeconds):
  /// 1 where reads and casts run on separate hardware, less where the
  /// read-ahead threads and the kernels share the cores. Refitted by frames.
  double overlap = 0.5;
  /// What a frame costs outside its blocks (set-up, culling, the image's
  /// read-back): the same for every partition, so it never decides one.
  double frame_s = 0.0;
  /// Per ray that meets the isosurface in the block (iso mode): the
  /// bisection's CLVR_ISO_STEPS samples, the gradient and the shading, which
  /// the march's samples do not count. Fitted to iso frames' blocks only
  /// (each mode keeps its own model), 0 until they determine it.
  double hit_s = 0.0;
};

/// The work one block does for one view.
struct BlockWork {
  double rays = 0.0;
  double samples = 0.0;  ///< in occupied macro-cells
  double skipped = 0.0;  ///< in empty macro-cells
  double hits = 0.0;     ///< rays that meet the isosurface in the block (iso mode)
  uint64_t bytes_read = 0;    ///< from disk
  uint64_t bytes_cached = 0;  ///< from the page cache
  uint64_t bytes_uploaded = 0;
  double disk_reads = 0.0;    ///< reads from disk: the share of the block's bricks on disk (one read a block)
  /// Its read waits for the block in front to be cast (and tested for
  /// occlusion): the model expects it hidden (reach below kHiddenReach).
  bool gated = false;
  /// How much longer than an even share over the device's threads its
  /// rays, samples, skips and hits take (ViewWork::castSpread; 1: even).
  double spread = 1.0;
};

/// How a device deals a cast's work-groups to its threads, for the spread
/// of a block's work over them. PoCL's CPU device (pthread, 3.x) hands each
/// thread that comes free the next contiguous run of flat group indices,
/// min(32 T, ceil(remaining / T)) of them for T threads (256 T while more
/// than 256 T^2 remain), so a block whose work lies in a few rows of its
/// footprint keeps one thread busy while the others idle (tools/schedule_probe:
/// 144 groups with their work in the first quarter took 1.94x an even share
/// on two threads, the rule 2.00; in the second half 0.97x, the rule 1.00).
/// threads <= 1: not modelled (one thread, or a GPU, whose compute units
/// take groups one at a time).
struct CastSchedule {
  int threads = 0;
  int group_pixels = 8;  ///< a work-group's edge in pixels
};

/// The cast's time over an even share, total / T, when `threads` take the
/// groups of `group_work` (seconds each, in flat index order) by
/// CastSchedule's rule, each thread that comes free taking the next run:
/// 1 for no work or one thread.
double scheduledSpread(const std::vector<double>& group_work, int threads);

/// Below this much light reaching any of its bricks (ViewWork::reach), a
/// block is expected hidden: in composite mode its read waits for an
/// occlusion test rather than being read ahead.
constexpr double kHiddenReach = 0.05;

/// The model as JSON (--stats' cost.model, the calibration cache) and back;
/// costModelFromJson throws nlohmann::json's exceptions on a missing term.
nlohmann::json costModelJson(const CostModel& c);
CostModel costModelFromJson(const nlohmann::json& j);

/// The model's time for `w`: readSeconds + castSeconds.
double predictSeconds(const CostModel& c, const BlockWork& w);
/// What the read-ahead threads do for `w`: disk and page-cache bytes, read latency.
double readSeconds(const CostModel& c, const BlockWork& w);
/// What the cast loop and the device do for `w`: the block term, rays,
/// samples, skips and hits (times w.spread) and the upload.
double castSeconds(const CostModel& c, const BlockWork& w);

/// The renderer's read-ahead (render/opencl/prefetcher.h) as the frame's
/// pipeline below prices it.
struct ReadAhead {
  int threads = 1;       ///< readAheadThreads
  uint64_t staging = 0;  ///< the arena's bytes (stagingBytes; 0: unbounded)
};

/// The read-ahead threads for a frame whose blocks the model expects to
/// take `reads_s` in all to read (readSeconds) and `casts_s` to cast
/// (castSeconds): two beside a GPU; beside a CPU device, whose casts run on
/// the same cores, one while the casts outweigh the reads and two where the
/// reads do (the casts then leave cores idle, and a second thread copies
/// beside the first). On PoCL's CPU device (2 cores, 2026-12-23, side by
/// side), frames the casts bound took 13-18% less time in core with one
/// thread than with two (geometric means over 18 partitions and scenes; 40%
/// less for 340 blocks of 32^3) and 2% less cold out of core, where the disk
/// is one queue that the hints keep busy and two threads' reads queued
/// behind each other's, so that a block's measured read was mostly its
/// wait (the semi-adaptive blocks' median error: 32/32/17/39% with two
/// threads, 23/24/18/23% with one). A frame of 1024^3 in 8 blocks of 128 MB,
/// its assembly 2-4 s against 1 s of kernels, took 2.85 s with two threads
/// against 3.09 s with one (warm page cache, medians of 5 alternating runs).
int readAheadThreads(bool cpu_device, double reads_s, double casts_s);
/// readAheadThreads for blocks of `works`, priced by `c`.
int readAheadThreads(bool cpu_device, const CostModel& c, const std::vector<BlockWork>& works);

/// The read-ahead's depth at most, in blocks of the largest size.
constexpr uint64_t kMaxStagedBlocks = 8;
/// The bytes the renderer stages blocks in (its read-ahead arena) for
/// blocks of at most `largest` bytes within `host_mem`: half of it, at most
/// kMaxStagedBlocks largest blocks, and at least one.
uint64_t stagingBytes(uint64_t host_mem, uint64_t largest);

/// The end of a pipeline of blocks in cast order (read and cast seconds
/// each): `readers` threads read blocks in order, each taking the next block
/// when it is free, while the device casts earlier ones; a block is cast
/// once it is read and the block before it is cast:
///   R_i = (the earliest a reader is free) + read_i,   C_i = max(C_{i-1}, R_i) + cast_i.
/// A gated block (`gated[i]`, when given) starts its read no earlier than
/// C_{i-1}: it waits for the occlusion test after the block in front. With
/// `staged` (each block's bytes in the read-ahead's arena) and `capacity`
/// (the arena's bytes; 0: unbounded), block i is read once it fits behind
/// the blocks still held: the blocks before j give their bytes back as
/// their casts start (their uploads have run), so with j the first block
/// of j..i whose bytes fit, its read starts no earlier than
/// S_{j-1} = max(C_{j-2}, R_{j-1}).
double pipelineEnd(const std::vector<double>& reads, const std::vector<double>& casts, int readers,
                   const std::vector<uint8_t>* gated = nullptr, const std::vector<double>* staged = nullptr,
                   double capacity = 0.0);

/// A frame's time for blocks in cast order, as the renderer runs them:
/// ideal = pipelineEnd over the blocks' readSeconds and castSeconds with
/// the read-ahead's threads as readers,
/// and of the overlap (serial - ideal, serial = the sum of predictSeconds)
/// the frame gets the share c.overlap:
///   frame = frame_s + serial - overlap * (serial - ideal).
/// A block's read hides behind the casts in front of it, so blocks of
/// similar size overlap well and one large block after small ones does not.
/// Each block stages its bytes_uploaded in the read-ahead's arena (pipelineEnd).
double pipelinedSeconds(const CostModel& c, const std::vector<BlockWork>& in_cast_order, const ReadAhead& read_ahead);
/// The serial and ideal (fully overlapped) frame of pipelinedSeconds.
void frameBounds(const CostModel& c, const std::vector<BlockWork>& in_cast_order, const ReadAhead& read_ahead,
                 double* serial, double* ideal);

/// What stops rays early, for the sample estimate: each brick's mean
/// extinction (per world unit, by brick index: the transfer function's
/// -ln(1 - a) / unit_distance averaged over its macro-cells' value ranges)
/// and the optical depth at which early ray termination stops a ray
/// (-ln(1 - terminationOpacity)); in iso mode, the isosurface's hits.
struct Attenuation {
  std::vector<float> extinction;
  double stop_depth = 0.0;
  /// Iso mode (empty otherwise): each brick's shares of macro-cells wholly
  /// above and wholly below the isovalue (the rest may hold it, and
  /// `extinction` prices their hits). The interpolant is continuous along a
  /// ray, so a ray that meets a cell on the other side of the value from the
  /// brick it is to reach has crossed the surface first: a brick in front
  /// whose share f of cells lies on that side adds -ln(1 - f) per
  /// `cell_chord` of depth, and a wall on the other side hides the brick
  /// outright. Iso rays survive as exp(-depth) (each cell a chance of a hit,
  /// Beer-Lambert) rather than stopping at stop_depth.
  std::vector<float> above, below;
  double cell_chord = 1.0;  ///< a macro-cell's mean chord, world units
  /// The bricks whose blocks this frame casts (an MPI rank's region; empty:
  /// all): what lies outside is another rank's to composite, and stops no
  /// ray of this frame.
  Box3 region;
};
/// The depth past which an iso ray is taken as stopped (e^-30 of the rays).
constexpr double kIsoOpaqueDepth = 30.0;

/// Per-brick sample estimates for one view, summed over boxes of bricks in
/// O(1) by 3D prefix sums. A brick's samples are its owned world volume over
/// (step * the world area one pixel covers at the brick's centre depth),
/// times the fraction of its footprint rectangle that lies on screen; that
/// is exact for parallel projection in the continuum limit, and first-order
/// in the depth variation across a brick for perspective. `occupied[i]`
/// (0..1, the fraction of brick i's macro-cells the transfer function keeps)
/// splits them into taken and skipped samples. `on_disk[i]` (0..1, empty:
/// all 0) is the fraction of brick i's bytes not in the page cache. With an
/// `attenuation`, a brick's samples are scaled by the share of its depth
/// that rays still travel: rays reach it through the optical depth of the
/// bricks between it and the eye (marched at half a brick), and stop where
/// that depth plus its own passes stop_depth (a mean-field estimate: early
/// termination is what makes dense scenes take fewer samples than they hold).
class ViewWork {
 public:
  ViewWork(const BrickSource& src, const ResolvedCamera& cam, double step, const std::vector<float>& occupied,
           const std::vector<float>& on_disk = {}, const Attenuation* attenuation = nullptr);

  /// Rays of a block owning the bricks in `bricks` (its footprint rectangle's pixels).
  double rays(const Box3& bricks) const;
  /// Samples taken / skipped by a block owning the bricks in `bricks`.
  double samples(const Box3& bricks) const { return sum(taken_, bricks); }
  double skipped(const Box3& bricks) const { return sum(skipped_, bricks); }
  /// Rays expected to meet the isosurface in the bricks in `bricks` (iso
  /// mode's attenuation; 0 otherwise): a brick's hits are the rays through
  /// it (its samples x step / its mean chord) times the light that reaches
  /// it less the light that reaches the brick behind it (past the volume:
  /// its own exp(-extinction x chord)), so a brick in front of a wall of the
  /// other side takes every arriving ray's hit. Additive over bricks, as a
  /// ray hits once.
  double hits(const Box3& bricks) const { return sum(hits_, bricks); }
  /// Bytes of the bricks in `bricks` (ghosts included) on disk, and in the page cache.
  double diskBytes(const Box3& bricks) const { return sum(disk_, bricks); }
  double cachedBytes(const Box3& bricks) const { return sum(cached_, bricks); }
  /// Bricks in `bricks` with any bytes on disk.
  double diskReads(const Box3& bricks) const { return sum(reads_, bricks); }
  /// The most light that reaches any brick of `bricks` from the eye:
  /// exp(-optical depth in front) by the attenuation's march, 0 where rays
  /// stop before the brick (1 without attenuation). Near 0, the mean field
  /// expects what lies in front to hide the block. O(bricks in the box).
  double reach(const Box3& bricks) const;
  /// The spread of a block's cast over the threads of `schedule`
  /// (scheduledSpread): each brick's taken, skipped and hit work priced by
  /// `c` and spread evenly over the part of its footprint inside the
  /// block's, each pixel of the block's footprint one ray, summed per
  /// work-group. 1 where the schedule is not modelled. O(bricks in the box
  /// x the groups each covers).
  double castSpread(const Box3& bricks, const CostModel& c, const CastSchedule& schedule) const;
  /// Whether the estimate includes early termination (an Attenuation was given).
  bool attenuated() const { return attenuated_; }
  const ResolvedCamera& camera() const { return cam_; }

 private:
  double sum(const std::vector<double>& prefix, const Box3& b) const;
  const BrickSource& src_;
  ResolvedCamera cam_;
  Index3 grid_;
  std::vector<double> taken_, skipped_, hits_, disk_, cached_, reads_;  ///< (gx+1)(gy+1)(gz+1) prefix sums
  std::vector<float> arrive_;  ///< per brick: see reach()
  bool attenuated_ = false;
};

/// The world box [lo, hi] of the samples a block of `bricks` owns (the upper
/// volume face included, as the owning rule says).
void ownedWorldBox(const BrickSource& src, const Box3& bricks, glm::dvec3& lo, glm::dvec3& hi);

}  // namespace clvr
