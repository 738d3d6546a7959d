// plan3d plan: map -> graph -> a plan within the budget (plan.json), rechecked before output.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "core/timer.hpp"
#include "io/options_json.hpp"
#include "io/plan_json.hpp"

namespace plan3d::cli {
namespace {

// plan.json -> plan.rejected.json
std::string rejectedName(const std::string& out) {
  const size_t dot = out.rfind('.');
  const size_t slash = out.rfind('/');
  const bool ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (ext ? out.substr(0, dot) : out) + ".rejected" + (ext ? out.substr(dot) : ".json");
}

std::atomic<bool> g_cancel{false};
extern "C" void onInterrupt(int) { g_cancel = true; }

struct Args {
  PrepareOptions prepare;
  PlanJobOptions plan;
  std::string out = "out/plan.json";
  std::string json;
};

void run(const Args& a) {
  Stopwatch total;
  a.plan.check();  // bad options fail before any work
  Preparation p(a.prepare, scoringProgress());
  PlannerControl control;
  g_cancel = false;
  control.cancel = &g_cancel;
  // Ctrl-C: while preparing, stops with an error naming the stage; while planning, the best plan
  // so far, marked cancelled.
  p.setStop(control);
  std::signal(SIGINT, onInterrupt);
  const PlanJobResult r = planJob(p, a.plan, control);
  std::signal(SIGINT, SIG_DFL);
  const Plan& plan = r.plan;
  Json pj = planToJson(plan, r.check_errors);
  pj["options"] = {{"prepare", optionsToJson(a.prepare)}, {"plan", optionsToJson(a.plan)}};
  // A plan that fails its safety recheck is never written where a plan is expected: at most as
  // a clearly named rejected file, for inspection.
  const std::string written = a.out.empty() ? "" : r.check_errors.empty() ? a.out : rejectedName(a.out);
  if (!written.empty()) writeJsonFile(written, pj);
  if (!a.json.empty()) {
    Json s = graphSummary(p, false);
    s["plan"] = pj;
    s["plan"].erase("segments");
    s["total_s"] = total.seconds();
    writeJsonFile(a.json, s);
  }
  const ViewpointGraph& g = p.graph();
  const size_t captures = plan.captures();
  const double share = plan.surface_voxels ? 100.0 * plan.roi_voxels_observed / plan.surface_voxels : 0.0;
  char line[1024];
  std::snprintf(line, sizeof(line),
                "plan: %s (grown from %s) on %s, status %s\n"
                "views: %zu (%zu capture, %zu matching); length %.0f m; flight time %.0f s (%.0f s with %.0f s per view);"
                " budget %.0f %s\n"
                "objective %.1f; ROI surface voxels observed %zu of %zu (%.1f%%)\n"
                "graph %zu candidates, %zu edges (%s); planning %.2f s; recheck %s\n"
                "wrote %s (%.1f s total)",
                plan.method.c_str(), plan.seed.c_str(), p.job().scene.name.c_str(), toString(plan.status),
                plan.viewpoints.size(), captures, plan.viewpoints.size() - captures, plan.length_m, plan.flight_time_s,
                plan.total_time_s, a.plan.assembly.trajectory.view_time_s, plan.budget.value,
                plan.budget.unit().c_str(), plan.objective, plan.roi_voxels_observed, plan.surface_voxels, share,
                g.nodeCount(), g.edges.size(), p.graphLoaded() ? "loaded" : "built", plan.planning_s,
                r.check_errors.empty() ? "ok" : "FAILED", written.c_str(), total.seconds());
  say(line);
  if (!r.check_errors.empty()) {
    for (const auto& e : r.check_errors) std::fprintf(stderr, "recheck: %s\n", e.c_str());
    throw std::runtime_error("the plan failed its safety recheck: no plan written (the rejected one is " + written +
                             ")");
  }
}

}  // namespace

void addPlanCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan a flight within a budget (map, graph, optimiser, plan.json)");
  bindFields(*cmd, args->prepare);
  bindFields(*cmd, args->plan);
  cmd->get_option("--method")->description(planMethodHelp());
  addBudgetAliases(*cmd, args->plan.budget);
  cmd->add_option("--out", args->out, "plan file to write")->capture_default_str();
  cmd->add_option("--json", args->json, "JSON summary to write");
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
