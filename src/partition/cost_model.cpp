// The cost model's arithmetic and its per-view work estimates.
#include "partition/cost_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "render/opencl/footprint.h"
#include "store/brick_source.h"
#include "util/error.h"

namespace clvr {

double readSeconds(const CostModel& c, const BlockWork& w) {
  return double(w.bytes_read) * c.read_byte_s + double(w.bytes_cached) * c.cache_byte_s + w.disk_reads * c.read_op_s;
}

double castSeconds(const CostModel& c, const BlockWork& w) {
  const double work = w.rays * c.ray_s + w.samples * c.sample_s + w.skipped * c.skip_s + w.hits * c.hit_s;
  return c.block_s + w.spread * work + double(w.bytes_uploaded) * c.upload_byte_s;
}

double scheduledSpread(const std::vector<double>& group_work, int threads) {
  if (threads <= 1 || group_work.empty()) return 1.0;
  std::vector<double> prefix(group_work.size() + 1, 0.0);
  for (size_t i = 0; i < group_work.size(); ++i) prefix[i + 1] = prefix[i] + group_work[i];
  const double total = prefix.back();
  if (!(total > 0.0)) return 1.0;
  const size_t t = size_t(threads);
  std::vector<double> busy(t, 0.0);  // when each thread comes free
  size_t dealt = 0;
  while (dealt < group_work.size()) {
    const size_t remaining = group_work.size() - dealt;
    const size_t limit = remaining <= 256 * t * t ? 32 * t : 256 * t;
    const size_t run = std::min(limit, (remaining + t - 1) / t);
    double& free = *std::min_element(busy.begin(), busy.end());
    free += prefix[dealt + run] - prefix[dealt];
    dealt += run;
  }
  return std::max(1.0, *std::max_element(busy.begin(), busy.end()) * double(threads) / total);
}

double predictSeconds(const CostModel& c, const BlockWork& w) { return readSeconds(c, w) + castSeconds(c, w); }

int readAheadThreads(bool cpu_device, double reads_s, double casts_s) {
  return !cpu_device || reads_s > casts_s ? 2 : 1;
}

int readAheadThreads(bool cpu_device, const CostModel& c, const std::vector<BlockWork>& works) {
  double reads = 0.0, casts = 0.0;
  for (const BlockWork& w : works) reads += readSeconds(c, w), casts += castSeconds(c, w);
  return readAheadThreads(cpu_device, reads, casts);
}

uint64_t stagingBytes(uint64_t host_mem, uint64_t largest) {
  return std::max(std::min(host_mem / 2, kMaxStagedBlocks * largest), std::max<uint64_t>(largest, 1));
}

double pipelineEnd(const std::vector<double>& reads, const std::vector<double>& casts, int readers,
                   const std::vector<uint8_t>* gated, const std::vector<double>* staged, double capacity) {
  std::vector<double> free(size_t(std::max(readers, 1)), 0.0);  // when each reader is next free
  std::vector<double> cast_start(reads.size(), 0.0);
  const bool bounded = staged && capacity > 0.0;
  double cast = 0.0, held = 0.0;  // held: the bytes of blocks first..i-1
  size_t first = 0;               // the oldest block whose bytes are held
  for (size_t i = 0; i < reads.size(); ++i) {
    double& reader = *std::min_element(free.begin(), free.end());
    if (gated && (*gated)[i]) reader = std::max(reader, cast);  // the test after the block in front
    if (bounded) {
      const double bytes = (*staged)[i];
      while (first < i && held + bytes > capacity) held -= (*staged)[first++];
      if (first > 0) reader = std::max(reader, cast_start[first - 1]);  // when block first - 1 gave its bytes back
      held += bytes;
    }
    reader += reads[i];
    cast_start[i] = std::max(cast, reader);
    cast = cast_start[i] + casts[i];
  }
  return cast;
}

void frameBounds(const CostModel& c, const std::vector<BlockWork>& in_cast_order, const ReadAhead& read_ahead,
                 double* serial, double* ideal) {
  std::vector<double> reads, casts, staged;
  std::vector<uint8_t> gated;
  double sum = 0.0;
  for (const BlockWork& w : in_cast_order) {
    reads.push_back(readSeconds(c, w));
    casts.push_back(castSeconds(c, w));
    staged.push_back(double(w.bytes_uploaded));
    gated.push_back(w.gated ? 1 : 0);
    sum += reads.back() + casts.back();
  }
  *serial = sum;
  *ideal = pipelineEnd(reads, casts, read_ahead.threads, &gated, &staged, double(read_ahead.staging));
}

double pipelinedSeconds(const CostModel& c, const std::vector<BlockWork>& in_cast_order, const ReadAhead& read_ahead) {
  double serial = 0.0, ideal = 0.0;
  frameBounds(c, in_cast_order, read_ahead, &serial, &ideal);
  return c.frame_s + serial - std::clamp(c.overlap, 0.0, 1.0) * (serial - ideal);
}

nlohmann::json costModelJson(const CostModel& c) {
  return {{"block_s", c.block_s},         {"ray_s", c.ray_s},           {"sample_s", c.sample_s},
          {"skip_s", c.skip_s},           {"hit_s", c.hit_s},           {"read_byte_s", c.read_byte_s},
          {"cache_byte_s", c.cache_byte_s},
          {"upload_byte_s", c.upload_byte_s}, {"read_op_s", c.read_op_s}, {"overlap", c.overlap}, {"frame_s", c.frame_s}};
}

CostModel costModelFromJson(const nlohmann::json& j) {
  // hit_s, read_op_s, overlap and frame_s came later: models cached before them have none.
  CostModel c;
  c.block_s = j.at("block_s"), c.ray_s = j.at("ray_s"), c.sample_s = j.at("sample_s"), c.skip_s = j.at("skip_s");
  c.hit_s = j.value("hit_s", 0.0);
  c.read_byte_s = j.at("read_byte_s"), c.cache_byte_s = j.at("cache_byte_s"), c.upload_byte_s = j.at("upload_byte_s");
  c.read_op_s = j.value("read_op_s", 0.0), c.overlap = j.value("overlap", 0.5), c.frame_s = j.value("frame_s", 0.0);
  return c;
}

void ownedWorldBox(const BrickSource& src, const Box3& bricks, glm::dvec3& lo, glm::dvec3& hi) {
  const VolumeInfo& v = src.info();
  const int64_t b = src.brickSize();
  for (int a = 0; a < 3; ++a) {
    // Owned samples: [lo, hi) in voxels, the volume's last sample closing the upper face.
    const int64_t l = bricks.lo[a] * b, h = std::min(v.dims[a] - 1, bricks.hi[a] * b);
    lo[a] = v.origin[a] + double(l) * v.spacing[a];
    hi[a] = v.origin[a] + double(std::max(l, h)) * v.spacing[a];
  }
}

namespace {

/// The fraction of rectangle r (pixel extents, i.e. centres +-0.5) on screen.
double onScreenFraction(const ProjectedRect& r, int W, int H) {
  const double w = r.x1 - r.x0 + 1.0, h = r.y1 - r.y0 + 1.0;
  const double cw = std::min(r.x1 + 0.5, W - 0.5) - std::max(r.x0 - 0.5, -0.5);
  const double ch = std::min(r.y1 + 0.5, H - 0.5) - std::max(r.y0 - 0.5, -0.5);
  if (cw <= 0.0 || ch <= 0.0) return 0.0;
  return std::min(1.0, (cw * ch) / (w * h));
}

/// Samples a view takes in the world box [lo, hi] (see ViewWork).
double boxSamples(const ResolvedCamera& cam, double step, const glm::dvec3& lo, const glm::dvec3& hi) {
  const glm::dvec3 e = hi - lo;
  const double volume = e.x * e.y * e.z;
  if (!(volume > 0.0)) return 0.0;
  const ProjectedRect r = projectBox(cam, lo, hi);
  if (!r.visible) return 0.0;
  double pixel = 2.0 * cam.ortho_half_height / cam.height;  // world edge of one pixel's ray tube
  if (!cam.ortho()) {
    // At the centre's depth; a box reaching behind the eye is taken at a
    // quarter of its diagonal, where most of its visible part lies.
    const double z = std::max(glm::dot(0.5 * (lo + hi) - cam.eye, cam.forward), 0.25 * glm::length(e));
    pixel = 2.0 * z * cam.tan_half_fov / cam.height;
  }
  const double all = volume / (step * pixel * pixel);
  return r.inside ? std::min(all, double(cam.width) * cam.height * glm::length(e) / step)
                  : all * onScreenFraction(r, cam.width, cam.height);
}

bool inBox(const Box3& b, const Index3& c) {
  for (int a = 0; a < 3; ++a)
    if (c[a] < b.lo[a] || c[a] >= b.hi[a]) return false;
  return true;
}

/// The mean chord of a box of extents `e`, 4 V / S (Cauchy): the depth a
/// random ray travels in it.
double meanChord(const glm::dvec3& e) { return 4.0 * e.x * e.y * e.z / (2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)); }

/// The brick holding world point `p`, or nothing where `p` lies outside
/// the volume's box: the step of the marches from a brick towards the eye
/// (aliveFraction) and away from it (brickBehind).
std::optional<Index3> brickAt(const BrickSource& src, const glm::dvec3& p) {
  const VolumeInfo& v = src.info();
  const Index3 g = src.brickGrid();
  Index3 c;
  for (int a = 0; a < 3; ++a) {
    const double top = v.origin[a] + double(v.dims[a] - 1) * v.spacing[a];
    if (p[a] < v.origin[a] || p[a] > top) return std::nullopt;
    c[a] = std::clamp<int64_t>(int64_t((p[a] - v.origin[a]) / v.spacing[a]) / src.brickSize(), 0, g[a] - 1);
  }
  return c;
}

/// The share of brick `i`'s samples that rays take before they stop (see
/// ViewWork): 1 without attenuation.
/// `front` receives the optical depth between the brick and the eye (at
/// least stop_depth where rays stop before it).
double aliveFraction(const BrickSource& src, const ResolvedCamera& cam, const Attenuation& att, const Index3& bi,
                     double* front) {
  *front = 0.0;
  const VolumeInfo& v = src.info();
  const int64_t i = src.brickIndex(bi);
  glm::dvec3 lo, hi;
  ownedWorldBox(src, Box3{bi, {bi[0] + 1, bi[1] + 1, bi[2] + 1}}, lo, hi);
  const glm::dvec3 e = glm::max(hi - lo, glm::dvec3(1e-12));
  const double own_sigma = att.extinction[size_t(i)];
  // Iso mode: the side of the value the brick's cells mostly lie on (0:
  // neither), which a ray reaching them has not left.
  const bool iso = !att.above.empty();
  const int side = !iso                                        ? 0
                   : att.above[size_t(i)] > att.below[size_t(i)] ? 1
                   : att.below[size_t(i)] > att.above[size_t(i)] ? -1
                                                                 : 0;
  const double chord = meanChord(e);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  glm::dvec3 to_eye = cam.ortho() ? -cam.forward : cam.eye - centre;
  const double eye_distance = cam.ortho() ? std::numeric_limits<double>::infinity() : glm::length(to_eye);
  if (!(eye_distance > 0.0)) return 1.0;
  to_eye = glm::normalize(to_eye);
  const double brick_world = double(src.brickSize()) * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
  const double h = 0.5 * brick_world;
  double depth = 0.0;
  for (double t = 0.5 * h; t < eye_distance; t += h) {
    const std::optional<Index3> at = brickAt(src, centre + t * to_eye);
    if (!at) break;  // left the box: nothing more in front
    const Index3 c = *at;
    if (c == bi) continue;
    if (!att.region.empty() && !inBox(att.region, c)) break;  // another rank's region: nothing in front of ours
    const size_t ci = size_t(src.brickIndex(c));
    double sigma = double(att.extinction[ci]);
    if (side != 0) {
      const double other = side > 0 ? att.below[ci] : att.above[ci];
      sigma += -std::log(std::max(1.0 - other, 1e-12)) / att.cell_chord;
    }
    depth += sigma * h;
    *front = depth;
    if (depth >= att.stop_depth || (iso && depth >= kIsoOpaqueDepth)) return 0.0;
  }
  if (iso) {
    // The mean of exp(-sigma x) over the brick's chord, behind exp(-depth).
    const double x = own_sigma * chord;
    return std::exp(-depth) * (x > 1e-9 ? -std::expm1(-x) / x : 1.0);
  }
  if (!(own_sigma > 0.0)) return 1.0;
  return std::clamp((att.stop_depth - depth) / (own_sigma * chord), 0.0, 1.0);
}

/// The brick behind brick `bi` seen from the camera (the first other brick
/// along the ray from the eye through its centre), or -1 where that ray
/// leaves the volume (or an MPI rank's `region`) first.
int64_t brickBehind(const BrickSource& src, const ResolvedCamera& cam, const Index3& bi, const Box3& region) {
  const VolumeInfo& v = src.info();
  glm::dvec3 lo, hi;
  ownedWorldBox(src, Box3{bi, {bi[0] + 1, bi[1] + 1, bi[2] + 1}}, lo, hi);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const glm::dvec3 away = cam.ortho() ? cam.forward : centre - cam.eye;
  if (!(glm::length(away) > 0.0)) return -1;
  const glm::dvec3 dir = glm::normalize(away);
  const double h = 0.5 * double(src.brickSize()) * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
  for (double t = h; t < 4.0 * double(src.brickSize()) * glm::length(v.spacing); t += h) {
    const std::optional<Index3> at = brickAt(src, centre + t * dir);
    if (!at) return -1;
    const Index3 c = *at;
    if (c == bi) continue;
    if (!region.empty() && !inBox(region, c)) return -1;
    return src.brickIndex(c);
  }
  return -1;
}

}  // namespace

ViewWork::ViewWork(const BrickSource& src, const ResolvedCamera& cam, double step, const std::vector<float>& occupied,
                   const std::vector<float>& on_disk, const Attenuation* attenuation)
    : src_(src), cam_(cam), grid_(src.brickGrid()), attenuated_(attenuation != nullptr) {
  const Index3 g = grid_;
  const size_t bricks = size_t(g[0] * g[1] * g[2]);
  CLVR_CHECK(occupied.empty() || occupied.size() == bricks);
  CLVR_CHECK(!attenuation || attenuation->extinction.size() == bricks);
  CLVR_CHECK(on_disk.empty() || on_disk.size() == bricks);
  const bool iso = attenuation && !attenuation->above.empty();
  arrive_.assign(bricks, 1.0f);
  // Each brick's own figures first (iso hits need the light that reaches
  // the brick behind), then their prefix sums.
  std::vector<std::array<double, 6>> own(bricks);  // taken, skipped, hits, disk, cached, reads
  std::vector<double> rays(bricks, 0.0);           // iso: through the brick, samples x step / mean chord
  std::vector<double> chords(bricks, 0.0);         // iso: the brick's mean chord
  for (int64_t z = 0; z < g[2]; ++z)
    for (int64_t y = 0; y < g[1]; ++y)
      for (int64_t x = 0; x < g[0]; ++x) {
        const Box3 b{{x, y, z}, {x + 1, y + 1, z + 1}};
        glm::dvec3 lo, hi;
        ownedWorldBox(src, b, lo, hi);
        const size_t i = size_t(src.brickIndex(b.lo));
        double front = 0.0;
        const double all = boxSamples(cam, step, lo, hi);
        const double s = all * (attenuation ? aliveFraction(src, cam, *attenuation, b.lo, &front) : 1.0);
        arrive_[i] = attenuation && front < attenuation->stop_depth ? float(std::exp(-front)) : attenuation ? 0.0f : 1.0f;
        if (iso) {
          chords[i] = meanChord(glm::max(hi - lo, glm::dvec3(1e-12)));
          rays[i] = all * step / chords[i];
        }
        const double f = occupied.empty() ? 1.0 : double(occupied[i]);
        // A constant brick is filled, never read (cache/block_assembly.h).
        const BrickInfo& info = src.brick(int64_t(i));
        const double bytes = isConstantBrick(info, src.info().dtype) ? 0.0 : double(info.bytes);
        const double d = on_disk.empty() ? 0.0 : double(on_disk[i]);
        own[i] = {s * f, s * (1.0 - f), 0.0, bytes * d, bytes * (1.0 - d), d > 0.0 && bytes > 0.0 ? 1.0 : 0.0};
      }
  if (iso) {
    // A ray hits the surface in a brick when light reaches the brick but not
    // the one behind it: a wall of cells on the other side of the value
    // (brickIsoSides) or the brick's own cells that may hold it.
    for (int64_t z = 0; z < g[2]; ++z)
      for (int64_t y = 0; y < g[1]; ++y)
        for (int64_t x = 0; x < g[0]; ++x) {
          const size_t i = size_t(src.brickIndex({x, y, z}));
          if (!(rays[i] > 0.0) || !(arrive_[i] > 0.0f)) continue;
          const int64_t j = brickBehind(src, cam, {x, y, z}, attenuation->region);
          const double behind =
              j >= 0 ? double(arrive_[size_t(j)])
                     : double(arrive_[i]) * std::exp(-double(attenuation->extinction[i]) * chords[i]);
          own[i][2] = rays[i] * std::max(0.0, double(arrive_[i]) - behind);
        }
  }
  const size_t n = size_t((g[0] + 1) * (g[1] + 1) * (g[2] + 1));
  std::vector<double>* sums[6] = {&taken_, &skipped_, &hits_, &disk_, &cached_, &reads_};
  for (auto* p : sums) p->assign(n, 0.0);
  const auto at = [&](std::vector<double>& p, int64_t x, int64_t y, int64_t z) -> double& {
    return p[size_t((z * (g[1] + 1) + y) * (g[0] + 1) + x)];
  };
  for (int64_t z = 1; z <= g[2]; ++z)
    for (int64_t y = 1; y <= g[1]; ++y)
      for (int64_t x = 1; x <= g[0]; ++x) {
        const size_t i = size_t(src.brickIndex({x - 1, y - 1, z - 1}));
        for (int k = 0; k < 6; ++k) {
          std::vector<double>& p = *sums[k];
          at(p, x, y, z) = own[i][size_t(k)] + at(p, x - 1, y, z) + at(p, x, y - 1, z) + at(p, x, y, z - 1) -
                           at(p, x - 1, y - 1, z) - at(p, x - 1, y, z - 1) - at(p, x, y - 1, z - 1) +
                           at(p, x - 1, y - 1, z - 1);
        }
      }
}

double ViewWork::sum(const std::vector<double>& p, const Box3& b) const {
  const auto at = [&](int64_t x, int64_t y, int64_t z) {
    return p[size_t((z * (grid_[1] + 1) + y) * (grid_[0] + 1) + x)];
  };
  const auto& l = b.lo;
  const auto& h = b.hi;
  return at(h[0], h[1], h[2]) - at(l[0], h[1], h[2]) - at(h[0], l[1], h[2]) - at(h[0], h[1], l[2]) +
         at(l[0], l[1], h[2]) + at(l[0], h[1], l[2]) + at(h[0], l[1], l[2]) - at(l[0], l[1], l[2]);
}

double ViewWork::reach(const Box3& bricks) const {
  float most = 0.0f;
  for (int64_t z = bricks.lo[2]; z < bricks.hi[2]; ++z)
    for (int64_t y = bricks.lo[1]; y < bricks.hi[1]; ++y)
      for (int64_t x = bricks.lo[0]; x < bricks.hi[0]; ++x)
        most = std::max(most, arrive_[size_t(src_.brickIndex({x, y, z}))]);
  return double(most);
}

double ViewWork::castSpread(const Box3& bricks, const CostModel& c, const CastSchedule& schedule) const {
  if (schedule.threads <= 1 || schedule.group_pixels <= 0) return 1.0;
  glm::dvec3 lo, hi;
  ownedWorldBox(src_, bricks, lo, hi);
  const Footprint f = blockFootprint(cam_, lo, hi);
  if (f.w <= 0 || f.h <= 0) return 1.0;
  const int g = schedule.group_pixels;
  const int gx = (f.w + g - 1) / g, gy = (f.h + g - 1) / g;
  std::vector<double> work(size_t(gx) * size_t(gy), 0.0);
  // The pixels of [x0, x1) x [y0, y1) (footprint coordinates) in each group,
  // times `per_pixel`, added to the groups' work.
  const auto spreadOver = [&](int x0, int x1, int y0, int y1, double per_pixel) {
    for (int ty = y0 / g; ty * g < y1; ++ty) {
      const int rows = std::min(y1, (ty + 1) * g) - std::max(y0, ty * g);
      for (int tx = x0 / g; tx * g < x1; ++tx) {
        const int cols = std::min(x1, (tx + 1) * g) - std::max(x0, tx * g);
        work[size_t(ty) * size_t(gx) + size_t(tx)] += per_pixel * double(rows * cols);
      }
    }
  };
  spreadOver(0, f.w, 0, f.h, c.ray_s);
  for (int64_t z = bricks.lo[2]; z < bricks.hi[2]; ++z)
    for (int64_t y = bricks.lo[1]; y < bricks.hi[1]; ++y)
      for (int64_t x = bricks.lo[0]; x < bricks.hi[0]; ++x) {
        const Box3 b{{x, y, z}, {x + 1, y + 1, z + 1}};
        const double seconds = sum(taken_, b) * c.sample_s + sum(skipped_, b) * c.skip_s + sum(hits_, b) * c.hit_s;
        if (!(seconds > 0.0)) continue;
        glm::dvec3 blo, bhi;
        ownedWorldBox(src_, b, blo, bhi);
        const Footprint bf = blockFootprint(cam_, blo, bhi);
        const int x0 = std::max(bf.x0, f.x0) - f.x0, x1 = std::min(bf.x0 + bf.w, f.x0 + f.w) - f.x0;
        const int y0 = std::max(bf.y0, f.y0) - f.y0, y1 = std::min(bf.y0 + bf.h, f.y0 + f.h) - f.y0;
        if (x1 <= x0 || y1 <= y0) continue;
        spreadOver(x0, x1, y0, y1, seconds / (double(x1 - x0) * double(y1 - y0)));
      }
  return scheduledSpread(work, schedule.threads);
}

double ViewWork::rays(const Box3& bricks) const {
  glm::dvec3 lo, hi;
  ownedWorldBox(src_, bricks, lo, hi);
  const Footprint f = blockFootprint(cam_, lo, hi);
  return double(f.w) * double(f.h);
}

}  // namespace clvr
