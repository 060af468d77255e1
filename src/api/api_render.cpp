// clvr::render, renderFrames and renderSequence over one Renderer (or the
// reference renderer), which keeps the device, partition and residency
// across the frames of a call.

#include "api/api_errors.h"
#include "api/distributed_render.h"
#include "api/render_flags.h"
#include "api/volume_impl.h"
#include "cl/device_context.h"
#include "image/image_writer.h"
#include "render/check/reference_renderer.h"
#include "render/opencl/renderer.h"
#include "util/error.h"

namespace clvr {
namespace {

DistributedRender& distributed() {
  static DistributedRender render;
  return render;
}

Stats toStats(const RenderStats& st, nlohmann::json json) {
  Stats s;
  s.total_s = st.total_s;
  s.blocks_total = st.blocks_total;
  s.blocks_rendered = st.blocks_rendered;
  s.bytes_read = st.bytes_read;
  s.device_mem_peak = st.device_mem_peak;
  s.samples = st.samples;
  s.device = st.device;
  s.warnings = st.warnings;
  s.json = json.dump(2);
  return s;
}

/// Renders `cameras` with the settings of `settings` on one device and one
/// Renderer: frames differ in their camera only.
std::vector<Image> renderCameras(const Volume::Impl& vol, const Options& settings,
                                 const std::vector<CameraSpec>* cameras, std::vector<Stats>* frame_stats,
                                 Stats* total, const ProgressCallback& progress) {
  RenderRequest r = parseRenderFlags(settings.items());
  resolveForVolume(r, *vol.input.levels[0], vol.demo);
  const std::vector<CameraSpec> own = cameras ? std::vector<CameraSpec>{} : r.cameras();
  const std::vector<CameraSpec>& cams = cameras ? *cameras : own;
  // A decoded volume in memory counts against --host-mem: the brick cache gets the rest.
  const uint64_t held = vol.input.memory_bytes;
  r.settings.host_mem = r.settings.host_mem > held ? r.settings.host_mem - held : r.settings.host_mem / 2;
  int frame = 1;
  if (progress)
    r.settings.progress = [&](uint64_t done, uint64_t all) {
      progress(Progress{"render", "blocks", done, all, frame, int(cams.size())});
    };
  std::unique_ptr<Renderer> renderer;
  if (!r.reference) {
    DeviceContext& dev = sharedDevice(r.device);
    std::vector<const BrickSource*> levels;
    for (const auto& l : vol.input.levels) levels.push_back(l.get());
    RenderSettings first = r.settings;
    first.camera = cams.front();
    renderer = std::make_unique<Renderer>(levels, dev, first);
  }
  std::vector<Image> images;
  std::vector<RenderStats> all;
  for (const CameraSpec& cam : cams) {
    RenderStats st;
    ImageRGBA img;
    if (renderer) {
      img = renderer->render(cam, &st);
    } else {
      RenderSettings fs = r.settings;
      fs.camera = cam;
      img = renderReference(*vol.input.levels[0], fs, &st);
    }
    st.input_mode = inputModeName(vol.input.mode);
    st.input_bytes_decoded = frame == 1 ? vol.input.bytesDecoded() : 0;  // read once, before the first frame
    if (frame_stats) frame_stats->push_back(toStats(st, st.toJson()));
    all.push_back(st);
    images.push_back(Image{img.width, img.height, std::move(img.rgba)});
    ++frame;
  }
  if (total) {
    RenderStats sum = all.back();
    sum.total_s = 0;
    for (const RenderStats& st : all) sum.total_s += st.total_s;
    *total = toStats(sum, r.sequence() ? sequenceJson(all) : all.front().toJson());
  }
  return images;
}

}  // namespace

Image render(const Volume& volume, const Options& settings, Stats* stats, const ProgressCallback& progress) {
  return translateErrors([&] {
    const std::vector<CameraSpec> one{parseRenderFlags(settings.items()).settings.camera};
    return std::move(renderCameras(volume.impl(), settings, &one, nullptr, stats, progress).front());
  });
}

Stats statsFromJson(const nlohmann::json& j) {
  Stats s;
  s.total_s = j["time_s"]["total"];
  s.blocks_total = j["blocks"]["total"];
  s.blocks_rendered = j["blocks"]["rendered"];
  s.bytes_read = j["bytes_read"];
  s.device_mem_peak = j["device_mem_peak"];
  s.samples = j["samples"];
  s.device = j["device"];
  s.warnings = j["warnings"].get<std::vector<std::string>>();
  s.json = j.dump(2);
  return s;
}

void setDistributedRender(DistributedRender render) { distributed() = std::move(render); }

std::vector<Image> renderSequence(const Volume& volume, const Options& settings, std::vector<Stats>* frame_stats,
                                  Stats* total, const ProgressCallback& progress) {
  // Under mpirun (src/mpi): its failures reach every rank together as they
  // are (mpi_failure.h), not as this rank's clvr::Error.
  if (distributed()) {
    Stats all;
    std::vector<Image> images = distributed()(volume, settings, &all);
    if (frame_stats && !all.json.empty()) {  // rank 0: each frame's object
      const nlohmann::json j = nlohmann::json::parse(all.json);
      for (const nlohmann::json& f : j.contains("frames") ? j["frames"] : nlohmann::json::array({j}))
        frame_stats->push_back(statsFromJson(f));
    }
    if (total) *total = std::move(all);
    return images;
  }
  return translateErrors(
      [&] { return renderCameras(volume.impl(), settings, nullptr, frame_stats, total, progress); });
}

std::vector<Image> renderFrames(const Volume& volume, const std::vector<Options>& frames, std::vector<Stats>* stats,
                                const ProgressCallback& progress) {
  return translateErrors([&] {
    if (frames.empty()) return std::vector<Image>{};
    std::vector<CameraSpec> cams;
    for (const Options& f : frames) cams.push_back(parseRenderFlags(f.items()).settings.camera);
    if (stats) stats->clear();
    return renderCameras(volume.impl(), frames.front(), &cams, stats, nullptr, progress);
  });
}

void checkRenderSettings(const Options& settings) {
  translateErrors([&] { parseRenderFlags(settings.items()).cameras(); });
}

void saveImage(const std::string& path, const Image& image, const Options& settings) {
  translateErrors([&] {
    const RenderRequest r = parseRenderFlags(settings.items());
    ImageRGBA img;
    img.width = image.width;
    img.height = image.height;
    img.rgba = image.rgba;
    if (img.rgba.size() != size_t(img.width) * size_t(img.height) * 4)
      throw InputError(fmt("'", path, "': the image holds ", img.rgba.size(), " floats, not ", img.width, "x",
                           img.height, "x4"));
    checkImagePath(path);
    writeImage(path, img, r.settings.background);
  });
}

void checkSavePath(const std::string& path) {
  translateErrors([&] { checkImagePath(path); });
}

}  // namespace clvr
