#pragma once
/// Planning a job: the method (planning/methods.hpp), its improvement, the flyable plan and its
/// recheck.

#include <optional>
#include <string>
#include <vector>

#include "pipeline/prepare.hpp"
#include "planning/methods.hpp"
#include "planning/plan.hpp"

namespace plan3d {

struct PlanJobOptions {
  /// An entry of planMethods(). The portfolio: the best of the improved recursive greedy,
  /// cost-benefit, greedy tour and next best view paths.
  std::string method = "portfolio";
  Budget budget{Budget::Kind::kDistance, 900.0};
  std::optional<Vec3> home_m;  ///< take-off and landing position; default: the best viewpoint
  double time_limit_s = 0;     ///< 0: no deadline
  /// Views already captured (a re-plan after a flight): what they see counts as already gained,
  /// so the plan goes for what is still unknown or poorly seen.
  std::vector<ViewPose> flown;
  OptimiserOptions optimiser;
  ObjectiveParams objective;
  PlanOptions assembly;  ///< the trajectory model and matching views
  PatternOptions pattern;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"method", "method", "planning method"}, method);
    v(Field{"budget", "", "budget"}, budget);
    v(Field{"home_m", "home", "take-off and landing position (m); default: the best viewpoint"}, home_m);
    v(Field{"time_limit_s", "time-limit", "stop planning after this many seconds (0: none)"}, time_limit_s);
    v(Field{"flown", "", "views already captured: their information counts as gained"}, flown);
    v(Field{"optimiser", "", "optimiser"}, optimiser);
    v(Field{"objective", "", "objective"}, objective);
    v(Field{"assembly", "", "plan assembly"}, assembly);
    v(Field{"pattern", "", "patterns"}, pattern);
  }
};

struct PlanJobResult {
  Plan plan;
  std::vector<std::string> check_errors;  ///< the recheck's findings; empty: the plan is good
  size_t graph_nodes = 0;
  /// An optimiser method's path before its improvement (the method as published; `method` names
  /// it, `seconds` is its planning time). Empty for the patterns.
  ViewpointPath published;
};

/// Plans on the prepared job (on a copy of its graph when it must add nodes: a home position,
/// pattern views). Throws InputError for bad options; planning outcomes are the plan's status.
/// `published`: the `published` path of an earlier planJob on the same preparation and options
/// whose method is this method's `improves`; it is improved instead of planning that method again
/// (its seconds count in the plan's planning time). Without it the method plans from scratch.
PlanJobResult planJob(Preparation& prepared, const PlanJobOptions& options, const PlannerControl& control = {},
                      const ViewpointPath* published = nullptr);

}  // namespace plan3d
