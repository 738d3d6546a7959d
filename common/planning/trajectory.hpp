#pragma once
/// The flight-time model and budgets.

#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace plan3d {

/// Piecewise-linear segments flown by pure pursuit (Plan3D Sec. 7): cruise at 3 m/s with a 2 m
/// lookahead, slowing to 0.5 m/s within 3 m of a viewpoint; 3 s per viewpoint for the picture.
struct TrajectoryParams {
  double cruise_speed_m_s = 3.0;
  double lookahead_m = 2.0;
  double slow_speed_m_s = 0.5;
  double slow_radius_m = 3.0;
  double view_time_s = 3.0;  ///< the paper's heuristic per viewpoint
  double time_step_s = 0.02;
  void check() const;
  /// The extra time a viewpoint costs beyond flying past it at cruise speed: its view time and
  /// the slow zone on both sides. Used to turn a time budget into metres for the optimisers.
  double viewCostSeconds() const {
    return view_time_s + 2 * slow_radius_m * (1.0 / slow_speed_m_s - 1.0 / cruise_speed_m_s);
  }
};

struct TrajectoryEstimate {
  double length_m = 0;       ///< along the polyline
  double flight_time_s = 0;  ///< pure-pursuit flight, without the view time
  double total_time_s = 0;   ///< flight time + view time per viewpoint
};

/// Simulates pure pursuit along the polyline; viewpoints sit at the given arc lengths (m).
TrajectoryEstimate estimateTrajectory(const std::vector<Vec3>& polyline, const std::vector<double>& viewpoint_arc_m,
                                      const TrajectoryParams& params);

/// A budget: flight distance (m) or flight time (s, including the view time).
struct Budget {
  enum class Kind { kDistance, kTime };
  Kind kind = Kind::kDistance;
  double value = 0;
  std::string unit() const { return kind == Kind::kDistance ? "m" : "s"; }
  /// Throws InputError unless finite and positive.
  void check() const;
  /// The optimisers' budget (m) and per-view cost (m) for this budget.
  double optimizerBudget_m(const TrajectoryParams& t) const;
  double optimizerViewCost_m(const TrajectoryParams& t) const;
};

}  // namespace plan3d
