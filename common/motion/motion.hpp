#pragma once
/// Free-space motions between viewpoints (Plan3D Sec. 4.4, Alg. 3): straight lines where the
/// drone's box stays in known free space, else OMPL RRT*; piecewise-linear results.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "viewpoints/candidates.hpp"

namespace plan3d {

struct MotionParams {
  /// The drone's box is checked at most this far apart along a motion, so a violation between
  /// two checks is bounded by sqrt(3) times it.
  static constexpr double kDefaultCheckStep_m = 0.1;
  double check_step_m = kDefaultCheckStep_m;
  /// RRT* budget per motion: iterations (deterministic), and a wall-clock cap.
  int rrt_iterations = 600;
  double rrt_time_limit_s = 0.5;  ///< a guard only: at 0.05 s a loaded machine hit it and lost determinism
  /// RRT* samples a box around the two ends grown by this factor of their distance (min 2 m):
  /// a detour much longer than that is no neighbour motion.
  double rrt_box_growth = 0.75;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"check_step_m", "check-step", "motion check step l (m)"}, check_step_m);
    v(Field{"rrt_iterations", "rrt-iterations", "RRT* iterations per motion"}, rrt_iterations);
    v(Field{"rrt_time_limit_s", "", "RRT* wall-clock guard per motion (s)"}, rrt_time_limit_s);
    v(Field{"rrt_box_growth", "", "RRT* sampling box growth"}, rrt_box_growth);
  }
};

/// Checks positions and straight segments against a PositionValidator. Thread safe.
class MotionChecker {
 public:
  MotionChecker(const PositionValidator& validator, double step_m) : validator_(validator), step_m_(step_m) {}
  bool positionValid(const Vec3& p) const { return validator_.valid(p); }
  /// True if the drone's box stays valid all along the segment: every voxel its centre passes
  /// is safe (exact, see PositionValidator), bounds and altitude at the ends, and no-fly zones
  /// exactly (boxes) or at step_m (prisms).
  bool segmentValid(const Vec3& a, const Vec3& b) const { return segmentValid(a, b, step_m_); }
  bool segmentValid(const Vec3& a, const Vec3& b, double step_m) const;
  bool pathValid(const std::vector<Vec3>& points) const { return pathValid(points, step_m_); }
  bool pathValid(const std::vector<Vec3>& points, double step_m) const;
  const PositionValidator& validator() const { return validator_; }
  double step() const { return step_m_; }

 private:
  const PositionValidator& validator_;
  double step_m_;
};

double polylineLength(const std::vector<Vec3>& points);

/// RRT* (Karaman & Frazzoli 2011, OMPL's implementation) between two valid positions, within a
/// box around them; the path is shortcut and rechecked at the check step. Deterministic for a
/// seed when it ends on its iteration budget. Thread safe (each call builds its own planner).
std::optional<std::vector<Vec3>> planRrtStar(const MotionChecker& checker, const Vec3& from, const Vec3& to,
                                             const MotionParams& params, uint64_t seed);

}  // namespace plan3d
