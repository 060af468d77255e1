// Bad input to `clvr render` and `clvr convert` gets one clear line on
// stderr, a non-zero exit, and leaves no output behind. These cases fail
// before a device is opened, so they need no OpenCL.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/run_clvr.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

void writeBytes(const std::string& path, size_t n) {
  std::ofstream out(path, std::ios::binary);
  out << std::string(n, '\x7f');
}

struct BadCase {
  const char* name;
  std::vector<std::string> args;  // "{dir}" is replaced by the temp dir
  const char* message;           // words the error must contain
};

class BadInput : public testing::TestWithParam<BadCase> {};

TEST_P(BadInput, FailsWithOneLineAndLeavesNothing) {
  const BadCase& c = GetParam();
  test::TempDir dir;
  writeBytes(dir.file("small.raw"), 1000);
  writeBytes(dir.file("cube.raw"), 32 * 32 * 32);
  const std::string before = test::listDir(dir.path());
  std::vector<std::string> args;
  for (std::string a : c.args) {
    if (const auto p = a.find("{dir}"); p != std::string::npos) a.replace(p, 5, dir.path());
    args.push_back(a);
  }
  const test::CommandResult r = test::runClvr(args);
  EXPECT_NE(r.exit_code, 0) << c.name;
  EXPECT_EQ(r.err.rfind("clvr: error: ", 0), 0u) << c.name << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": not one line: " << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
  EXPECT_EQ(test::listDir(dir.path()), before) << c.name << ": output left behind";
  std::printf("  %-22s -> %s", c.name, r.err.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadInput,
    testing::Values(
        BadCase{"missing_file", {"render", "{dir}/nope.raw", "-o", "{dir}/out.png"}, "no such file"},
        BadCase{"file_too_small",
                {"render", "{dir}/small.raw", "--dims", "64,64,64", "--dtype", "uint8", "-o", "{dir}/out.png"},
                "1000 bytes"},
        BadCase{"zero_dims",
                {"render", "{dir}/cube.raw", "--dims", "0,32,32", "--dtype", "uint8", "-o", "{dir}/out.png"},
                "positive"},
        BadCase{"huge_dims",
                {"render", "{dir}/cube.raw", "--dims", "16000000,16000000,16000000", "--dtype", "uint8", "-o",
                 "{dir}/out.png"},
                "limit"},
        BadCase{"unknown_dtype",
                {"render", "{dir}/cube.raw", "--dims", "32,32,32", "--dtype", "complex64", "-o", "{dir}/out.png"},
                "unknown dtype"},
        BadCase{"bad_output_format",
                {"render", "{dir}/cube.raw", "--dims", "32,32,32", "--dtype", "uint8", "-o", "{dir}/out.bmpx"},
                "unsupported image format"},
        BadCase{"bad_size", {"render", "--demo", "--size", "12by3", "-o", "{dir}/out.png"}, "--size"},
        BadCase{"bad_kernel", {"render", "--demo", "--kernel", "fpga", "-o", "{dir}/out.png"}, "--kernel 'fpga'"},
        BadCase{"cpu_kernel_on_images",
                {"render", "--demo", "--kernel", "cpu", "--storage", "image", "-o", "{dir}/out.png"},
                "--kernel cpu reads blocks from buffers"},
        BadCase{"iso_without_value", {"render", "--demo", "--mode", "iso", "-o", "{dir}/out.png"},
                "--mode iso needs --iso VALUE"},
        BadCase{"iso_step_too_large",
                {"render", "{dir}/cube.raw", "--dims", "32,32,32", "--dtype", "uint8", "--spacing", "1,1,0.5", "--mode",
                 "iso", "--iso", "100", "--step", "0.5", "-o", "{dir}/out.png"},
                "--mode iso needs a step of at most 0.99 * min(spacing) = 0.495"},
        BadCase{"bad_mode", {"render", "--demo", "--mode", "bogus", "-o", "{dir}/out.png"}, "--mode 'bogus'"},
        BadCase{"mip_preintegrated",
                {"render", "--demo", "--mode", "mip", "--classify", "preintegrated", "-o", "{dir}/out.png"},
                "--classify preintegrated: not with --mode mip"},
        BadCase{"average_shading", {"render", "--demo", "--mode", "average", "--shading", "-o", "{dir}/out.png"},
                "--shading: not with --mode average"},
        BadCase{"unknown_tf", {"render", "--demo", "--tf", "{dir}/none.json", "-o", "{dir}/out.png"}, "not a preset"},
        BadCase{"window_lo_not_below_hi", {"render", "--demo", "--window", "9,3", "-o", "{dir}/out.png"},
                "--window '9,3': LO must be below HI"},
        BadCase{"unknown_tf_name",
                {"render", "--demo", "--tf", R"([{"Name": "Ramp", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]}])", "--tf-name",
                 "Fire", "-o", "{dir}/out.png"},
                "--tf-name 'Fire': no such colour map in --tf (Ramp)"},
        BadCase{"colour_map_without_rgb_points",
                {"render", "--demo", "--tf", R"([{"Name": "Cats", "IndexedColors": [1, 0, 0]}])", "-o", "{dir}/out.png"},
                "'Cats' has no RGBPoints"},
        BadCase{"convert_missing", {"convert", "{dir}/nope.raw", "{dir}/store", "--dims", "8,8,8", "--dtype", "uint8"},
                "nope.raw"},
        BadCase{"convert_too_small",
                {"convert", "{dir}/small.raw", "{dir}/store", "--dims", "64,64,64", "--dtype", "uint8"},
                "1000 bytes"},
        BadCase{"convert_mem_too_small",
                {"convert", "{dir}/cube.raw", "{dir}/store", "--dims", "32,32,32", "--dtype", "uint8", "--mem", "1K"},
                "mem"}),
    [](const testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace clvr
