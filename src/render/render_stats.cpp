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
  nlohmann::json times = nlohmann::json::array();
  double measured = 0.0;
  for (const BlockTiming& b : block_times) {
    times.push_back({{"leaf", b.leaf}, {"predicted_s", b.predicted_s}, {"measured_s", b.measured_s},
                     {"kernel_s", b.kernel_s}, {"io_s", b.io_s}, {"upload_s", b.upload_s}, {"rays", b.rays},
                     {"samples", b.samples}, {"skipped", b.skipped}, {"bytes", b.bytes}});
    measured += b.measured_s;
  }
  j["blocks"]["times"] = times;
  j["cost"] = {{"model", cost_model}, {"predicted_s", predicted_s}, {"measured_s", measured}};
  return j;
}

}  // namespace clvr
