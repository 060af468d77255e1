// Stats as JSON.
#include "render/render_stats.h"

namespace clvr {

nlohmann::json RenderStats::toJson() const {
  nlohmann::json j;
  j["time_s"] = {{"total", total_s},   {"io", io_s},           {"upload", upload_s},
                 {"kernel", kernel_s}, {"composite", composite_s}, {"partition", partition_s}};
  j["bytes_read"] = bytes_read;
  j["bytes_contributing"] = bytes_contributing;
  nlohmann::json culled = nlohmann::json::object();
  for (const auto& [reason, n] : blocks_culled) culled[reason] = n;
  nlohmann::json lod = nlohmann::json::object();
  for (const auto& [level, n] : blocks_by_lod) lod[std::to_string(level)] = n;
  std::map<std::string, int> sizes;
  for (const auto& s : block_sizes) sizes[std::to_string(s[0]) + "x" + std::to_string(s[1]) + "x" + std::to_string(s[2])]++;
  j["blocks"] = {{"total", blocks_total}, {"rendered", blocks_rendered},
                 {"contributing", blocks_contributing}, {"culled", culled}, {"lod", lod}, {"sizes", sizes}};
  j["device_mem_peak"] = device_mem_peak;
  j["device_mem_limit"] = device_mem_limit;
  j["host_mem_peak"] = host_mem_peak;
  j["samples"] = samples;
  j["device"] = device;
  j["storage"] = storage;
  j["slots"] = slots;
  j["warnings"] = warnings;
  j["input"] = {{"mode", input_mode}, {"bytes_decoded", input_bytes_decoded}};
  return j;
}

}  // namespace clvr
