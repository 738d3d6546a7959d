#include "planning/plan.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "planning/optimizers.hpp"

namespace plan3d {

const char* toString(PlanViewpoint::Type t) {
  switch (t) {
    case PlanViewpoint::Type::kCapture: return "capture";
    case PlanViewpoint::Type::kMatching: return "matching";
    case PlanViewpoint::Type::kHome: return "home";
  }
  return "?";
}

size_t Plan::captures() const {
  return static_cast<size_t>(std::count_if(viewpoints.begin(), viewpoints.end(), [](const PlanViewpoint& v) {
    return v.type == PlanViewpoint::Type::kCapture;
  }));
}

namespace {

// The edge of least length joining two adjacent nodes.
uint32_t edgeBetween(const ViewpointGraph& g, uint32_t a, uint32_t b) {
  uint32_t best = UINT32_MAX;
  for (auto it = g.neighborsBegin(a); it != g.neighborsEnd(a); ++it) {
    if (it->node == b && (best == UINT32_MAX || g.edges[it->edge].length_m < g.edges[best].length_m)) best = it->edge;
  }
  return best;
}

Plan assembleOnce(const PlanningProblem& problem, const ViewpointPath& path, const Budget& budget,
                  const PlanOptions& options) {
  const ViewpointGraph& g = problem.objective.graph();
  Plan plan;
  plan.method = path.method;
  plan.status = path.status;
  plan.budget = budget;
  plan.planning_s = path.seconds;
  plan.evaluations = path.evaluations;
  plan.roi_voxels = g.roi_nonfree_voxels;
  plan.surface_voxels = g.voxel_centers_m.size();
  Coverage coverage = problem.objective.emptyCoverage();
  std::vector<bool> captured(g.nodeCount(), false);
  auto addView = [&](uint32_t node, PlanViewpoint::Type type) {
    PlanViewpoint v;
    v.pose = g.views[node];
    v.type = type;
    v.node = node;
    if (type == PlanViewpoint::Type::kCapture && !captured[node]) {
      v.information = problem.objective.gain(node, coverage);
      problem.objective.add(node, coverage);
      captured[node] = true;
    }
    plan.viewpoints.push_back(v);
  };
  if (path.views.empty()) return plan;
  addView(path.views[0], PlanViewpoint::Type::kCapture);
  std::vector<Vec3> polyline{g.views[path.views[0]].position_m};
  std::vector<double> view_arc{0.0};
  std::vector<Vec3> segment{g.views[path.views[0]].position_m};
  double arc = 0;
  for (size_t i = 0; i + 1 < path.views.size(); ++i) {
    const std::vector<uint32_t> nodes = problem.travel.path(path.views[i], path.views[i + 1]);
    uint32_t last_view = path.views[i];  // the last viewpoint of the plan so far
    for (size_t k = 0; k + 1 < nodes.size(); ++k) {
      const std::vector<Vec3> m = g.motion(edgeBetween(g, nodes[k], nodes[k + 1]), nodes[k]);
      for (size_t q = 1; q < m.size(); ++q) {
        arc += (m[q] - m[q - 1]).norm();
        polyline.push_back(m[q]);
        segment.push_back(m[q]);
      }
      const uint32_t next = nodes[k + 1];
      const bool is_end = k + 2 == nodes.size();
      // A matching view where the last view would not match the node after this one.
      const bool need_match = options.matching_views && !is_end &&
                              !matchable(g.observations[last_view], g.observations[nodes[k + 2]], options.alpha);
      if (is_end || need_match) {
        addView(next, is_end ? PlanViewpoint::Type::kCapture : PlanViewpoint::Type::kMatching);
        plan.segments.push_back(segment);
        segment = {g.views[next].position_m};
        view_arc.push_back(arc);
        last_view = next;
      }
    }
  }
  plan.objective = problem.objective.value(coverage);
  plan.roi_voxels_observed = problem.objective.observedVoxels(coverage);
  const TrajectoryEstimate t = estimateTrajectory(polyline, view_arc, options.trajectory);
  plan.length_m = t.length_m;
  plan.flight_time_s = t.flight_time_s;
  plan.total_time_s = t.total_time_s;
  return plan;
}

bool withinBudget(const Plan& plan, const Budget& budget) {
  const double used = budget.kind == Budget::Kind::kDistance ? plan.length_m : plan.total_time_s;
  return used <= budget.value * (1 + 1e-9);
}

}  // namespace

Plan assemblePlan(const PlanningProblem& problem, ViewpointPath path, const Budget& budget, const PlanOptions& options) {
  Plan plan = assembleOnce(problem, path, budget, options);
  // Trim: drop the interior capture of least gain until the plan fits.
  while (!withinBudget(plan, budget) && path.views.size() > 2) {
    size_t worst = 0;
    double worst_gain = INFINITY;
    for (size_t i = 1; i + 1 < path.views.size(); ++i) {
      for (const PlanViewpoint& v : plan.viewpoints) {
        if (v.node == path.views[i] && v.type == PlanViewpoint::Type::kCapture && v.information < worst_gain) {
          worst_gain = v.information;
          worst = i;
        }
      }
    }
    if (worst == 0) break;
    path.views.erase(path.views.begin() + static_cast<long>(worst));
    twoOpt(problem, &path);
    plan = assembleOnce(problem, path, budget, options);
  }
  if (!withinBudget(plan, budget)) {
    // Even start -> end does not fit the trajectory model: only the start remains.
    path.views.resize(1);
    plan = assembleOnce(problem, path, budget, options);
    plan.status = PlanStatus::kBudgetTooSmall;
  }
  return plan;
}

std::vector<std::string> checkPlan(const Plan& plan, const ViewpointGraph& graph, const MotionChecker& checker,
                                   const PlanOptions& options) {
  std::vector<std::string> problems;
  const MotionChecker fine(checker.validator(), checker.step() / 4);
  if (plan.segments.size() + 1 != plan.viewpoints.size() && !plan.viewpoints.empty())
    problems.push_back("segments do not join the viewpoints one to the next");
  for (size_t i = 0; i < plan.viewpoints.size(); ++i) {
    const PlanViewpoint& v = plan.viewpoints[i];
    if (!checker.positionValid(v.pose.position_m)) problems.push_back("viewpoint " + toText(i) + " is not in known free space");
    if (v.pose.pitch_rad > 1e-9 || v.pose.pitch_rad < -kPi / 2 - 1e-9)
      problems.push_back("viewpoint " + toText(i) + " pitch out of [-90, 0] deg");
  }
  for (size_t i = 0; i < plan.segments.size() && i + 1 < plan.viewpoints.size(); ++i) {
    const auto& s = plan.segments[i];
    if (s.empty() || (s.front() - plan.viewpoints[i].pose.position_m).norm() > 1e-6 ||
        (s.back() - plan.viewpoints[i + 1].pose.position_m).norm() > 1e-6)
      problems.push_back("segment " + toText(i) + " does not start and end at its viewpoints");
    if (!fine.pathValid(s)) problems.push_back("segment " + toText(i) + " leaves known free space");
    const bool involves_home = plan.viewpoints[i].type == PlanViewpoint::Type::kHome ||
                               plan.viewpoints[i + 1].type == PlanViewpoint::Type::kHome;
    if (!involves_home && !matchable(graph.observations[plan.viewpoints[i].node],
                                     graph.observations[plan.viewpoints[i + 1].node], options.alpha))
      problems.push_back("viewpoints " + toText(i) + " and " + toText(i + 1) + " are not matchable");
  }
  if (!withinBudget(plan, plan.budget))
    problems.push_back("over budget: " +
                       toText(plan.budget.kind == Budget::Kind::kDistance ? plan.length_m : plan.total_time_s) + " " +
                       plan.budget.unit() + " > " + toText(plan.budget.value));
  return problems;
}

}  // namespace plan3d
