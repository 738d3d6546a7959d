// plan3d graph: map -> candidate viewpoints -> scores -> motions; a graph file + JSON summary.
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "core/timer.hpp"

namespace plan3d::cli {
namespace {

struct Args {
  SiteArgs site;
  ScanArgs scan;
  GraphArgs graph;
  std::string map_file;
  std::string out = "out/graph.bin";
  std::string json;
  bool list = false;
};

void run(const Args& a) {
  Stopwatch total;
  const Prepared p = prepare(a.site, a.scan, a.graph, a.map_file, "", true);
  if (!a.out.empty()) saveGraph(p.graph, a.out);
  const Json j = graphSummary(p, a.list);
  if (!a.json.empty()) writeJsonFile(a.json, j);
  char line[1024];
  std::snprintf(line, sizeof(line),
                "graph: %s, %zu candidates, %zu edges (%zu by RRT*), %zu components (largest %zu)\n"
                "scoring %.1f s (%.1f Mrays/s, normals: %s), motions %.1f s; %zu ROI surface voxels\n"
                "wrote %s%s%s (%.1f s total)",
                p.job.scene.name.c_str(), p.graph.nodeCount(), p.graph.edges.size(), p.graph.rrt_paths.size(),
                p.graph.componentCount(), p.graph.largestComponentSize(), p.stats.scoring.seconds,
                p.stats.scoring.raysPerSecond() / 1e6, p.stats.normals.c_str(), p.stats.motions_s,
                p.graph.voxel_centers_m.size(), a.out.c_str(), a.json.empty() ? "" : " and ", a.json.c_str(),
                total.seconds());
  say(line);
}

}  // namespace

void addGraphCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("graph", "Build the candidate viewpoint graph: candidates, scores, motions");
  args->site.add(*cmd);
  args->scan.add(*cmd);
  args->graph.add(*cmd);
  cmd->add_option("--map", args->map_file, "reuse a saved map (.ot) instead of integrating the scan");
  cmd->add_option("--out", args->out, "graph file to write")->capture_default_str();
  cmd->add_option("--json", args->json, "JSON summary to write");
  cmd->add_flag("--list", args->list, "add every candidate's pose and score to the JSON");
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
