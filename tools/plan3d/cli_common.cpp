#include "cli_common.hpp"

#include <iostream>

#include "core/error.hpp"

namespace plan3d::cli {

void say(const std::string& line) { std::cout << line << std::endl; }

void addBudgetAliases(CLI::App& cmd, Budget& budget) {
  cmd.add_option_function<double>(
      "--budget-m", [&budget](double v) { budget = {Budget::Kind::kDistance, v}; },
      "travel budget (m); the same as --budget-kind distance --budget");
  cmd.add_option_function<double>(
         "--budget-s", [&budget](double v) { budget = {Budget::Kind::kTime, v}; },
         "flight-time budget (s, the view time included); the same as --budget-kind time --budget")
      ->excludes("--budget-m");
}

Preparation::Progress scoringProgress() {
  return [](const std::string& stage, size_t done, size_t total) {
    if (stage == "scoring" && (done == total || done % 1024 == 0))
      std::cerr << "\rscoring " << done << "/" << total << (done == total ? "\n" : "") << std::flush;
  };
}

Json graphSummary(Preparation& p, bool list) {
  const ViewpointGraph& g = p.graph();
  const GraphBuildStats& s = p.stats();
  Json j;
  j["scene"] = p.job().scene.name;
  j["candidates"] = g.nodeCount();
  j["edges"] = g.edges.size();
  j["rrt_edges"] = g.rrt_paths.size();
  j["connected_components"] = g.componentCount();
  j["largest_component"] = g.largestComponentSize();
  j["graph_source"] = p.graphLoaded() ? "file " + p.options().graph_file : "built";
  j["scoring_s"] = s.scoring.seconds;
  j["rays_per_s"] = s.scoring.raysPerSecond();
  j["motions_s"] = s.motions_s;
  j["memory_bytes"] = s.memory_bytes;
  size_t obs_bytes = 0;
  for (const auto& o : g.observations) obs_bytes += o.memoryBytes();
  j["observation_bytes_per_candidate"] = g.nodeCount() ? obs_bytes / g.nodeCount() : 0;
  j["normals"] = s.normals;
  j["surface_voxels"] = g.voxel_centers_m.size();
  j["roi_nonfree_voxels"] = g.roi_nonfree_voxels;
  j["voxel_size_m"] = g.voxel_size_m;
  j["integration_s"] = p.integrationSeconds();
  j["timings_s"] = {{"grid", s.grid_s}, {"surface", s.surface_s}, {"candidates", s.candidates_s},
                    {"scoring", s.scoring.seconds}, {"motions", s.motions_s}};
  j["candidate_sources"] = {{"grown", s.from_growth}, {"random", s.from_random}, {"meander", s.from_meander},
                            {"seeds_used", s.seeds_used}, {"seeds_dropped", s.seeds_dropped}};
  j["motion_pairs"] = {{"pairs", s.motions.pairs}, {"unmatchable", s.motions.unmatchable},
                       {"straight", s.motions.straight}, {"rrt", s.motions.rrt}, {"rrt_failed", s.motions.rrt_failed}};
  if (list) {
    Json c = Json::array();
    for (size_t i = 0; i < g.nodeCount(); ++i) {
      Json v = toJson(g.views[i]);
      v["information"] = g.observations[i].totalInformation();
      v["voxels"] = g.observations[i].voxelCount();
      v["degree"] = g.degree(static_cast<uint32_t>(i));
      c.push_back(v);
    }
    j["candidate_list"] = c;
  }
  return j;
}

}  // namespace plan3d::cli
