// clvr::convert: the divider and the pyramid, built under a partial name and
// renamed together, so the output appears complete or not at all.
#include <chrono>
#include <filesystem>

#include <unistd.h>

#include "api/api_errors.h"
#include "api/input_flags.h"
#include "io/converting_reader.h"
#include "store/pyramid.h"
#include "store/stale_debris.h"
#include "util/error.h"

namespace clvr {
namespace {

/// The pass's callback: `stage` of the conversion in Progress form.
ProgressFn stageProgress(const ProgressCallback& cb, const char* stage) {
  if (!cb) return {};
  return [&cb, stage](uint64_t done, uint64_t total) { cb(Progress{stage, "bytes", done, total, 1, 1}); };
}

std::string nonFiniteNote(const RegionReader& reader) {
  const auto* conv = dynamic_cast<const ConvertingReader*>(&reader);
  if (!conv || !conv->nonFinite().scanned) return "";
  const NonFiniteReport nf = conv->nonFinite();
  return fmt("replaced ", nf.nan, " NaN and ", nf.neg_inf, " -Inf samples by ", nf.min_finite, " and ", nf.pos_inf,
             " +Inf samples by ", nf.max_finite, " (the volume's finite range)");
}

}  // namespace

ConvertResult convert(const std::string& input, const std::string& output, const Options& options,
                      const ProgressCallback& progress) {
  return translateErrors([&] {
    const auto t0 = std::chrono::steady_clock::now();
    ConvertRequest req = parseConvertFlags(options.items());
    ConvertResult result;
    for (const std::string& d : removeStaleDebris(output))
      result.notes.push_back(fmt("removed '", d, "', left by a conversion that was killed"));
    if (std::filesystem::exists(output))
      throw InputError(fmt("'", output, "' already exists; remove it or choose another name"));
    const std::unique_ptr<RegionReader> reader = openVolume(input, req.raw);
    const std::string partial = output + ".partial-" + std::to_string(::getpid());
    try {
      ConvertOptions level0 = req.options;
      level0.progress = stageProgress(progress, "convert");
      const ConvertReport r = convertToStore(*reader, partial, level0);
      ConvertOptions pyramid = req.options;
      pyramid.progress = stageProgress(progress, "pyramid");
      result.levels = req.levels < 0 ? 0 : buildPyramid(partial, req.levels, pyramid);
      std::filesystem::rename(partial, output);
      result.bricks = r.bricks;
      result.bytes_read = r.bytes_read;
      result.bytes_written = r.bytes_written;
      result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove_all(partial, ec);
      throw;
    }
    if (const std::string note = nonFiniteNote(*reader); !note.empty()) result.notes.push_back(note);
    return result;
  });
}

}  // namespace clvr
