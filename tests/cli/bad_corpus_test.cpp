// A corpus of malformed inputs, one per way a header or its data can lie
// (truncated data, sizes that lie or overflow, zero or negative dims and
// spacings, unknown types and encodings, broken gzip, bad NIfTI offsets,
// unequal slices...), generated here because binary cases are clearer in
// code than as committed blobs. Each goes through `clvr convert` and
// `clvr render --reference`: a non-zero exit, exactly one stderr line
// "clvr: error: " naming the file and the problem, nothing left behind, and
// the input byte for byte unchanged.
#include <gtest/gtest.h>


#include <cstring>
#include <filesystem>
#include <functional>
#include <map>

#include "support/format_files.h"
#include "support/image_files.h"
#include "support/run_clvr.h"
#include "support/temp_dir.h"

namespace clvr {
namespace {

namespace fs = std::filesystem;
using test::FileVolume;

struct BadFile {
  std::string name;
  std::function<void(const test::TempDir&)> make;  // writes the input(s) into the folder
  std::string input;    // relative to the folder
  std::string problem;  // words the message must contain
  std::string names;    // the file the message must name (default: input)
};

const FileVolume& base() {
  static const FileVolume v = test::randomFileVolume({6, 5, 4}, FileType::U16, 11);
  return v;
}
std::string data() { return test::encodeSamples(base(), false); }

// A NRRD header with `field` replaced by `line` (or removed when line is empty),
// followed by `payload`.
std::function<void(const test::TempDir&)> nrrd(const std::string& field, const std::string& line,
                                               const std::string& payload, const std::string& file = "v.nrrd") {
  return [=](const test::TempDir& d) {
    std::map<std::string, std::string> f = {{"type", "type: ushort"}, {"dimension", "dimension: 3"},
                                            {"sizes", "sizes: 6 5 4"}, {"encoding", "encoding: raw"},
                                            {"endian", "endian: little"}, {"spacings", "spacings: 1 1 1"}};
    if (!field.empty()) f[field] = line;
    std::string h = "NRRD0004\n";
    for (const char* k : {"type", "dimension", "sizes", "encoding", "endian", "spacings"})
      if (!f[k].empty()) h += f[k] + "\n";
    for (const auto& [k, v] : f)
      if (k != "type" && k != "dimension" && k != "sizes" && k != "encoding" && k != "endian" && k != "spacings")
        h += v + "\n";
    test::writeBinaryFile(d.file(file), h + "\n" + payload);
  };
}

// A NIfTI file whose header is patched by `patch` before `payload` follows it.
std::function<void(const test::TempDir&)> nifti(std::function<void(std::string&)> patch, std::string payload = data(),
                                                bool gzip = false, size_t cut = 0) {
  return [=](const test::TempDir& d) {
    std::string h = test::niftiHeader(base(), false);
    patch(h);
    std::string file = h + payload;
    if (gzip) file = test::gzipString(file);
    if (cut) file.resize(cut);
    test::writeBinaryFile(d.file(gzip ? "v.nii.gz" : "v.nii"), file);
  };
}
template <typename T>
std::function<void(std::string&)> put(size_t off, T v) {
  return [=](std::string& h) { std::memcpy(&h[off], &v, sizeof v); };
}

// A MetaImage header with key `key` replaced by `line` (removed when empty).
std::function<void(const test::TempDir&)> mha(const std::string& key, const std::string& line,
                                              const std::string& payload = data(), const std::string& file = "v.mha") {
  return [=](const test::TempDir& d) {
    std::string h;
    const std::pair<const char*, const char*> keys[] = {
        {"ObjectType", "ObjectType = Image"}, {"NDims", "NDims = 3"}, {"DimSize", "DimSize = 6 5 4"},
        {"ElementType", "ElementType = MET_USHORT"}, {"BinaryDataByteOrderMSB", "BinaryDataByteOrderMSB = False"},
        {"CompressedData", "CompressedData = False"}, {"ElementSpacing", "ElementSpacing = 1 1 1"},
        {"ElementDataFile", "ElementDataFile = LOCAL"}};
    bool replaced = false;
    for (const auto& [k, l] : keys) {
      if (k == std::string("ElementDataFile") && !replaced && !key.empty() && key != k) h += line + "\n";
      if (k == key) {
        replaced = true;
        if (!line.empty()) h += line + "\n";
      } else {
        h += std::string(l) + "\n";
      }
    }
    test::writeBinaryFile(d.file(file), h + payload);
  };
}

void writePng(const std::string& path, int w, int h) {
  const std::vector<uint8_t> px(size_t(w * h), 7);
  if (const std::string err = test::writeImage(path, w, h, 1, px.data()); !err.empty())
    throw std::runtime_error("cannot write " + path + ": " + err);
}

std::vector<BadFile> corpus() {
  const std::string d = data();
  const std::string gz = test::gzipString(d);
  std::vector<BadFile> c = {
      // NRRD
      {"nrrd_truncated_data", nrrd("", "", d.substr(0, 100)), "v.nrrd", "bytes, but 6x5x4 uint16"},
      {"nrrd_sizes_lie", nrrd("sizes", "sizes: 60 50 40", d), "v.nrrd", "60x50x40 uint16"},
      {"nrrd_dims_overflow", nrrd("sizes", "sizes: 4294967296 4294967296 4294967296", d), "v.nrrd", "exceeds the limit"},
      {"nrrd_size_beyond_int64", nrrd("sizes", "sizes: 99999999999999999999 5 4", d), "v.nrrd", "field 'sizes'"},
      {"nrrd_zero_size", nrrd("sizes", "sizes: 0 5 4", d), "v.nrrd", "field 'sizes' is '0'"},
      {"nrrd_negative_size", nrrd("sizes", "sizes: 6 -5 4", d), "v.nrrd", "field 'sizes' is '-5'"},
      {"nrrd_sizes_count", nrrd("sizes", "sizes: 6 5", d), "v.nrrd", "'sizes' has 2 values"},
      {"nrrd_unknown_type", nrrd("type", "type: complex", d), "v.nrrd", "field 'type' is 'complex'"},
      {"nrrd_int64_type", nrrd("type", "type: int64", d), "v.nrrd", "field 'type' is 'int64'"},
      {"nrrd_unknown_encoding", nrrd("encoding", "encoding: bzip2", d), "v.nrrd", "field 'encoding' is 'bzip2'"},
      {"nrrd_broken_gzip", nrrd("encoding", "encoding: gzip", std::string(300, 'x')), "v.nrrd", "corrupt compressed data"},
      {"nrrd_truncated_gzip", nrrd("encoding", "encoding: gzip", gz.substr(0, gz.size() / 2)), "v.nrrd",
       "compressed data ends"},
      {"nrrd_gzip_sizes_lie",
       [gz](const test::TempDir& t) {
         test::writeBinaryFile(t.file("v.nrrd"), "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 6 5 40\n"
                                                 "encoding: gzip\nendian: little\n\n" + gz);
       },
       "v.nrrd", "compressed data ends after 240 of 2400"},
      {"nrrd_missing_endian", nrrd("endian", "", d), "v.nrrd", "missing field 'endian'"},
      {"nrrd_bad_endian", nrrd("endian", "endian: middle", d), "v.nrrd", "field 'endian' is 'middle'"},
      {"nrrd_zero_spacing", nrrd("spacings", "spacings: 0 1 1", d), "v.nrrd", "spacing.x = 0"},
      {"nrrd_negative_spacing", nrrd("spacings", "spacings: 1 -2 1", d), "v.nrrd", "spacing.y = -2"},
      {"nrrd_rotated", nrrd("spacings", "space directions: (1,1,0) (0,1,0) (0,0,1)", d), "v.nrrd", "not diagonal"},
      {"nrrd_bad_magic", [d](const test::TempDir& t) { test::writeBinaryFile(t.file("v.nrrd"), "NRRD0009\n\n" + d); },
       "v.nrrd", "magic is 'NRRD0009'"},
      {"nrrd_not_nrrd", [d](const test::TempDir& t) { test::writeBinaryFile(t.file("v.nrrd"), "hello\n\n" + d); },
       "v.nrrd", "not a NRRD file"},
      {"nrrd_no_blank_line",
       [](const test::TempDir& t) {
         test::writeBinaryFile(t.file("v.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n");
       },
       "v.nrrd", "no blank line"},
      {"nrrd_dimension_4", nrrd("dimension", "dimension: 4", d), "v.nrrd", "field 'dimension' is '4'"},
      {"nrrd_duplicate_field", nrrd("spacings", "spacings: 1 1 1\nsizes: 6 5 4", d), "v.nrrd", "'sizes' appears twice"},
      {"nrrd_garbage_line", nrrd("spacings", "spacings 1 1 1", d), "v.nrrd", "is not 'field: value'"},
      {"nhdr_missing_data_file", nrrd("datafile", "data file: gone.raw", "", "v.nhdr"), "v.nhdr", "cannot access",
       "gone.raw"},
      {"nhdr_file_list", nrrd("datafile", "data file: LIST", "", "v.nhdr"), "v.nhdr", "LIST"},
      // NIfTI-1
      {"nii_truncated_header",
       [](const test::TempDir& t) { test::writeBinaryFile(t.file("v.nii"), test::niftiHeader(base(), false).substr(0, 200)); },
       "v.nii", "file is 200 bytes"},
      {"nii_bad_sizeof_hdr", nifti(put(0, int32_t(1234))), "v.nii", "'sizeof_hdr' is 1234"},
      {"nii_bad_vox_offset", nifti(put(108, 100.0f)), "v.nii", "'vox_offset' is 100"},
      {"nii_fractional_vox_offset", nifti(put(108, 352.5f)), "v.nii", "'vox_offset' is 352.5"},
      {"nii_vox_offset_past_end", nifti(put(108, 1.0e9f)), "v.nii", "data starts at byte 1000000000"},
      {"nii_unknown_datatype", nifti(put(70, int16_t(32))), "v.nii", "'datatype' is 32"},
      {"nii_bitpix_mismatch", nifti(put(72, int16_t(8))), "v.nii", "'bitpix' is 8"},
      {"nii_zero_dim", nifti(put(44, int16_t(0))), "v.nii", "'dim[2]' is 0"},
      {"nii_negative_dim", nifti(put(42, int16_t(-6))), "v.nii", "'dim[1]' is -6"},
      {"nii_bad_ndim", nifti(put(40, int16_t(9))), "v.nii", "'dim[0]' is 9"},
      {"nii_time_series", nifti([](std::string& h) { put(40, int16_t(4))(h); put(48, int16_t(3))(h); }), "v.nii",
       "'dim[4]' is 3"},
      {"nii_negative_pixdim", nifti(put(80, -1.0f)), "v.nii", "'pixdim[1]' is -1"},
      {"nii_bad_magic", nifti([](std::string& h) { std::memcpy(&h[344], "abc\0", 4); }), "v.nii", "'magic'"},
      {"nii_nan_slope", nifti(put(112, std::numeric_limits<float>::quiet_NaN())), "v.nii", "'scl_slope'"},
      {"nii_truncated_data", nifti([](std::string&) {}, d.substr(0, 10)), "v.nii", "needs 592"},
      {"nii_gz_truncated", nifti([](std::string&) {}, d, true, 300), "v.nii.gz", "compressed data ends"},
      {"nii_wrong_byte_order_header",
       [](const test::TempDir& t) {
         std::string h = test::niftiHeader(base(), true);  // big-endian header...
         std::memcpy(&h[0], "\x5c\x01\x00\x00", 4);       // ...claiming little-endian sizeof_hdr
         test::writeBinaryFile(t.file("v.nii"), h + data());
       },
       "v.nii", "'dim[0]'"},
      // MetaImage
      {"mha_unknown_element_type", mha("ElementType", "ElementType = MET_LONG"), "v.mha", "'ElementType' is 'MET_LONG'"},
      {"mha_missing_dimsize", mha("DimSize", ""), "v.mha", "missing key 'DimSize'"},
      {"mha_dims_product_overflow", mha("DimSize", "DimSize = 3000000 3000000 3000000"), "v.mha", "above the 1 PiB limit"},
      {"mha_zero_spacing", mha("ElementSpacing", "ElementSpacing = 1 0 1"), "v.mha", "spacing.y = 0"},
      {"mha_truncated_local", mha("", "", d.substr(0, 33)), "v.mha", "needs"},
      {"mhd_missing_raw", mha("ElementDataFile", "ElementDataFile = nothere.raw", "", "v.mhd"), "v.mhd",
       "cannot access", "nothere.raw"},
      {"mha_broken_compressed", mha("CompressedData", "CompressedData = True", std::string(200, '\x55')), "v.mha",
       "corrupt compressed data"},
      {"mha_rotated", mha("ElementSpacing", "ElementSpacing = 1 1 1\nTransformMatrix = 0 1 0 1 0 0 0 0 1"), "v.mha",
       "'TransformMatrix' is not the identity"},
      {"mha_bad_byte_order_value", mha("BinaryDataByteOrderMSB", "BinaryDataByteOrderMSB = maybe"), "v.mha",
       "expected True or False"},
      {"mha_multichannel", mha("ElementSpacing", "ElementSpacing = 1 1 1\nElementNumberOfChannels = 3"), "v.mha",
       "'ElementNumberOfChannels' is 3"},
      {"mha_no_data_file", mha("ElementDataFile", "", ""), "v.mha", "missing key 'ElementDataFile'"},
      {"mha_binary_in_header", mha("ElementDataFile", "", std::string("\x01\x02\xff\xfe\r\x1b[2J", 9)), "v.mha",
       "header line '\?\?\?\?\?\?[2J' is not 'Key = Value'"},
      {"mha_not_image", mha("ObjectType", "ObjectType = Mesh"), "v.mha", "'ObjectType' is 'Mesh'"},
      // Raw sidecars with the wider types
      {"json_unknown_dtype",
       [](const test::TempDir& t) {
         test::writeTextFile(t.file("v.json"), R"({"file": "v.raw", "dims": [6, 5, 4], "dtype": "uint64"})");
         test::writeBinaryFile(t.file("v.raw"), std::string(960, 'a'));
       },
       "v.json", "unknown dtype 'uint64'"},
      {"json_float64_truncated",
       [](const test::TempDir& t) {
         test::writeTextFile(t.file("v.json"), R"({"file": "v.raw", "dims": [6, 5, 4], "dtype": "float64"})");
         test::writeBinaryFile(t.file("v.raw"), std::string(959, 'a'));
       },
       "v.json", "needs 960", "v.raw"},
      {"json_number_overflow",
       [](const test::TempDir& t) {
         test::writeTextFile(t.file("v.json"), R"({"file": "v.raw", "dims": [6, 5, 4], "dtype": "uint8", "spacing": [1e999, 1, 1]})");
         test::writeBinaryFile(t.file("v.raw"), std::string(120, 'a'));
       },
       "v.json", "malformed JSON: [json.exception.out_of_range.406] number overflow"},
      // Image slices
      {"slices_unequal_sizes",
       [](const test::TempDir& t) {
         fs::create_directory(t.file("s"));
         writePng(t.file("s/z0.png"), 8, 8);
         writePng(t.file("s/z1.png"), 8, 8);
         writePng(t.file("s/z2.png"), 9, 8);
       },
       "s", "slice is 9x8 but slice 0 is 8x8", "z2.png"},
      {"tiff_not_an_image",
       [](const test::TempDir& t) { test::writeBinaryFile(t.file("v.tif"), "II*\0garbage that is no TIFF"); }, "v.tif",
       "cannot read the image"},
      {"slices_folder_empty", [](const test::TempDir& t) { fs::create_directory(t.file("empty")); }, "empty",
       "folder holds no"},
  };
  return c;
}

// Every file under `dir` with its bytes, to prove nothing changed or appeared.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    m[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? test::readBinaryFile(e.path().string()) : "<dir>";
  return m;
}

// Names the case in gtest's output instead of dumping the struct's bytes.
[[maybe_unused]] void PrintTo(const BadFile& c, std::ostream* os) { *os << c.name; }

class BadCorpus : public testing::TestWithParam<BadFile> {};

TEST_P(BadCorpus, ConvertAndRenderFailWithOneLineNamingTheFileAndLeaveNothing) {
  const BadFile& c = GetParam();
  test::TempDir dir;
  c.make(dir);
  const auto before = snapshot(dir.path());
  const std::string input = dir.file(c.input);
  const std::string named = c.names.empty() ? c.input : c.names;
  const std::vector<std::vector<std::string>> commands = {
      {"convert", input, dir.file("out.clvr"), "--mem", "1M"},
      {"render", input, "--reference", "--size", "16x16", "-o", dir.file("out.png")}};
  for (const auto& args : commands) {
    const test::CommandResult r = test::runClvr(args);
    const std::string what = c.name + " (" + args[0] + ")";
    EXPECT_NE(r.exit_code, 0) << what;
    EXPECT_EQ(r.err.rfind("clvr: error: ", 0), 0u) << what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": not one line: " << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << what << ": does not name " << named << ": " << r.err;
    EXPECT_NE(r.err.find(c.problem), std::string::npos) << what << ": expected '" << c.problem << "': " << r.err;
    EXPECT_EQ(snapshot(dir.path()), before) << what << ": output left behind or input changed";
    if (args[0] == "convert") std::printf("  %-28s -> %s", c.name.c_str(), r.err.c_str());
  }
}

INSTANTIATE_TEST_SUITE_P(Cli, BadCorpus, testing::ValuesIn(corpus()),
                         [](const testing::TestParamInfo<BadFile>& i) { return i.param.name; });

TEST(BadCorpusSize, HoldsAtLeastThirtyCases) { EXPECT_GE(corpus().size(), 30u); }

}  // namespace
}  // namespace clvr
