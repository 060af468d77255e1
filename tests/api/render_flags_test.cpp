// The one render-flag parser: each flag's text lands in RenderSettings as
// the CLI always read it, names accept '_' for '-', and bad text fails with
// the CLI's messages.
#include <gtest/gtest.h>

#include "api/input_flags.h"
#include "api/render_flags.h"
#include "support/expect_throw.h"
#include "util/error.h"

namespace clvr {
namespace {

/// `stmt` throws E whose message holds `text`.
#define EXPECT_THROW_MSG(stmt, E, text) \
  EXPECT_NE(test::messageOf<E>([&] { stmt; }).find(text), std::string::npos) << #stmt


TEST(RenderFlags, EveryFlagReachesTheSettings) {
  const RenderRequest r = parseRenderFlags({{"size", "320x200"}, {"orbit", "45,-10"}, {"fov", "40"},
                                            {"tf", "bone"}, {"step", "0.25"}, {"ert", "0.99"},
                                            {"device_mem", "512M"}, {"--host-mem", "2G"}, {"storage", "buffer"},
                                            {"filter", "manual"}, {"classify", "preintegrated"},
                                            {"background", "0.1,0.2,0.3"}, {"device", "1"}, {"reference", "true"},
                                            {"lod", "auto"}, {"lod-pixels", "2"}, {"partition", "octree"},
                                            {"skip-corrupt", "true"}, {"no-cull", "true"}});
  const RenderSettings& s = r.settings;
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 200);
  EXPECT_EQ(s.camera.azimuth, 45.0);
  EXPECT_EQ(s.camera.elevation, -10.0);
  EXPECT_EQ(s.camera.distance, 3.0);  // the default DIST
  EXPECT_EQ(s.camera.fov, 40.0);
  EXPECT_EQ(r.tf, "bone");
  EXPECT_EQ(s.step, 0.25);
  EXPECT_FLOAT_EQ(s.ert, 0.99f);
  EXPECT_EQ(s.device_mem, 512ull << 20);
  EXPECT_EQ(s.host_mem, 2ull << 30);
  EXPECT_EQ(s.storage, StorageChoice::Buffer);
  EXPECT_EQ(s.filter, Filter::Manual);
  EXPECT_EQ(s.classify, Classify::Preintegrated);
  EXPECT_EQ(s.background, glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_EQ(r.device, 1);
  EXPECT_TRUE(r.reference);
  EXPECT_EQ(s.lod, -1);
  EXPECT_EQ(s.lod_pixels, 2.0);
  EXPECT_EQ(s.partition, "octree");
  EXPECT_TRUE(s.skip_corrupt);
  EXPECT_FALSE(s.cull);
}

TEST(RenderFlags, DefaultsAreTheCliDefaults) {
  const RenderRequest r = parseRenderFlags({});
  const RenderSettings d;
  EXPECT_EQ(r.settings.width, d.width);
  EXPECT_EQ(r.settings.device_mem, d.device_mem);
  EXPECT_EQ(r.settings.lod, 0);
  EXPECT_TRUE(r.settings.cull);
  EXPECT_EQ(r.device, -1);
  EXPECT_FALSE(r.reference);
  // The look-at camera, and the last of a flag given twice.
  const RenderRequest e = parseRenderFlags({{"eye", "1,2,3"}, {"up", "0,1,0"}, {"size", "8x8"}, {"size", "9x7"}});
  EXPECT_EQ(e.settings.camera.eye, glm::dvec3(1, 2, 3));
  EXPECT_EQ(e.settings.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(e.settings.width, 9);
}

TEST(RenderFlags, BadTextFailsWithTheCliMessage) {
  EXPECT_THROW_MSG(parseRenderFlags({{"size", "12by3"}}), InputError, "--size '12by3': expected WIDTHxHEIGHT");
  EXPECT_THROW_MSG(parseRenderFlags({{"orbit", "1,2"}, {"eye", "1,1,1"}}), InputError,
                   "--orbit and --eye are exclusive");
  EXPECT_THROW_MSG(parseRenderFlags({{"up", "0,0,1"}}), InputError, "--center and --up need --eye");
  EXPECT_THROW_MSG(parseRenderFlags({{"step", "fast"}}), InputError, "--step 'fast': expected a number");
  EXPECT_THROW_MSG(parseRenderFlags({{"ert", "0"}}), InputError, "--ert 0: expected a value in (0, 1]");
  EXPECT_THROW_MSG(parseRenderFlags({{"lod", "-2"}}), InputError, "--lod '-2': expected auto or a level number");
  EXPECT_THROW_MSG(parseRenderFlags({{"no-cull", "maybe"}}), InputError, "--no-cull 'maybe': expected true or false");
  EXPECT_THROW_MSG(parseRenderFlags({{"device", "1.5"}}), InputError, "--device '1.5': expected an integer");
  EXPECT_THROW_MSG(parseRenderFlags({{"zoom", "2"}}), InputError, "--zoom: not a render option");
  EXPECT_THROW_MSG(parseRenderFlags({{"mode", "iso"}}), InputError, "--mode iso needs --iso VALUE");
  EXPECT_THROW_MSG(parseRenderFlags({{"iso", "5"}}), InputError, "--iso needs --mode iso");
  EXPECT_THROW_MSG(parseRenderFlags({{"material", "0.1,0.7,0.2"}}), InputError, "--material '0.1,0.7,0.2'");
}

TEST(ConvertFlags, ParseAsTheCliDid) {
  const ConvertRequest r = parseConvertFlags({{"brick", "32"}, {"ghost", "1"}, {"mem", "64M"}, {"levels", "0"},
                                              {"dims", "4,5,6"}, {"dtype", "int16"}, {"big_endian", "true"}});
  EXPECT_EQ(r.options.brick_size, 32);
  EXPECT_EQ(r.options.ghost, 1);
  EXPECT_EQ(r.options.mem_bytes, 64ull << 20);
  EXPECT_EQ(r.levels, -1);  // none
  EXPECT_EQ(r.raw.dims, "4,5,6");
  EXPECT_EQ(r.raw.dtype, "int16");
  EXPECT_TRUE(r.raw.big_endian);
  EXPECT_EQ(parseConvertFlags({{"levels", "auto"}}).levels, 0);
  EXPECT_THROW_MSG(parseConvertFlags({{"levels", "21"}}), InputError, "--levels '21': expected auto or a number");
  EXPECT_THROW_MSG(parseConvertFlags({{"size", "8x8"}}), InputError, "--size: not a convert option");
  EXPECT_THROW_MSG(parseInputFlags({{"brick", "8"}}, false), InputError, "--brick: not an input option");
}

}  // namespace
}  // namespace clvr
