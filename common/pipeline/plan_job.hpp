#pragma once
/// Planning a job: the optimiser or baseline, its improvement, the flyable plan and its recheck.

#include <optional>
#include <string>
#include <vector>

#include "pipeline/graph_build.hpp"
#include "planning/milp.hpp"
#include "planning/optimizers.hpp"
#include "planning/plan.hpp"

namespace plan3d {

/// The methods `plan3d plan --method` knows.
const std::vector<std::string>& planMethods();

struct PlanJobOptions {
  /// recursive (ours) | greedy (next best view) | cost-benefit | best-greedy (the better of the
  /// two) | greedy-tour (insertion tour, as the authors' prototype) | milp (Roberts-style) |
  /// exact (true optimum, small graphs) | circle | meander | hemisphere
  std::string method = "recursive";
  Budget budget{Budget::Kind::kDistance, 900.0};
  std::optional<Vec3> home_m;  ///< take-off and landing position; default: the best viewpoint
  double time_limit_s = 0;     ///< 0: no deadline
  bool lazy = true;            ///< lazy evaluation (recursive, greedy, cost-benefit)
  bool improve = true;         ///< 2-opt for every method; ours then fills the budget it freed
  int local_search_moves = 1000;  ///< ours: moves of remove-and-reinsert local search (0: none)
  /// ours: local search effort, in candidate-edge pairs of cheapest insertion: bounds it on large graphs
  uint64_t local_search_work = 1000000000ull;
  ObjectiveParams objective;
  TrajectoryParams trajectory;
  MilpParams milp;
  PlanOptions assembly;
  // Regular patterns.
  int pattern_views = 20;
  std::optional<double> pattern_radius_m;    ///< circle and hemisphere (from the ROI centre)
  std::optional<double> pattern_altitude_m;  ///< circle and meander (above the ground)
  std::optional<double> pattern_extent_m;    ///< meander
  void check() const;
};

struct PlanJobResult {
  Plan plan;
  std::vector<std::string> check_errors;  ///< the recheck's findings; empty: the plan is good
  size_t graph_nodes = 0;
  /// recursive: the path ours grew from ("recursive", or "cost-benefit" when that improved path
  /// was better); other methods: the method.
  std::string seed;
};

/// Plans on a copy of the graph when it must add nodes (a home position, pattern views).
/// Throws InputError for bad options; planning outcomes are the plan's status.
PlanJobResult planJob(const Job& job, const ViewpointGraph& graph, const FreeSpace& space,
                      const ScoringContext& scoring, const GraphOptions& graph_options, const PlanJobOptions& options,
                      const PlannerControl& control = {});

/// The pattern's desired poses (before they are moved into known free space).
std::vector<ViewPose> patternPoses(const std::string& kind, const Job& job, const PlanJobOptions& options);

}  // namespace plan3d
