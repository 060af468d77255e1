// clvr::render and clvr::renderFrames over renderOpenCL (or the reference).
#include <optional>

#include "api/api_errors.h"
#include "api/render_flags.h"
#include "api/volume_impl.h"
#include "cl/device_context.h"
#include "image/image_writer.h"
#include "render/cl_renderer.h"
#include "render/reference_renderer.h"
#include "util/error.h"

namespace clvr {
namespace {

Stats toStats(const RenderStats& st) {
  Stats s;
  s.total_s = st.total_s;
  s.blocks_total = st.blocks_total;
  s.blocks_rendered = st.blocks_rendered;
  s.bytes_read = st.bytes_read;
  s.device_mem_peak = st.device_mem_peak;
  s.samples = st.samples;
  s.device = st.device;
  s.warnings = st.warnings;
  s.json = st.toJson().dump(2);
  return s;
}

/// Renders one frame; `dev` is opened on the first OpenCL frame and kept.
Image renderOne(const Volume::Impl& vol, const Options& settings, std::optional<DeviceContext>& dev,
                Stats* stats, const ProgressCallback& progress, int frame, int frames) {
  RenderRequest r = parseRenderFlags(settings.items());
  resolveForVolume(r, *vol.levels[0], vol.demo);
  if (progress)
    r.settings.progress = [&](uint64_t done, uint64_t total) {
      progress(Progress{"render", "blocks", done, total, frame, frames});
    };
  RenderStats st;
  ImageRGBA img;
  if (r.reference) {
    img = renderReference(*vol.levels[0], r.settings, &st);
  } else {
    if (!dev) dev.emplace(r.device);
    std::vector<const BrickSource*> levels;
    for (const auto& l : vol.levels) levels.push_back(l.get());
    img = renderOpenCL(levels, *dev, r.settings, &st);
  }
  if (stats) *stats = toStats(st);
  return Image{img.width, img.height, std::move(img.rgba)};
}

}  // namespace

Image render(const Volume& volume, const Options& settings, Stats* stats, const ProgressCallback& progress) {
  return translateErrors([&] {
    std::optional<DeviceContext> dev;
    return renderOne(volume.impl(), settings, dev, stats, progress, 1, 1);
  });
}

std::vector<Image> renderFrames(const Volume& volume, const std::vector<Options>& frames, std::vector<Stats>* stats,
                                const ProgressCallback& progress) {
  return translateErrors([&] {
    std::optional<DeviceContext> dev;
    std::vector<Image> images;
    if (stats) stats->assign(frames.size(), Stats{});
    for (size_t i = 0; i < frames.size(); ++i)
      images.push_back(renderOne(volume.impl(), frames[i], dev, stats ? &(*stats)[i] : nullptr, progress,
                                 int(i) + 1, int(frames.size())));
    return images;
  });
}

void checkRenderSettings(const Options& settings) {
  translateErrors([&] { parseRenderFlags(settings.items()); });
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
