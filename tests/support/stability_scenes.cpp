// The stability scenes (stability_scenes.h).
#include "support/stability_scenes.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "io/procedural.h"
#include "support/scenes.h"

namespace clvr::test {
namespace {

/// A named field over `dims` (any shape) in `dtype`'s full range.
std::unique_ptr<MemorySource> field(const std::string& name, const Index3& dims, DType t, int64_t brick,
                                    glm::dvec3 spacing = {1, 1, 1}) {
  VolumeInfo v;
  v.dims = dims;
  v.dtype = t;
  v.spacing = spacing;
  return std::make_unique<MemorySource>(sampleField(v, namedField(name)), v, brick, 2);
}

SceneSetup basic(std::unique_ptr<MemorySource> src, int w = 64, int h = 64, double vlo = 0, double vhi = 255) {
  SceneSetup k;
  k.src = std::move(src);
  k.s = test::baseSettings(w, h, vlo, vhi);
  k.s.camera = orbit(30, 20);
  return k;
}

}  // namespace

uint64_t brickBytes(const BrickSource& src) {
  uint64_t largest = 0;
  for (int64_t i = 0; i < src.brickCount(); ++i) largest = std::max(largest, src.brick(i).bytes);
  return largest;
}

std::vector<Scene> stabilityScenes() {
  return {
      {"rays_parallel_to_block_faces",
       [] {
         // 65 pixels over half height 32.5: pixel rays run along z at integer
         // x and y, i.e. inside the block faces at multiples of 16.
         SceneSetup k = basic(field("marschner-lobb", {65, 65, 65}, DType::U8, 16), 65, 65);
         k.s.camera = lookAt({32, 32, -200}, {32, 32, 32}, {0, 1, 0}, 30, 32.5);
         k.block_bytes = 3 * 20 * 20 * 20;
         return k;
       }},
      {"eye_on_split_plane",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.camera = lookAt({32, 20, 30}, {50, 50, 40}, {0, 0, 1}, 70);
         k.block_bytes = 4 * 20 * 20 * 20;
         return k;
       }},
      {"eye_inside_a_block",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.camera = lookAt({10, 12, 40}, {50, 40, 30}, {0, 0, 1}, 80);
         k.block_bytes = 4 * 20 * 20 * 20;
         return k;
       }},
      {"near_plane_cuts_the_volume",
       [] {
         // The eye sits at the centre looking at a corner with a 120-degree
         // field: the rays' t >= 0 start cuts every block around the eye.
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.camera = lookAt({31.5, 31.5, 31.5}, {0, 0, 0}, {0, 0, 1}, 120);
         k.block_bytes = 4 * 20 * 20 * 20;
         return k;
       }},
      {"one_voxel_thin_blocks",
       [] {
         // 17 = 4*4 + 1: the last brick on each axis is one voxel thick.
         SceneSetup k = basic(field("marschner-lobb", {17, 17, 17}, DType::U8, 4));
         k.min_blocks = 48;
         return k;
       }},
      {"anisotropic_spacing_1_1_10",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 8}, DType::U8, 16, {1, 1, 10}));
         k.block_bytes = 2 * 20 * 20 * 8;
         return k;
       }},
      {"prime_dims_97x61x203",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {97, 61, 203}, DType::U8, 32));
         k.block_bytes = 2 * 36 * 36 * 36;
         return k;
       }},
      {"values_change_every_voxel_across_faces",
       [] {
         SceneSetup k = basic(test::indexVolume({32, 32, 32}, DType::U8, 8, [](int64_t i, int64_t j, int64_t l) {
           return ((i + j + l) & 1) ? 255.0 : 0.0;
         }));
         k.block_bytes = 3 * 12 * 12 * 12;
         return k;
       }},
      {"binary_0_or_max",
       [] {
         SceneSetup k = basic(test::indexVolume({40, 40, 40}, DType::U8, 8, [](int64_t i, int64_t j, int64_t l) {
           const uint64_t h = uint64_t(i / 3 * 73856093) ^ uint64_t(j / 3 * 19349663) ^ uint64_t(l / 3 * 83492791);
           return (h >> 3) % 3 == 0 ? 255.0 : 0.0;
         }));
         k.block_bytes = 3 * 12 * 12 * 12;
         return k;
       }},
      {"constant_volume",
       [] {
         SceneSetup k = basic(test::indexVolume({32, 32, 32}, DType::U8, 8, [](int64_t, int64_t, int64_t) { return 150.0; }));
         k.block_bytes = 3 * 12 * 12 * 12;
         k.iso = 150.0;  // f(n) = V everywhere: every segment brackets, the first one hits
         return k;
       }},
      {"float_with_nan_and_inf",
       [] {
         auto src = field("smooth", {33, 33, 33}, DType::F32, 8);
         std::vector<std::byte> data = src->data();
         float* f = reinterpret_cast<float*>(data.data());
         const float special[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::infinity()};
         for (size_t i = 0; i < data.size() / 4; i += 37) f[i] = special[(i / 37) % 3];
         SceneSetup k = basic(std::make_unique<MemorySource>(std::move(data), src->info(), 8, 2), 64, 64, 0.0, 1.0);
         k.block_bytes = 3 * 12 * 12 * 12 * 4;
         return k;
       }},
      {"smallest_legal_budget",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {48, 48, 48}, DType::U8, 12));
         k.block_bytes = 0;
         k.min_blocks = 64;
         return k;
       }},
      {"step_larger_than_a_voxel",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.step = 2.5;
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"step_larger_than_a_voxel_preintegrated",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.step = 2.5;
         k.s.classify = Classify::Preintegrated;
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"step_of_1_64_voxel",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {24, 24, 24}, DType::U8, 8), 32, 32);
         k.s.step = 1.0 / 64.0;
         k.block_bytes = 0;
         k.min_blocks = 27;
         return k;
       }},
      {"tf_saturates_within_one_step",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.tf.points = {{0, 0, 0, 0, 0}, {90, 0.2, 0.3, 0.9, 0}, {100, 1, 0.8, 0.2, 1}, {255, 1, 1, 1, 1}};
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"tf_fully_transparent",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.tf.points = {{0, 1, 1, 1, 0}, {255, 1, 1, 1, 0}};
         k.block_bytes = 3 * 16 * 16 * 16;
         k.empty_image = true;
         k.min_blocks = 1;  // the partition keeps a wholly transparent volume as one culled leaf
         return k;
       }},
      {"image_1x1",
       [] {
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12), 1, 1);
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
      {"image_4096x4096",
       [] {
         SceneSetup k = basic(field("smooth", {8, 8, 8}, DType::U8, 4), 4096, 4096);
         k.s.camera = orbit(30, 20, 1.2);
         k.s.step = 1.0;
         k.min_blocks = 8;
         return k;
       }},
      {"grazing_view_across_many_blocks",
       [] {
         // A flat slab seen 3 degrees above its plane: each ray crosses a
         // row of 16 blocks.
         SceneSetup k = basic(field("marschner-lobb", {128, 128, 6}, DType::U8, 8), 96, 48);
         k.s.camera = orbit(15, 3, 1.5);
         k.min_blocks = 128;
         return k;
       }},
      {"uint16_full_range",
       [] {
         SceneSetup k = basic(test::indexVolume({40, 40, 40}, DType::U16, 10,
                                           [](int64_t i, int64_t j, int64_t l) {
                                             return 65535.0 * double((i + 2 * j + 3 * l) % 41) / 40.0;
                                           }),
                         64, 64, 0, 65535);
         k.block_bytes = 3 * 14 * 14 * 14 * 2;
         return k;
       }},
      {"int16_full_range",
       [] {
         SceneSetup k = basic(test::indexVolume({40, 40, 40}, DType::I16, 10,
                                           [](int64_t i, int64_t j, int64_t l) {
                                             return -32768.0 + 65535.0 * double((3 * i + j + 2 * l) % 37) / 36.0;
                                           }),
                         64, 64, -32768, 32767);
         k.block_bytes = 3 * 14 * 14 * 14 * 2;
         return k;
       }},
      {"early_termination_0_99_across_blocks",
       [] {
         // Lossy: against the ert = 1 reference the missing light is at most
         // the transmittance left, 1 - 0.99 (stated bound 0.01).
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.tf.points = {{0, 0, 0, 0, 0}, {60, 1, 0.5, 0.2, 0.5}, {255, 1, 1, 1, 0.9}};
         k.s.ert = 0.99f;
         k.block_bytes = 3 * 20 * 20 * 20;
         k.ert_free_bound = 0.01;
         return k;
       }},
      {"early_termination_1_is_lossless",
       [] {
         SceneSetup k = basic(field("smooth", {64, 64, 64}, DType::U8, 16));
         k.s.tf.points = {{0, 0, 0, 0, 0}, {60, 1, 0.5, 0.2, 1}, {255, 1, 1, 1, 1}};
         k.s.ert = 1.0f;
         k.block_bytes = 3 * 20 * 20 * 20;
         return k;
       }},
      {"preintegrated_across_many_blocks",
       [] {
         SceneSetup k = basic(field("marschner-lobb", {64, 64, 64}, DType::U8, 16));
         k.s.classify = Classify::Preintegrated;
         k.s.camera = orbit(-50, 35);
         k.block_bytes = 3 * 20 * 20 * 20;
         return k;
       }},
      {"preintegrated_step_of_one_voxel_on_axis",
       [] {
         // A step of exactly one voxel along x: the segment's back end is
         // pulled in to 0.99 voxel, inside the owning block's ghosts.
         SceneSetup k = basic(field("smooth", {48, 48, 48}, DType::U8, 12));
         k.s.classify = Classify::Preintegrated;
         k.s.step = 1.0;
         k.s.camera = lookAt({-100, 23.5, 23.5}, {23.5, 23.5, 23.5}, {0, 0, 1}, 30, 24);
         k.block_bytes = 3 * 16 * 16 * 16;
         return k;
       }},
  };
}

Scene stabilityScene(const std::string& name) {
  for (Scene& k : stabilityScenes())
    if (name == k.name) return k;
  throw std::out_of_range("no stability scene named " + name);
}

}  // namespace clvr::test
