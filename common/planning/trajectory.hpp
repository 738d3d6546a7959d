#pragma once
/// The flight-time model and budgets.

#include <string>
#include <vector>

#include "core/fields.hpp"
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
  template <class V>
  void fields(V&& v) {
    v(Field{"cruise_speed_m_s", "cruise-speed", "cruise speed (m/s)"}, cruise_speed_m_s);
    v(Field{"lookahead_m", "", "pure-pursuit lookahead (m)"}, lookahead_m);
    v(Field{"slow_speed_m_s", "", "speed near a viewpoint (m/s)"}, slow_speed_m_s);
    v(Field{"slow_radius_m", "", "slow zone around a viewpoint (m)"}, slow_radius_m);
    v(Field{"view_time_s", "view-time", "time per viewpoint for the picture (s)"}, view_time_s);
    v(Field{"time_step_s", "", "simulation step (s)"}, time_step_s);
  }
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
  template <class V>
  void fields(V&& v) {
    v(Field{"kind", "budget-kind", "what the budget limits"}, kind);
    v(Field{"value", "budget", "the budget (m or s; flight time includes the view time)"}, value);
  }
  std::string unit() const { return kind == Kind::kDistance ? "m" : "s"; }
  /// Throws InputError unless finite and positive.
  void check() const;
  /// The optimisers' budget (m) and per-view cost (m) for this budget.
  double optimizerBudget_m(const TrajectoryParams& t) const;
  double optimizerViewCost_m(const TrajectoryParams& t) const;
};

template <>
struct EnumNames<Budget::Kind> {
  static constexpr std::array<std::pair<Budget::Kind, const char*>, 2> values{
      {{Budget::Kind::kDistance, "distance"}, {Budget::Kind::kTime, "time"}}};
};

}  // namespace plan3d
