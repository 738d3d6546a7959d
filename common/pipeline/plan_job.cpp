#include "pipeline/plan_job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "scene/capture.hpp"

namespace plan3d {
namespace {

bool isPattern(const std::string& m) { return m == "circle" || m == "meander" || m == "hemisphere"; }

// Moves a pose into known free space: towards the ROI centre, in voxel steps, up to max_walk_m;
// it then looks at the centre from there. nullopt if no valid position is found.
std::optional<ViewPose> intoFreeSpace(const ViewPose& pose, const Vec3& centre, const PositionValidator& validator,
                                      double max_walk_m) {
  Vec3 p = pose.position_m;
  const Vec3 towards = (centre - p).normalized();
  const double step = validator.grid().resolution();
  for (double walked = 0; walked <= max_walk_m; walked += step, p += step * towards) {
    if (validator.valid(p)) return ViewPose::lookingAt(p, centre);
  }
  return std::nullopt;
}

// The closed tour through the pattern's nodes in pattern order, rotated to start at the node
// nearest `near`; as many views as fit the budget (evenly thinned out).
ViewpointPath patternTour(const PlanningProblem& base, const std::vector<uint32_t>& nodes, const Vec3& near,
                          const ViewpointGraph& g) {
  ViewpointPath path;
  path.method = "pattern";
  if (nodes.empty()) return path;
  // Only nodes connected to the first one can be flown in one tour.
  const auto d0 = base.travel.from(nodes[0]);
  size_t start_i = 0;
  double best = INFINITY;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const double d = (g.views[nodes[i]].position_m - near).norm();
    if (d < best) {
      best = d;
      start_i = i;
    }
  }
  std::vector<uint32_t> ring;
  for (size_t k = 0; k < nodes.size(); ++k) {
    const uint32_t v = nodes[(start_i + k) % nodes.size()];
    if (std::isfinite(base.travel.between(nodes[start_i], v))) ring.push_back(v);
  }
  (void)d0;
  PlanningProblem p = base;
  p.start = p.end = ring[0];
  for (size_t count = ring.size(); count >= 1; --count) {
    std::vector<uint32_t> views;
    for (size_t k = 0; k < count; ++k) views.push_back(ring[(k * ring.size()) / count]);
    views.push_back(ring[0]);
    path.views = views;
    twoOpt(p, &path);
    if (pathCost(p, path.views) <= p.budget_m) break;
  }
  finishPath(p, &path);
  return path;
}

}  // namespace

const std::vector<std::string>& planMethods() {
  static const std::vector<std::string> methods = {"recursive",   "greedy", "cost-benefit", "best-greedy",
                                                   "greedy-tour", "milp",   "exact",        "circle",
                                                   "meander",     "hemisphere"};
  return methods;
}

void PlanJobOptions::check() const {
  if (std::find(planMethods().begin(), planMethods().end(), method) == planMethods().end()) {
    std::string known;
    for (const auto& m : planMethods()) known += (known.empty() ? "" : ", ") + m;
    throw InputError("method", method, "unknown (known: " + known + ")");
  }
  budget.check();
  if (home_m && !home_m->allFinite()) throw InputError("home", "non-finite", "must be finite");
  requireNonNegative(time_limit_s, "time_limit_s");
  if (local_search_moves < 0) throw InputError("local_search_moves", toText(local_search_moves), "must not be negative");
  objective.check();
  trajectory.check();
  milp.check();
  if (pattern_views < 1 || pattern_views > 10000)
    throw InputError("pattern_views", toText(pattern_views), "must be within [1, 10000]");
  if (pattern_radius_m) requirePositive(*pattern_radius_m, "pattern_radius");
  if (pattern_altitude_m) requirePositive(*pattern_altitude_m, "pattern_altitude");
  if (pattern_extent_m) requirePositive(*pattern_extent_m, "pattern_extent");
}

std::vector<ViewPose> patternPoses(const std::string& kind, const Job& job, const PlanJobOptions& o) {
  const Box3 roi = job.roi.bounds();
  const double ground = job.scene.ground_z_m;
  if (kind == "circle") {
    CirclePattern c = CirclePattern::defaultFor(roi, ground);
    c.views = o.pattern_views;
    if (o.pattern_radius_m) c.radius_m = *o.pattern_radius_m;
    if (o.pattern_altitude_m) c.altitude_m = *o.pattern_altitude_m;
    return circleViews(roi, ground, c);
  }
  if (kind == "meander") {
    MeanderPattern m = MeanderPattern::defaultFor(roi, ground);
    m.views = o.pattern_views;
    if (o.pattern_extent_m) m.extent_x_m = m.extent_y_m = *o.pattern_extent_m;
    if (o.pattern_altitude_m) m.altitude_m = *o.pattern_altitude_m;
    return meanderViews(roi, ground, m);
  }
  // Hemisphere: a Fibonacci spiral over elevations 15-75 deg around the ROI's base centre.
  const Vec3 c(roi.center().x(), roi.center().y(), roi.min_m.z());
  const double r = o.pattern_radius_m ? *o.pattern_radius_m : 0.5 * roi.size().norm() + 10.0;
  std::vector<ViewPose> poses;
  const int n = o.pattern_views;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  const double s_lo = std::sin(degToRad(15)), s_hi = std::sin(degToRad(75));
  for (int i = 0; i < n; ++i) {
    const double s = s_lo + (s_hi - s_lo) * (i + 0.5) / n;  // equal-area in elevation
    const double el = std::asin(s), az = golden * i;
    const Vec3 p = c + r * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    poses.push_back(ViewPose::lookingAt(p, roi.center()));
  }
  return poses;
}

PlanJobResult planJob(const Job& job, const ViewpointGraph& base_graph, const FreeSpace& space,
                      const ScoringContext& scoring, const GraphOptions& graph_options, const PlanJobOptions& o,
                      const PlannerControl& control) {
  o.check();
  Stopwatch watch;
  const bool pattern = isPattern(o.method);
  const bool copy = pattern || o.home_m.has_value();
  ViewpointGraph copied;
  if (copy) copied = base_graph;
  const ViewpointGraph& graph = copy ? copied : base_graph;
  const size_t base_nodes = base_graph.nodeCount();

  // The home node: joined to its nearest nodes whatever they see.
  std::optional<uint32_t> home;
  if (o.home_m) {
    if (!space.validator->valid(*o.home_m))
      throw InputError("home", toText(o.home_m->x()) + "," + toText(o.home_m->y()) + "," + toText(o.home_m->z()),
                       "is not in known free space with the drone's box (or is outside the flight space)");
    ViewPose pose;
    pose.position_m = *o.home_m;
    home = addNodes(copied, {pose}, {ViewObservations({}, {}, graph_options.scoring.discount)}, *space.checker,
                    graph_options.graph, false)[0];
  }
  std::vector<uint32_t> pattern_nodes;
  if (pattern) {
    const Vec3 centre = job.roi.bounds().center();
    std::vector<ViewPose> poses;
    for (const ViewPose& p : patternPoses(o.method, job, o)) {
      if (auto q = intoFreeSpace(p, centre, *space.validator, 60.0)) poses.push_back(*q);
    }
    pattern_nodes = addNodes(copied, poses, scoring.scorer->scoreAll(poses), *space.checker, graph_options.graph, true);
  }

  const Objective objective(graph, o.objective);
  const TravelDistances travel(graph);
  PlanningProblem problem{objective, travel, 0, 0, 0.0, 0.0, {}};
  problem.budget_m = o.budget.optimizerBudget_m(o.trajectory);
  problem.view_cost_m = o.budget.optimizerViewCost_m(o.trajectory);
  problem.allowed.assign(graph.nodeCount(), 0);
  if (pattern) {
    for (uint32_t v : pattern_nodes) problem.allowed[v] = 1;
  } else {
    std::fill(problem.allowed.begin(), problem.allowed.begin() + static_cast<long>(base_nodes), 1);
  }
  const uint32_t start = home ? *home : bestStartView(objective);
  problem.start = problem.end = start;

  PlannerControl ctl = control;
  if (o.time_limit_s > 0) {
    const auto limit = PlannerControl::withTimeLimit(o.time_limit_s).deadline;
    ctl.deadline = std::min(ctl.deadline, limit);
  }
  ViewpointPath path;
  if (o.method == "recursive") {
    path = recursiveGreedy(problem, {o.lazy}, ctl);
  } else if (o.method == "greedy") {
    path = nextBestView(problem, {false, o.lazy}, ctl);
  } else if (o.method == "cost-benefit") {
    path = nextBestView(problem, {true, o.lazy}, ctl);
  } else if (o.method == "greedy-tour") {
    path = greedyTour(problem, {false, o.lazy}, ctl);
  } else if (o.method == "best-greedy") {
    path = bestOfGreedyAndCostBenefit(problem, ctl);
  } else if (o.method == "milp") {
    path = robertsMilp(problem, o.milp, ctl);
  } else if (o.method == "exact") {
    size_t allowed = 0;
    for (uint8_t a : problem.allowed) allowed += a;
    if (allowed > 40)
      throw InputError("method", "exact", "solves small graphs only (" + toText(allowed) + " candidates, at most 40)");
    path = exactOrienteering(problem, o.milp, ctl);
  } else {
    const Vec3 near = home ? *o.home_m : graph.views[start].position_m;
    PlanningProblem pp = problem;
    if (!pattern_nodes.empty()) pp.start = pp.end = pattern_nodes[0];
    path = patternTour(pp, pattern_nodes, near, graph);
    if (home && !path.views.empty()) {
      // Fly from home to the pattern and back, if that still fits; else the pattern alone.
      std::vector<uint32_t> with_home{*home};
      with_home.insert(with_home.end(), path.views.begin(), path.views.end() - 1);
      with_home.push_back(*home);
      if (pathCost(problem, with_home) <= problem.budget_m) path.views = with_home;
    }
    path.method = o.method;
    finishPath(problem, &path);
  }
  // Every method's order gets 2-opt; ours then fills the budget 2-opt freed (documented as part
  // of our method, not of the baselines).
  auto improveOurs = [&](ViewpointPath* p) {
    twoOpt(problem, p);
    fillBudget(problem, p, ctl);
    twoOpt(problem, p);
    removeReinsert(problem, p, static_cast<size_t>(o.local_search_moves), o.local_search_work, ctl);
  };
  std::string seed = o.method;
  if (o.improve && !pattern && path.views.size() >= 2) {
    if (o.method == "recursive") {
      improveOurs(&path);
      // At tight budgets the recursion's first middle (the best view anywhere in reach) can cost
      // half the budget, where cost-benefit creeps outward from the start (Rotterdam at 300 m:
      // 12% behind); with best views the greedy insertion tour, improved, is ahead on the street
      // and Munich at 900 m (58,729 -> 60,658 and 20,316 -> 20,599). Ours improves those paths
      // the same way and keeps the best: never below any of them. The plan says which it grew from.
      for (const char* name : {"cost-benefit", "greedy-tour"}) {
        ViewpointPath alt = name == std::string("cost-benefit") ? nextBestView(problem, {true, o.lazy}, ctl)
                                                                : greedyTour(problem, {false, o.lazy}, ctl);
        if (alt.views.size() < 2) continue;
        improveOurs(&alt);
        if (alt.objective > path.objective) {
          alt.evaluations += path.evaluations;
          path = alt;
          seed = name;
        }
      }
    } else {
      twoOpt(problem, &path);
    }
  }
  if (path.method.empty()) path.method = o.method;
  path.method = o.method;
  path.seconds = watch.seconds();

  PlanJobResult result;
  result.plan = assemblePlan(problem, path, o.budget, o.assembly);
  result.plan.planning_s = watch.seconds();
  result.plan.objective_model = o.objective.model;
  result.graph_nodes = graph.nodeCount();
  result.seed = seed;
  if (home) {
    for (PlanViewpoint& v : result.plan.viewpoints)
      if (v.node == *home) v.type = PlanViewpoint::Type::kHome;
  }
  result.check_errors = checkPlan(result.plan, graph, *space.checker, o.assembly);
  return result;
}

}  // namespace plan3d
