#pragma once
/// A flyable plan: capture viewpoints, the matching views SfM needs between them, and the
/// free-space segments joining them, with its length, estimated flight time and objective.

#include <optional>
#include <string>
#include <vector>

#include "core/geodetic.hpp"
#include "motion/graph.hpp"
#include "planning/problem.hpp"
#include "planning/trajectory.hpp"

namespace plan3d {

struct PlanViewpoint {
  /// kHome: a given take-off/landing position (it captures nothing and needs no match).
  enum class Type { kCapture, kMatching, kHome };
  ViewPose pose;
  Type type = Type::kCapture;
  uint32_t node = 0;         ///< graph node
  double information = 0;    ///< capture: its gain in flight order; matching: 0
};
const char* toString(PlanViewpoint::Type t);

struct Plan {
  std::string method;
  /// The path the method's improvement kept (ours: "recursive", "cost-benefit" or
  /// "greedy-tour"); other methods: the method.
  std::string seed;
  PlanStatus status = PlanStatus::kComplete;
  Budget budget;
  double length_m = 0;
  double flight_time_s = 0;  ///< pure pursuit, without view time
  double total_time_s = 0;   ///< flight time + view time (what a time budget counts)
  double objective = 0;      ///< I(VP) of the capture views
  std::string objective_model = ObjectiveParams{}.model;  ///< which I (ObjectiveParams::model)
  size_t roi_voxels_observed = 0;  ///< surface voxels with any information
  size_t roi_voxels = 0;           ///< non-free ROI voxels (occupied or unknown)
  size_t surface_voxels = 0;       ///< of those, the ones a view can see
  std::vector<PlanViewpoint> viewpoints;
  std::vector<std::vector<Vec3>> segments;  ///< segments[i]: viewpoint i to i + 1 (ends included)
  double planning_s = 0;
  size_t evaluations = 0;
  /// Where its local frame (East-North-Up, the positions' frame) sits on WGS84: the site's origin,
  /// if the site has one. The one source of it for the exports and the DDS messages.
  std::optional<GeoOrigin> origin;
  size_t captures() const;
};

struct PlanOptions {
  TrajectoryParams trajectory;
  /// Matchability for the matching views (Eq. 8): the graph's (planJob sets it from GraphParams).
  double alpha = GraphParams::kDefaultAlpha;
  bool matching_views = true;  ///< insert matching views where consecutive captures do not match
  template <class V>
  void fields(V&& v) {
    v(Field{"trajectory", "", "flight-time model"}, trajectory);
    v(Field{"matching_views", "no-matching-views", "insert matching views where captures do not match"},
      matching_views);
  }
};

/// Turns a viewpoint path into a plan: shortest-path motions between consecutive views, matching
/// views (graph nodes on those motions) wherever consecutive views are not matchable, and the
/// trajectory estimate. Drops the captures of least gain until the plan fits the budget (the
/// trajectory model can exceed what the optimiser counted), so a plan never exceeds it.
Plan assemblePlan(const PlanningProblem& problem, ViewpointPath path, const Budget& budget, const PlanOptions& options);

/// Rechecks a plan before output: every segment's motion in free space (at a finer step), its
/// ends at the viewpoints, every viewpoint valid, consecutive views matchable, within the
/// budget. Returns what is wrong (empty: the plan is good).
std::vector<std::string> checkPlan(const Plan& plan, const ViewpointGraph& graph, const MotionChecker& checker,
                                   const PlanOptions& options);

}  // namespace plan3d
