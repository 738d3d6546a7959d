#include "pipeline/plan_job.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "planning/optimizers.hpp"

namespace plan3d {
namespace {

// The graph a plan is made on: the prepared one, or a copy with the home and pattern nodes.
struct PlanGraph {
  const ViewpointGraph* graph = nullptr;
  ViewpointGraph copy;
  std::optional<uint32_t> home;
  std::vector<uint32_t> pattern_nodes;
};

PlanGraph makePlanGraph(Preparation& prep, const PlanMethod& method, const PlanJobOptions& o) {
  PlanGraph pg;
  const ViewpointGraph& base = prep.graph();
  const bool pattern = method.kind == PlanMethod::Kind::kPattern;
  if (!pattern && !o.home_m) {
    pg.graph = &base;
    return pg;
  }
  pg.copy = base;
  pg.graph = &pg.copy;
  const FreeSpace& space = prep.space();
  const GraphOptions& graph_options = prep.graphOptions();
  // The home node: joined to its nearest nodes whatever they see.
  if (o.home_m) {
    if (!space.validator->valid(*o.home_m))
      throw InputError("home", toText(o.home_m->x()) + "," + toText(o.home_m->y()) + "," + toText(o.home_m->z()),
                       "is not in known free space with the drone's box (or is outside the flight space)");
    ViewPose pose;
    pose.position_m = *o.home_m;
    pg.home = addNodes(pg.copy, {pose}, {ViewObservations({}, {}, graph_options.scoring.discount)}, *space.checker,
                       graph_options.graph, false)[0];
  }
  if (pattern) {
    const Job& job = prep.job();
    const std::vector<ViewPose> poses =
        flyablePatternPoses(*method.pattern, job.roi.bounds(), job.scene.ground_z_m, o.pattern, *space.validator,
                            o.pattern.look_within_m.value_or(graph_options.scoring.max_range_m));
    pg.pattern_nodes =
        addNodes(pg.copy, poses, prep.scoring().scorer->scoreAll(poses), *space.checker, graph_options.graph, true);
    // Flown view to view: each joined to its nearest matchable pattern views where the line is free.
    joinNearestStraight(pg.copy, pg.pattern_nodes, kPatternNeighbours, *space.checker, graph_options.graph.alpha);
  }
  return pg;
}

// The pattern's tour, from and back to home if that still fits (else the pattern alone).
ViewpointPath planPattern(const PlanningProblem& problem, const PlanGraph& pg, const PlanJobOptions& o) {
  const Vec3 near = pg.home ? *o.home_m : pg.graph->views[problem.start].position_m;
  PlanningProblem pp = problem;
  if (!pg.pattern_nodes.empty()) pp.start = pp.end = pg.pattern_nodes[0];
  ViewpointPath path = patternTour(pp, pg.pattern_nodes, near, *pg.graph);
  if (pg.home && !path.views.empty()) {
    std::vector<uint32_t> with_home{*pg.home};
    with_home.insert(with_home.end(), path.views.begin(), path.views.end() - 1);
    with_home.push_back(*pg.home);
    if (pathCost(problem, with_home) <= problem.budget_m) path.views = with_home;
  }
  path.method = o.method;
  finishPath(problem, &path);
  return path;
}

PlannerControl withTimeLimit(const PlannerControl& control, double time_limit_s) {
  PlannerControl ctl = control;
  if (time_limit_s > 0) ctl.deadline = std::min(ctl.deadline, PlannerControl::withTimeLimit(time_limit_s).deadline);
  return ctl;
}

}  // namespace

void PlanJobOptions::check() const {
  findPlanMethod(method);
  budget.check();
  if (home_m && !home_m->allFinite()) throw InputError("home", "non-finite", "must be finite");
  requireNonNegative(time_limit_s, "time_limit_s");
  if (flown.size() > 100000) throw InputError("flown", toText(flown.size()) + " views", "at most 100000");
  for (size_t i = 0; i < flown.size(); ++i) flown[i].check("flown[" + toText(i) + "]");
  optimiser.check();
  objective.check();
  assembly.trajectory.check();
  pattern.check();
}

PlanJobResult planJob(Preparation& prep, const PlanJobOptions& o, const PlannerControl& control,
                      const ViewpointPath* published) {
  o.check();
  const PlanMethod& method = findPlanMethod(o.method);
  Stopwatch watch;
  const PlanGraph pg = makePlanGraph(prep, method, o);
  const ViewpointGraph& graph = *pg.graph;
  const size_t base_nodes = prep.graph().nodeCount();

  Objective objective(graph, o.objective);
  if (!o.flown.empty()) objective.setGained(prep.scoring().scorer->scoreAll(o.flown));
  const TravelDistances travel(graph, o.optimiser.distanceCacheSources(graph.nodeCount()));
  PlanningProblem problem{objective, travel, 0, 0, 0.0, 0.0, {}};
  problem.budget_m = o.budget.optimizerBudget_m(o.assembly.trajectory);
  problem.view_cost_m = o.budget.optimizerViewCost_m(o.assembly.trajectory);
  problem.allowed.assign(graph.nodeCount(), 0);
  if (method.kind == PlanMethod::Kind::kPattern) {
    for (uint32_t v : pg.pattern_nodes) problem.allowed[v] = 1;
  } else {
    std::fill(problem.allowed.begin(), problem.allowed.begin() + static_cast<long>(base_nodes), 1);
  }
  problem.start = problem.end = pg.home ? *pg.home : bestStartView(objective);

  // A path handed over spent part of the time limit already.
  const PlannerControl ctl = withTimeLimit(
      control, published && o.time_limit_s > 0 ? std::max(1e-3, o.time_limit_s - published->seconds) : o.time_limit_s);
  PlanJobResult result;
  double published_s = 0;  // planning time of a path handed over: part of this method's
  ViewpointPath path;
  if (method.kind == PlanMethod::Kind::kPattern) {
    path = planPattern(problem, pg, o);
  } else {
    if (published) {
      if (method.improves.empty() || published->method != method.improves)
        throw std::logic_error("planJob: " + o.method + " does not improve " + published->method + "'s path");
      // Of this problem: its nodes, start and end, within its budget.
      for (uint32_t v : published->views)
        if (v >= graph.nodeCount())
          throw std::logic_error("planJob: published path's node " + toText(v) + " is not in the graph (" +
                                 toText(graph.nodeCount()) + " nodes)");
      if (published->views.empty() || published->views.front() != problem.start ||
          published->views.back() != problem.end || pathCost(problem, published->views) > problem.budget_m + 1e-6)
        throw std::logic_error("planJob: published path does not start and end at this problem's start, or is over "
                               "its budget");
      path = *published;
      published_s = published->seconds;
    } else {
      Stopwatch run_watch;
      path = method.run(problem, o.optimiser, ctl);
      path.method = method.improves.empty() ? o.method : method.improves;
      path.seconds = run_watch.seconds();
    }
    result.published = path;
  }
  std::string seed = o.method;
  if (method.improve && path.views.size() >= 2)
    method.improve(problem, o.optimiser, ctl, &path, &seed);
  path.method = o.method;
  path.seconds = watch.seconds() + published_s;

  PlanOptions assembly = o.assembly;
  assembly.alpha = prep.graphOptions().graph.alpha;
  result.plan = assemblePlan(problem, path, o.budget, assembly);
  result.plan.planning_s = watch.seconds() + published_s;
  result.plan.objective_model = o.objective.model;
  result.graph_nodes = graph.nodeCount();
  result.plan.seed = seed;
  result.plan.origin = prep.job().origin;  // the frame its positions are in, on WGS84
  if (pg.home) {
    for (PlanViewpoint& v : result.plan.viewpoints)
      if (v.node == *pg.home) v.type = PlanViewpoint::Type::kHome;
  }
  result.check_errors = checkPlan(result.plan, graph, *prep.space().checker, assembly);
  return result;
}

}  // namespace plan3d
