// plan3d graph: map -> candidate viewpoints -> scores -> motions; a graph file + JSON summary.
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "core/timer.hpp"

namespace plan3d::cli {
namespace {

struct Args {
  PrepareOptions prepare;
  std::string out = "out/graph.bin";
  std::string json;
  bool list = false;
};

void run(const Args& a) {
  Stopwatch total;
  Preparation p(a.prepare, scoringProgress());
  const ViewpointGraph& g = p.graph();
  const GraphBuildStats& s = p.stats();
  if (!a.out.empty()) saveGraph(g, a.out);
  const Json j = graphSummary(p, a.list);
  if (!a.json.empty()) writeJsonFile(a.json, j);
  char line[1024];
  std::snprintf(line, sizeof(line),
                "graph: %s, %zu candidates, %zu edges (%zu by RRT*), %zu components (largest %zu)\n"
                "scoring %.1f s (%.1f Mrays/s, normals: %s, unknown voxels: rule %s, factor %g), motions %.1f s; "
                "%zu ROI surface voxels\n"
                "wrote %s%s%s (%.1f s total)",
                p.job().scene.name.c_str(), g.nodeCount(), g.edges.size(), g.rrt_paths.size(), g.componentCount(),
                g.largestComponentSize(), s.scoring.seconds, s.scoring.raysPerSecond() / 1e6, s.normals.c_str(),
                enumName(a.prepare.graph.scoring.unknown_rule), a.prepare.graph.scoring.unknown_factor, s.motions_s, g.voxel_centers_m.size(), a.out.c_str(), a.json.empty() ? "" : " and ", a.json.c_str(),
                total.seconds());
  say(line);
}

}  // namespace

void addGraphCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("graph", "Build the candidate viewpoint graph: candidates, scores, motions");
  bindFields(*cmd, args->prepare, kGraphKeys);
  cmd->add_option("--out", args->out, "graph file to write")->capture_default_str();
  cmd->add_option("--json", args->json, "JSON summary to write");
  cmd->add_flag("--list", args->list, "add every candidate's pose and score to the JSON");
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
