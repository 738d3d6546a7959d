#pragma once
/// The optimisers' contract (as OMPL planners see only a validity checker): a graph with travel
/// distances, a gain oracle, a start and an end, a budget. Anytime, with a deadline, a cancel
/// flag and progress reports; outcomes are statuses, not exceptions.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/stop.hpp"
#include "motion/graph.hpp"
#include "planning/objective.hpp"

namespace plan3d {

enum class PlanStatus {
  kComplete,       ///< the method ran to its end
  kTimeout,        ///< the deadline stopped it: the best path so far
  kCancelled,      ///< the cancel flag stopped it: the best path so far
  kInvalidStart,   ///< the start or end is not a node of the graph, or they are not connected
  kBudgetTooSmall  ///< not even the start-to-end travel fits: the path holds the start only
};
const char* toString(PlanStatus s);

struct PlannerProgress {
  size_t views = 0;
  double objective = 0;
  double cost_m = 0;
};

/// When to stop planning (StopToken's cancel flag and deadline) and whom to tell how it goes.
struct PlannerControl : StopToken {
  std::function<void(const PlannerProgress&)> progress;  ///< called from the planning thread

  PlanStatus stopStatus() const { return cancelled() ? PlanStatus::kCancelled : PlanStatus::kTimeout; }
  /// A control that stops `seconds` from now.
  static PlannerControl withTimeLimit(double seconds);
};

struct PlanningProblem {
  const Objective& objective;
  const TravelDistances& travel;
  uint32_t start = 0;
  uint32_t end = 0;
  double budget_m = 0;
  /// Added to the cost for every viewpoint visited besides the start: a time budget's per-view
  /// cost in metres of flight (Budget::optimizerViewCost_m, trajectory.hpp); 0 for a distance budget.
  double view_cost_m = 0;
  /// Optional: only these candidates may be chosen (empty: all).
  std::vector<uint8_t> allowed;

  bool isAllowed(uint32_t v) const { return allowed.empty() || allowed[v]; }
};

/// A path of viewpoints in flight order: start first, end last (a closed tour when they are
/// equal: the start then appears at both ends).
struct ViewpointPath {
  std::vector<uint32_t> views;
  double cost_m = 0;     ///< travel along shortest paths + view costs
  double objective = 0;  ///< I(VP) of its distinct views
  PlanStatus status = PlanStatus::kComplete;
  size_t evaluations = 0;  ///< gain evaluations
  double seconds = 0;
  std::string method;
};

/// Travel along shortest paths between consecutive views plus view_cost_m per view after the
/// start (the end too, unless it is the start).
double pathCost(const PlanningProblem& problem, const std::vector<uint32_t>& views);

/// Checks start/end and the budget; on a problem, fills `path` with the start only and its
/// status and returns false.
bool checkProblem(const PlanningProblem& problem, ViewpointPath* path);

/// Fills cost, objective and distinct-view bookkeeping of a finished path.
void finishPath(const PlanningProblem& problem, ViewpointPath* path);

}  // namespace plan3d
