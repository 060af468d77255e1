// clvr's public C++ API: open any input or store (or samples in memory),
// render frames into float RGBA images with statistics, convert a volume
// into a bricked store, list the OpenCL devices. Settings are the CLI's
// flags by name and text, parsed by the same code as `clvr render`, so
// they mean the same and fail with the same one-line messages.
//
//   clvr::Volume v = clvr::Volume::open("ct.clvr");
//   clvr::Image img = clvr::render(v, {{"size", "512x512"}, {"tf", "bone"}});
//
// Link with `find_package(clvr)` and `target_link_libraries(app PRIVATE clvr::clvr)`.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace clvr {

/// Every error the API reports. what() is the one line `clvr` prints after
/// "clvr: error: ", naming the file or flag, the problem and what was expected.
class Error : public std::runtime_error {
 public:
  enum class Kind {
    Input,   ///< a file, flag or header (the user can fix it)
    Budget,  ///< a memory or device budget that cannot be met
    Device,  ///< an OpenCL call failed
    Other    ///< anything else (a bug in clvr)
  };
  Error(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// Flags by the CLI's names without dashes ("size", "orbit", "device-mem";
/// '_' is read as '-') and their text as on the command line ("512x512",
/// "30,20", "512M"). A switch ("reference", "no-cull") takes "true" or "false".
class Options {
 public:
  Options() = default;
  Options(std::initializer_list<std::pair<std::string, std::string>> items) : items_(items) {}
  Options& set(const std::string& name, const std::string& text) {
    items_.emplace_back(name, text);
    return *this;
  }
  /// The flags in the order set; a name set twice counts as the last value.
  const std::vector<std::pair<std::string, std::string>>& items() const { return items_; }

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

/// The flag names each call reads (without dashes).
std::vector<std::string> renderFlagNames();   ///< render(): size, orbit, tf, step, device-mem, ...
std::vector<std::string> inputFlagNames();    ///< Volume::open(): dims, dtype, spacing, origin, header, big-endian
std::vector<std::string> convertFlagNames();  ///< convert(): brick, ghost, mem, levels and the input flags

/// The sample types the renderer reads (a store's types).
enum class SampleType { UInt8, UInt16, Int16, Float32 };

/// What a volume holds.
struct VolumeDescription {
  std::array<int64_t, 3> dims{};  ///< samples along x, y, z
  SampleType type = SampleType::UInt8;
  std::array<double, 3> spacing{{1, 1, 1}}, origin{};
  int levels = 1;                 ///< 1 + pyramid levels (a store's lod1, lod2, ...)
  std::string name;               ///< the path, or "memory volume"
};

/// A volume to render: a store with its pyramid, any input file read in
/// place, the built-in demo, or samples in memory. Copies share the data.
class Volume {
 public:
  /// Opens a store or any input `clvr render` reads (raw, .json, .nrrd,
  /// .nii[.gz], .mha, .tif, a folder or glob of slices); `input` holds the
  /// input flags (dims, dtype, ... for raw files; spacing and origin override
  /// a header's). Throws Error.
  static Volume open(const std::string& path, const Options& input = {});
  /// The built-in procedural volume of `clvr render --demo` (128^3 uint8).
  static Volume demo();
  /// A view of `samples` in memory: dims[0] * dims[1] * dims[2] values of
  /// `type`, x fastest (C order [z][y][x]), native byte order. Nothing is
  /// copied: the samples must stay alive and unchanged while this Volume or
  /// a copy of it exists. Read in 32^3 bricks, as an input file is.
  static Volume view(const void* samples, SampleType type, const std::array<int64_t, 3>& dims,
                     const std::array<double, 3>& spacing = {{1, 1, 1}}, const std::array<double, 3>& origin = {});

  VolumeDescription description() const;
  /// What opening it did, one line each (a cached store made or reused, ...).
  std::vector<std::string> notes() const;
  /// The memory a view reads its samples from (nullptr for other volumes).
  const void* samples() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit Volume(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

/// A rendered frame: premultiplied RGBA floats (4 per pixel), rows from the
/// top. Not composited over the background: rgb is the frame over black.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;
};

/// What a render measured (the keys of `clvr render --stats`, all in `json`).
struct Stats {
  double total_s = 0;
  int blocks_total = 0, blocks_rendered = 0;
  uint64_t bytes_read = 0, device_mem_peak = 0, samples = 0;
  std::string device;
  std::vector<std::string> warnings;  ///< what was left out and why (e.g. --skip-corrupt)
  std::string json;                   ///< every statistic as one JSON object
};

/// How far a long call is: `done` of `total` `unit`s ("bytes" for convert,
/// "blocks" for a frame) in `stage` ("convert", "pyramid", "render") of
/// frame `frame` of `frames` (1-based; 1 of 1 outside sequences).
struct Progress {
  std::string stage, unit;
  uint64_t done = 0, total = 0;
  int frame = 1, frames = 1;
};
/// Called from the working thread, often: keep it cheap. An exception it
/// throws stops the work and reaches the caller.
using ProgressCallback = std::function<void(const Progress&)>;

/// Renders one frame of `volume` with the render flags in `settings`
/// (renderFlagNames()). Throws Error.
Image render(const Volume& volume, const Options& settings = {}, Stats* stats = nullptr,
             const ProgressCallback& progress = {});

/// Throws the Error render() would for `settings` before it reads a volume
/// (flags that need the volume, like a preset's range, are checked by render).
void checkRenderSettings(const Options& settings);

/// Renders one frame per entry of `frames` on one device and one renderer,
/// which keeps the partition and the resident blocks across frames: the
/// entries differ in their camera (orbit, eye/center/up, fov, ortho); every
/// other setting is the first entry's. `stats`, when given, receives one
/// Stats per frame.
std::vector<Image> renderFrames(const Volume& volume, const std::vector<Options>& frames,
                                std::vector<Stats>* stats = nullptr, const ProgressCallback& progress = {});

/// The frames `settings` asks for: one, a turntable ("frames" N) or a camera
/// path ("camera-path" FILE), as `clvr render` does. `frame_stats` gets each
/// frame's Stats, `total` the whole run's (its json: the sums and a "frames"
/// array for sequences, as `clvr render --stats` writes).
std::vector<Image> renderSequence(const Volume& volume, const Options& settings,
                                  std::vector<Stats>* frame_stats = nullptr, Stats* total = nullptr,
                                  const ProgressCallback& progress = {});

/// Writes `image` as `clvr render` does with `settings`: composited over
/// their "background" (default black); .png and .jpg 8-bit, .tif 16-bit,
/// .exr float, through a temporary file renamed into place.
void saveImage(const std::string& path, const Image& image, const Options& settings = {});
/// Throws Error unless saveImage can write `path`'s format (check before a long render).
void checkSavePath(const std::string& path);

/// What a conversion did.
struct ConvertResult {
  int64_t bricks = 0;
  int levels = 0;                  ///< pyramid levels built
  uint64_t bytes_read = 0, bytes_written = 0;  ///< level 0
  double seconds = 0;
  std::vector<std::string> notes;  ///< what the CLI prints besides its result line (debris removed, NaN replaced)
};

/// Divides `input` into a new bricked store `output` (with its pyramid),
/// which appears complete or not at all. `options`: convertFlagNames().
ConvertResult convert(const std::string& input, const std::string& output, const Options& options = {},
                      const ProgressCallback& progress = {});

/// One line per OpenCL device, as `clvr devices` prints them; index i is
/// the render flag device=i.
std::vector<std::string> devices();

/// The library's version, "MAJOR.MINOR.PATCH".
std::string version();

}  // namespace clvr
