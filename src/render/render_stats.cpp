// Stats as JSON.
#include "render/render_stats.h"

#include <algorithm>

namespace clvr {

nlohmann::json RenderStats::toJson() const {
  nlohmann::json j;
  j["time_s"] = {{"total", total_s},   {"io", io_s},           {"upload", upload_s},
                 {"kernel", kernel_s}, {"composite", composite_s}, {"partition", partition_s},
                 {"fetch_wait", fetch_wait_s}, {"assemble", assemble_s}, {"cells", cells_s},
                 {"setup", setup_s}};
  j["bytes_read"] = bytes_read;
  j["bricks_filled"] = bricks_filled;
  j["bytes_uploaded"] = bytes_uploaded;
  j["bytes_contributing"] = bytes_contributing;
  nlohmann::json culled = nlohmann::json::object();
  for (const auto& [reason, n] : blocks_culled) culled[reason] = n;
  nlohmann::json lod = nlohmann::json::object();
  for (const auto& [level, n] : blocks_by_lod) lod[std::to_string(level)] = n;
  std::map<std::string, int> sizes;
  for (const auto& s : block_sizes) sizes[std::to_string(s[0]) + "x" + std::to_string(s[1]) + "x" + std::to_string(s[2])]++;
  j["blocks"] = {{"total", blocks_total}, {"rendered", blocks_rendered},
                 {"contributing", blocks_contributing}, {"ungated", blocks_ungated},
                 {"culled", culled},   {"lod", lod},
                 {"sizes", sizes}};
  j["device_mem_peak"] = device_mem_peak;
  j["device_mem_limit"] = device_mem_limit;
  j["host_mem_peak"] = host_mem_peak;
  j["samples"] = samples;
  j["device"] = device;
  j["storage"] = storage;
  if (!kernel.empty()) j["kernel"] = kernel;
  j["slots"] = slots;
  j["warnings"] = warnings;
  j["input"] = {{"mode", input_mode}, {"bytes_decoded", input_bytes_decoded}};
  nlohmann::json times = nlohmann::json::array();
  double measured = 0.0;
  for (const BlockTiming& b : block_times) {
    times.push_back({{"leaf", b.leaf}, {"predicted_s", b.predicted_s}, {"measured_s", b.measured_s}, {"host_s", b.host_s},
                     {"kernel_s", b.kernel_s}, {"composite_s", b.composite_s}, {"io_s", b.io_s},
                     {"read_at_s", {b.read_from_s, b.read_to_s}}, {"hinted_at_s", b.hinted_at_s},
                     {"upload_s", b.upload_s}, {"rays", b.rays}, {"samples", b.samples}, {"skipped", b.skipped},
                     {"hits", b.hits}, {"spread", b.spread}, {"samples_taken", b.samples_taken},
                     {"disk_reads", b.disk_reads}, {"bytes_read", b.bytes_read}, {"bytes_cached", b.bytes_cached},
                     {"bytes_uploaded", b.bytes_uploaded}, {"bytes", b.bytes}});
    measured += b.measured_s;
  }
  j["blocks"]["times"] = times;
  j["cost"] = {{"model", cost_model},
               {"predicted_s", predicted_s},
               {"frame_predicted_s", frame_predicted_s},
               {"read_ahead_threads", read_threads},
               {"measured_s", measured}};
  return j;
}

nlohmann::json sequenceJson(const std::vector<RenderStats>& frames) {
  RenderStats sum;
  for (const RenderStats& f : frames) {
    sum.total_s += f.total_s, sum.io_s += f.io_s, sum.upload_s += f.upload_s, sum.kernel_s += f.kernel_s;
    sum.composite_s += f.composite_s, sum.partition_s += f.partition_s;
    sum.fetch_wait_s += f.fetch_wait_s, sum.assemble_s += f.assemble_s, sum.cells_s += f.cells_s;
    sum.setup_s += f.setup_s;
    sum.bytes_read += f.bytes_read, sum.bricks_filled += f.bricks_filled, sum.bytes_uploaded += f.bytes_uploaded;
    sum.bytes_contributing += f.bytes_contributing, sum.samples += f.samples;
    sum.blocks_total = f.blocks_total;
    sum.blocks_rendered += f.blocks_rendered, sum.blocks_contributing += f.blocks_contributing;
    sum.blocks_ungated += f.blocks_ungated;
    for (const auto& [reason, n] : f.blocks_culled) sum.blocks_culled[reason] += n;
    for (const auto& [level, n] : f.blocks_by_lod) sum.blocks_by_lod[level] += n;
    sum.warnings.insert(sum.warnings.end(), f.warnings.begin(), f.warnings.end());
    sum.device_mem_peak = std::max(sum.device_mem_peak, f.device_mem_peak);
    sum.device_mem_limit = f.device_mem_limit;
    sum.host_mem_peak = std::max(sum.host_mem_peak, f.host_mem_peak);
    sum.device = f.device, sum.storage = f.storage, sum.slots = std::max(sum.slots, f.slots);
    sum.block_sizes = f.block_sizes;  // the partition's, the same every frame
    sum.read_threads = std::max(sum.read_threads, f.read_threads);
  }
  nlohmann::json j = sum.toJson();
  j["frames"] = nlohmann::json::array();
  for (const RenderStats& f : frames) j["frames"].push_back(f.toJson());
  return j;
}

}  // namespace clvr
