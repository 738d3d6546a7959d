#include "planning/problem.hpp"

#include <cmath>

namespace plan3d {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kComplete: return "complete";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kCancelled: return "cancelled";
    case PlanStatus::kInvalidStart: return "invalid_start";
    case PlanStatus::kBudgetTooSmall: return "budget_too_small";
  }
  return "?";
}

PlannerControl PlannerControl::withTimeLimit(double seconds) {
  PlannerControl c;
  c.deadline = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  return c;
}

double pathCost(const PlanningProblem& p, const std::vector<uint32_t>& views) {
  double cost = 0;
  for (size_t i = 0; i + 1 < views.size(); ++i) {
    cost += p.travel.between(views[i], views[i + 1]);
    if (!(i + 1 == views.size() - 1 && views.back() == views.front())) cost += p.view_cost_m;
  }
  return cost;
}

bool checkProblem(const PlanningProblem& p, ViewpointPath* path) {
  const size_t n = p.objective.viewCount();
  path->views.clear();
  if (p.start >= n || p.end >= n) {
    path->status = PlanStatus::kInvalidStart;
    return false;
  }
  path->views.push_back(p.start);
  const double direct = p.travel.between(p.start, p.end);
  if (!std::isfinite(direct)) {
    path->status = PlanStatus::kInvalidStart;
    return false;
  }
  const double needed = direct + (p.end != p.start ? p.view_cost_m : 0.0);
  if (!(p.budget_m >= needed)) {
    path->status = PlanStatus::kBudgetTooSmall;
    return false;
  }
  return true;
}

void finishPath(const PlanningProblem& p, ViewpointPath* path) {
  path->cost_m = pathCost(p, path->views);
  path->objective = p.objective.evaluate(path->views);
}

}  // namespace plan3d
