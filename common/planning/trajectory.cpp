#include "planning/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace plan3d {

void TrajectoryParams::check() const {
  requirePositive(cruise_speed_m_s, "trajectory.cruise_speed");
  requirePositive(lookahead_m, "trajectory.lookahead");
  requirePositive(slow_speed_m_s, "trajectory.slow_speed");
  requireNonNegative(slow_radius_m, "trajectory.slow_radius");
  requireNonNegative(view_time_s, "trajectory.view_time");
  requireInRange(time_step_s, 1e-4, 1.0, "trajectory.time_step");
}

void Budget::check() const {
  const std::string field = kind == Kind::kDistance ? "budget_m" : "budget_s";
  requireFinite(value, field);
  if (!(value > 0)) throw InputError(field, toText(value), "must be greater than 0");
}

double Budget::optimizerBudget_m(const TrajectoryParams& t) const {
  return kind == Kind::kDistance ? value : value * t.cruise_speed_m_s;
}

double Budget::optimizerViewCost_m(const TrajectoryParams& t) const {
  return kind == Kind::kDistance ? 0.0 : t.viewCostSeconds() * t.cruise_speed_m_s;
}

TrajectoryEstimate estimateTrajectory(const std::vector<Vec3>& line, const std::vector<double>& view_arc,
                                      const TrajectoryParams& p) {
  p.check();
  TrajectoryEstimate out;
  out.total_time_s = p.view_time_s * view_arc.size();
  if (line.size() < 2) return out;
  std::vector<double> arc(line.size(), 0.0);
  for (size_t i = 1; i < line.size(); ++i) arc[i] = arc[i - 1] + (line[i] - line[i - 1]).norm();
  const double total = arc.back();
  out.length_m = total;
  if (total <= 0) return out;
  std::vector<double> views = view_arc;
  std::sort(views.begin(), views.end());
  auto pointAt = [&](double s) {
    s = std::clamp(s, 0.0, total);
    const size_t k = static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    if (k >= arc.size()) return line.back();
    const size_t i = k - 1;
    const double seg = arc[i + 1] - arc[i];
    return seg > 0 ? Vec3(line[i] + (line[i + 1] - line[i]) * ((s - arc[i]) / seg)) : line[i];
  };
  auto nearView = [&](double s) {
    const auto it = std::lower_bound(views.begin(), views.end(), s - p.slow_radius_m);
    return it != views.end() && *it <= s + p.slow_radius_m;
  };
  // Pure pursuit: the drone's progress s is its nearest path point a little ahead of the last
  // one (never more than it could have flown since); it steers at the carrot `lookahead` further
  // along, at the speed of the zone its progress is in. A carrot within one step is reached
  // directly (where the path folds back on itself the drone cuts the fold, as pure pursuit does).
  Vec3 pos = line.front();
  double s = 0, t = 0;
  const double dt = p.time_step_s;
  const size_t max_steps = static_cast<size_t>(4 * total / (p.slow_speed_m_s * dt)) + 1000;
  for (size_t step = 0; step < max_steps; ++step) {
    const double speed = nearView(s) ? p.slow_speed_m_s : p.cruise_speed_m_s;
    const double carrot_s = std::min(total, s + p.lookahead_m);
    const Vec3 to = pointAt(carrot_s) - pos;
    const double dist = to.norm();
    if (dist <= speed * dt) {
      t += dist / speed;
      pos = pointAt(carrot_s);
      s = carrot_s;
      if (s >= total) break;
      continue;
    }
    pos += to * (speed * dt / dist);
    t += dt;
    const double window = std::min(total, s + 2 * speed * dt + 1e-3);
    double best_s = s, best_d = (pointAt(s) - pos).squaredNorm();
    for (int k = 1; k <= 8; ++k) {
      const double q = s + (window - s) * k / 8.0;
      const double d = (pointAt(q) - pos).squaredNorm();
      if (d <= best_d) {
        best_d = d;
        best_s = q;
      }
    }
    s = best_s;
  }
  out.flight_time_s = t;
  out.total_time_s += t;
  return out;
}

}  // namespace plan3d
