#include "planning/patterns.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "planning/optimizers.hpp"
#include "scene/capture.hpp"

namespace plan3d {

void PatternOptions::check() const {
  if (views < 1 || views > 10000) throw InputError("pattern_views", toText(views), "must be within [1, 10000]");
  if (radius_m) requirePositive(*radius_m, "pattern_radius");
  if (altitude_m) requirePositive(*altitude_m, "pattern_altitude");
  if (extent_m) requirePositive(*extent_m, "pattern_extent");
}

std::vector<ViewPose> patternPoses(PatternKind kind, const Box3& roi, double ground, const PatternOptions& o) {
  if (kind == PatternKind::kCircle) {
    CirclePattern c = CirclePattern::defaultFor(roi, ground);
    c.views = o.views;
    if (o.radius_m) c.radius_m = *o.radius_m;
    if (o.altitude_m) c.altitude_m = *o.altitude_m;
    return circleViews(roi, ground, c);
  }
  if (kind == PatternKind::kMeander) {
    MeanderPattern m = MeanderPattern::defaultFor(roi, ground);
    m.views = o.views;
    if (o.extent_m) m.extent_x_m = m.extent_y_m = *o.extent_m;
    if (o.altitude_m) m.altitude_m = *o.altitude_m;
    return meanderViews(roi, ground, m);
  }
  // Hemisphere: a Fibonacci spiral over elevations 15-75 deg around the ROI's base centre.
  const Vec3 c(roi.center().x(), roi.center().y(), roi.min_m.z());
  const double r = o.radius_m ? *o.radius_m : 0.5 * roi.size().norm() + 10.0;
  std::vector<ViewPose> poses;
  const int n = o.views;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  const double s_lo = std::sin(degToRad(15)), s_hi = std::sin(degToRad(75));
  for (int i = 0; i < n; ++i) {
    const double s = s_lo + (s_hi - s_lo) * (i + 0.5) / n;  // equal-area in elevation
    const double el = std::asin(s), az = golden * i;
    const Vec3 p = c + r * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    poses.push_back(ViewPose::lookingAt(p, roi.center()));
  }
  return poses;
}

std::vector<std::pair<std::string, PatternOptions>> benchPatternSizes(PatternKind kind, const std::string& name,
                                                                      const Box3& roi, double ground) {
  const double top = roi.max_m.z() - ground;
  const double diag_xy = roi.size().head<2>().norm(), extent = std::max(roi.size().x(), roi.size().y());
  PatternOptions small, large;
  if (kind == PatternKind::kCircle) {
    small.views = large.views = 48;
    small.radius_m = 0.5 * diag_xy + 4;
    small.altitude_m = top + 4;
    large.radius_m = 0.5 * diag_xy + std::max(8.0, 0.25 * extent);
    large.altitude_m = top + std::max(8.0, 0.25 * extent);
  } else if (kind == PatternKind::kMeander) {
    small.views = large.views = 48;
    small.altitude_m = top + 5;
    small.extent_m = roi.size().head<2>().maxCoeff() + 4;
    large.altitude_m = top + std::max(10.0, 0.3 * extent);
    large.extent_m = extent + 10;
  } else {
    small.views = large.views = 60;
    small.radius_m = 0.5 * roi.size().norm() + 4;
    large.radius_m = 0.5 * roi.size().norm() + 12;
  }
  return {{"small " + name, small}, {"large " + name, large}};
}

std::optional<ViewPose> intoFreeSpace(const ViewPose& pose, const Vec3& centre, const PositionValidator& validator,
                                      double max_walk_m) {
  Vec3 p = pose.position_m;
  const Vec3 towards = (centre - p).normalized();
  const double step = validator.grid().resolution();
  for (double walked = 0; walked <= max_walk_m; walked += step, p += step * towards) {
    if (validator.valid(p)) return ViewPose::lookingAt(p, centre);
  }
  return std::nullopt;
}

ViewpointPath patternTour(const PlanningProblem& base, const std::vector<uint32_t>& nodes, const Vec3& near,
                          const ViewpointGraph& g) {
  ViewpointPath path;
  path.method = "pattern";
  if (nodes.empty()) return path;
  size_t start_i = 0;
  double best = INFINITY;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const double d = (g.views[nodes[i]].position_m - near).norm();
    if (d < best) {
      best = d;
      start_i = i;
    }
  }
  // Only nodes connected to the first one can be flown in one tour.
  std::vector<uint32_t> ring;
  for (size_t k = 0; k < nodes.size(); ++k) {
    const uint32_t v = nodes[(start_i + k) % nodes.size()];
    if (std::isfinite(base.travel.between(nodes[start_i], v))) ring.push_back(v);
  }
  PlanningProblem p = base;
  p.start = p.end = ring[0];
  for (size_t count = ring.size(); count >= 1; --count) {
    std::vector<uint32_t> views;
    for (size_t k = 0; k < count; ++k) views.push_back(ring[(k * ring.size()) / count]);
    views.push_back(ring[0]);
    path.views = views;
    twoOpt(p, &path);
    if (pathCost(p, path.views) <= p.budget_m) break;
  }
  finishPath(p, &path);
  return path;
}

}  // namespace plan3d
