// plan3d map: scene -> initial scan -> occupancy map (.ot) + JSON summary.
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "core/timer.hpp"
#include "io/colmap.hpp"

namespace plan3d::cli {
namespace {

struct MapArgs {
  PrepareOptions prepare;
  std::string out = "out/map.ot";
  std::string json;
  std::string export_colmap;
  std::string export_format = "binary";
};

Json mapSummary(const Job& job, const InitialScan& scan, const OccupancyMap& map, double integration_s) {
  const VoxelCounts counts = map.counts(job.roi);
  Json j;
  j["scene"] = job.scene.name;
  j["source"] = scan.source;
  j["resolution_m"] = map.resolution();
  j["max_range_m"] = map.params().max_range_m;
  j["roi"] = toJson(job.roi);
  j["flight_space"] = toJson(job.space);
  j["counts"] = toJson(counts);
  j["images"] = scan.images.size();
  j["images_skipped"] = scan.skipped;
  j["integration_s"] = integration_s;
  j["integration_s_per_image"] = scan.images.empty() ? 0.0 : integration_s / scan.images.size();
  j["tree_nodes"] = map.tree().size();
  j["memory_bytes"] = map.tree().memoryUsage();
  Json views = Json::array();
  for (const ViewPose& v : scan.views) views.push_back(toJson(v));
  j["views"] = views;
  return j;
}

void run(const MapArgs& a) {
  Preparation p(a.prepare);
  const Job& job = p.job();
  Stopwatch total;
  const InitialScan& scan = p.scan();
  const OccupancyMap& map = p.map();
  const double integration_s = p.integrationSeconds();
  if (!a.out.empty()) map.save(a.out);
  if (!a.export_colmap.empty()) {
    writeColmapWorkspace(a.export_colmap, scan.images, a.export_format == "binary");
  }
  const Json j = mapSummary(job, scan, map, integration_s);
  if (!a.json.empty()) writeJsonFile(a.json, j);
  const Json& c = j["counts"];
  char line[512];
  std::snprintf(line, sizeof(line),
                "map: %s, %zu images (%s), %.2f s integration (%.3f s/image), %zu tree nodes\n"
                "ROI voxels: %zu free, %zu occupied, %zu unknown (%.1f%% known)\n"
                "wrote %s%s%s (%.1f s total)",
                job.scene.name.c_str(), scan.images.size(), scan.source.c_str(), integration_s,
                j["integration_s_per_image"].get<double>(), map.tree().size(), c["free"].get<size_t>(),
                c["occupied"].get<size_t>(), c["unknown"].get<size_t>(),
                100.0 * (1.0 - double(c["unknown"].get<size_t>()) / std::max<size_t>(1, c["total"].get<size_t>())),
                a.out.c_str(), a.json.empty() ? "" : " and ", a.json.c_str(), total.seconds());
  say(line);
}

}  // namespace

void addMapCommand(CLI::App& app, int* /*threads*/) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* cmd = app.add_subcommand("map", "Fly the initial pattern (or read a COLMAP workspace) and build the occupancy map");
  bindFields(*cmd, args->prepare, kMapKeys);
  cmd->add_option("--out", args->out, "map file to write (.ot)")->capture_default_str();
  cmd->add_option("--json", args->json, "JSON summary to write");
  cmd->add_option("--export-colmap", args->export_colmap,
                  "also write the (simulated) scan as a COLMAP dense workspace to this folder");
  cmd->add_option("--export-format", args->export_format, "COLMAP model format: binary|text")
      ->check(CLI::IsMember({"binary", "text"}))
      ->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
