// plan3d plan: map -> graph -> a plan within the budget (plan.json), rechecked before output.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "core/timer.hpp"
#include "io/plan_json.hpp"
#include "pipeline/plan_job.hpp"

namespace plan3d::cli {
namespace {

std::atomic<bool> g_cancel{false};
extern "C" void onInterrupt(int) { g_cancel = true; }

struct Args {
  SiteArgs site;
  ScanArgs scan;
  GraphArgs graph;
  std::string map_file, graph_file;
  std::string out = "out/plan.json";
  std::string json;
  std::string method = "recursive";
  std::optional<double> budget_m, budget_s;
  std::string home;
  double time_limit_s = 0;
  bool plain = false;
  bool no_improve = false;
  int local_search_moves = 1000;
  std::string objective = ObjectiveParams{}.model;
  int pattern_views = 20;
  std::optional<double> pattern_radius_m, pattern_altitude_m, pattern_extent_m;
  double milp_time_s = 60;
};

PlanJobOptions toOptions(const Args& a) {
  PlanJobOptions o;
  o.method = a.method;
  if (a.budget_m && a.budget_s) throw InputError("--budget-s", toText(*a.budget_s), "give either --budget-m or --budget-s");
  if (a.budget_s) {
    o.budget = {Budget::Kind::kTime, *a.budget_s};
  } else {
    o.budget = {Budget::Kind::kDistance, a.budget_m ? *a.budget_m : 900.0};
  }
  if (!a.home.empty()) {
    std::vector<double> v;
    std::stringstream s(a.home);
    std::string item;
    while (std::getline(s, item, ',')) {
      try {
        v.push_back(std::stod(item));
      } catch (const std::exception&) {
        throw InputError("--home", a.home, "\"" + item + "\" is not a number (expected x,y,z)");
      }
    }
    if (v.size() != 3) throw InputError("--home", a.home, "expected x,y,z");
    o.home_m = Vec3(v[0], v[1], v[2]);
  }
  o.time_limit_s = a.time_limit_s;
  o.lazy = !a.plain;
  o.improve = !a.no_improve;
  o.local_search_moves = a.local_search_moves;
  o.objective.model = a.objective;
  o.pattern_views = a.pattern_views;
  o.pattern_radius_m = a.pattern_radius_m;
  o.pattern_altitude_m = a.pattern_altitude_m;
  o.pattern_extent_m = a.pattern_extent_m;
  o.milp.time_limit_s = a.milp_time_s;
  o.assembly.alpha = a.graph.alpha;
  o.check();
  return o;
}

void run(const Args& a) {
  Stopwatch total;
  const PlanJobOptions options = toOptions(a);  // bad options fail before any work
  Prepared p = prepare(a.site, a.scan, a.graph, a.map_file, a.graph_file, true);
  PlannerControl control;
  g_cancel = false;
  control.cancel = &g_cancel;
  std::signal(SIGINT, onInterrupt);  // Ctrl-C: the best plan so far, marked cancelled
  const PlanJobResult r = planJob(p.job, p.graph, *p.space, *p.scoring, p.graph_options, options, control);
  std::signal(SIGINT, SIG_DFL);
  const Plan& plan = r.plan;
  const Json pj = planToJson(plan, r.check_errors);
  if (!a.out.empty()) writeJsonFile(a.out, pj);
  if (!a.json.empty()) {
    Json s = graphSummary(p, false);
    s["plan"] = pj;
    s["plan"].erase("segments");
    s["seed"] = r.seed;
    s["total_s"] = total.seconds();
    writeJsonFile(a.json, s);
  }
  const size_t captures = plan.captures();
  const double share = plan.surface_voxels ? 100.0 * plan.roi_voxels_observed / plan.surface_voxels : 0.0;
  char line[1024];
  std::snprintf(line, sizeof(line),
                "plan: %s (grown from %s) on %s, status %s\n"
                "views: %zu (%zu capture, %zu matching); length %.0f m; flight time %.0f s (%.0f s with %.0f s per view);"
                " budget %.0f %s\n"
                "objective %.1f; ROI surface voxels observed %zu of %zu (%.1f%%)\n"
                "graph %zu candidates, %zu edges; planning %.2f s; recheck %s\n"
                "wrote %s (%.1f s total)",
                plan.method.c_str(), r.seed.c_str(), p.job.scene.name.c_str(), toString(plan.status), plan.viewpoints.size(), captures,
                plan.viewpoints.size() - captures, plan.length_m, plan.flight_time_s, plan.total_time_s,
                options.trajectory.view_time_s, plan.budget.value, plan.budget.unit().c_str(), plan.objective,
                plan.roi_voxels_observed, plan.surface_voxels, share, p.graph.nodeCount(), p.graph.edges.size(),
                plan.planning_s, r.check_errors.empty() ? "ok" : "FAILED", a.out.c_str(), total.seconds());
  say(line);
  if (!r.check_errors.empty()) {
    for (const auto& e : r.check_errors) std::fprintf(stderr, "recheck: %s\n", e.c_str());
    throw std::runtime_error("the plan failed its recheck (written with check.ok = false)");
  }
}

}  // namespace

void addPlanCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan a flight within a budget (map, graph, optimiser, plan.json)");
  args->site.add(*cmd);
  args->scan.add(*cmd);
  args->graph.add(*cmd);
  std::string methods;
  for (const auto& m : planMethods()) methods += (methods.empty() ? "" : "|") + m;
  cmd->add_option("--method", args->method, methods)->capture_default_str();
  cmd->add_option("--budget-m", args->budget_m, "travel budget (m), default 900");
  cmd->add_option("--budget-s", args->budget_s, "flight-time budget (s), 3 s per view included");
  cmd->add_option("--home", args->home, "take-off and landing position x,y,z (m); default: the best viewpoint");
  cmd->add_option("--time-limit", args->time_limit_s, "stop planning after this many seconds (0: none)");
  cmd->add_flag("--plain", args->plain, "plain instead of lazy gain evaluation");
  cmd->add_flag("--no-improve", args->no_improve, "skip 2-opt, budget filling and local search (ablation)");
  cmd->add_option("--local-search", args->local_search_moves, "local search moves for recursive (0: none)")
      ->capture_default_str();
  cmd->add_option("--objective", args->objective,
                  "best-views (a voxel is worth the mean of its xi best views) | paper (Eq. 4: min(1, sum)) | "
                  "uncertainty (Eq. 4, caps from observation counts)")
      ->capture_default_str();
  cmd->add_option("--pattern-views", args->pattern_views, "views of a circle/meander/hemisphere")->capture_default_str();
  cmd->add_option("--pattern-radius", args->pattern_radius_m, "circle/hemisphere radius (m)");
  cmd->add_option("--pattern-altitude", args->pattern_altitude_m, "circle/meander altitude above ground (m)");
  cmd->add_option("--pattern-extent", args->pattern_extent_m, "meander extent (m)");
  cmd->add_option("--milp-time", args->milp_time_s, "MILP time limit (s)")->capture_default_str();
  cmd->add_option("--map", args->map_file, "reuse a saved map (.ot)");
  cmd->add_option("--graph", args->graph_file, "reuse a saved graph (from plan3d graph)");
  cmd->add_option("--out", args->out, "plan file to write")->capture_default_str();
  cmd->add_option("--json", args->json, "JSON summary to write");
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
