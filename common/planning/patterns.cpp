#include "planning/patterns.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "planning/optimizers.hpp"
#include "scene/capture.hpp"

namespace plan3d {

void PatternOptions::check() const {
  if (views < 1 || views > 10000) throw InputError("pattern_views", toText(views), "must be within [1, 10000]");
  if (radius_m) requirePositive(*radius_m, "pattern_radius");
  if (altitude_m) requirePositive(*altitude_m, "pattern_altitude");
  if (extent_m) requirePositive(*extent_m, "pattern_extent");
  requireNonNegative(clearance_m, "pattern_clearance");
  if (look_within_m) requirePositive(*look_within_m, "pattern_look_within");
}

Vec3 patternTarget(const Vec3& view_m, const Vec3& centre_m, double look_within_m) {
  if ((centre_m - view_m).norm() <= look_within_m) return centre_m;
  const Vec3 below(view_m.x(), view_m.y(), centre_m.z());
  const double height = view_m.z() - centre_m.z();
  if (height <= 0) return centre_m;  // not above it: nothing nearer to look at
  if (height >= look_within_m) return below;
  // Oblique at 45 deg (as mapping tools fly an area larger than the camera's range: across = height),
  // steeper where that axis would be longer than look_within_m. (Never past the centre: that is
  // farther across than the reach allows.)
  const double across = std::min(height, std::sqrt(look_within_m * look_within_m - height * height));
  return below + across * (centre_m - below).normalized();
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
                                                                      const Box3& roi, double ground,
                                                                      double look_within_m) {
  requirePositive(look_within_m, "pattern_look_within");
  const double top = roi.max_m.z() - ground;
  // The large sizes' height above the roof grows with the ROI, up to half the reach: higher, a
  // block wider than the camera's range is seen from too far to reconstruct.
  auto above_top = [&](double want_m) { return std::min(want_m, std::max(8.0, 0.5 * look_within_m)); };
  const double diag_xy = roi.size().head<2>().norm(), extent = std::max(roi.size().x(), roi.size().y());
  // Neighbouring views no farther apart than a quarter of the reach (15 m by default: some 60%
  // overlap at the 45 deg look over a block wider than the reach), so a large ROI gets more views
  // than the counts below, up to kMaxBenchPatternViews.
  const double spacing_m = 0.25 * look_within_m;
  auto views = [&](int at_least, double needed) {
    return static_cast<int>(std::clamp(std::ceil(needed), double(at_least), double(std::max(at_least, kMaxBenchPatternViews))));
  };
  PatternOptions small, large;
  if (kind == PatternKind::kCircle) {
    small.radius_m = 0.5 * diag_xy + 4;
    small.altitude_m = top + 4;
    large.radius_m = 0.5 * diag_xy + std::max(8.0, 0.25 * extent);
    large.altitude_m = top + above_top(std::max(8.0, 0.25 * extent));
    for (PatternOptions* o : {&small, &large}) o->views = views(48, 2 * kPi * *o->radius_m / spacing_m);
  } else if (kind == PatternKind::kMeander) {
    small.altitude_m = top + 5;
    small.extent_m = roi.size().head<2>().maxCoeff() + 4;
    large.altitude_m = top + above_top(std::max(10.0, 0.3 * extent));
    large.extent_m = extent + 10;
    for (PatternOptions* o : {&small, &large}) o->views = views(48, std::pow(*o->extent_m / spacing_m + 1, 2));
  } else {
    small.radius_m = 0.5 * roi.size().norm() + 4;
    large.radius_m = 0.5 * roi.size().norm() + 12;
    // The spiral's band (15-75 deg elevation) has area 2 pi r^2 (sin 75 - sin 15).
    for (PatternOptions* o : {&small, &large})
      o->views = views(60, 2 * kPi * std::pow(*o->radius_m, 2) * (std::sin(degToRad(75)) - std::sin(degToRad(15))) /
                               (spacing_m * spacing_m));
  }
  return {{"small " + name, small}, {"large " + name, large}};
}

std::vector<ViewPose> flyablePatternPoses(PatternKind kind, const Box3& roi, double ground_z_m,
                                          const PatternOptions& o, const PositionValidator& validator,
                                          double look_within_m, double max_walk_m) {
  o.check();
  requirePositive(look_within_m, "pattern_look_within");
  std::vector<ViewPose> poses = patternPoses(kind, roi, ground_z_m, o);
  if (poses.empty()) return poses;
  const Vec3 centre = roi.center();
  const double res = validator.grid().resolution();
  // The drone's centre stays this far inside the flight box.
  const Vec3 margin = validator.halfExtent() + Vec3::Constant(res);
  const Box3& bounds = validator.space().bounds;
  const Vec3 inner_lo = bounds.min_m + margin, inner_hi = bounds.max_m - margin;
  // One horizontal scale for the whole pattern: the largest that keeps every view inside.
  double scale = 1.0;
  for (const ViewPose& p : poses) {
    for (int k = 0; k < 2; ++k) {
      const double d = p.position_m[k] - centre[k];
      const double room = d > 0 ? inner_hi[k] - centre[k] : centre[k] - inner_lo[k];
      if (std::abs(d) > 1e-9 && std::abs(d) > room) scale = std::min(scale, std::max(0.0, room) / std::abs(d));
    }
  }
  for (ViewPose& p : poses)
    for (int k = 0; k < 2; ++k) p.position_m[k] = centre[k] + scale * (p.position_m[k] - centre[k]);
  // Safe altitude: above the ROI box (everything in it) by the clearance. Obstacles outside it
  // (a taller neighbour under a wide circle) are left to the search for a safe position below.
  const double floor_z = std::max(roi.max_m.z() + o.clearance_m, ground_z_m + validator.space().min_altitude_m);
  // Never lower than this: the drone's box clear of the ROI's top.
  const double lowest_z = roi.max_m.z() + validator.halfExtent().z() + res;
  double z_lo = INFINITY, z_hi = -INFINITY;
  for (const ViewPose& p : poses) {
    z_lo = std::min(z_lo, p.position_m.z());
    z_hi = std::max(z_hi, p.position_m.z());
  }
  // Lifted so the lowest view is at floor_z, then squeezed linearly below the flight area's
  // ceiling if it would poke through (a flight area too low for a safe pattern: as high as allowed).
  const double ceiling = inner_hi.z(), new_lo = std::max(z_lo, floor_z);
  const double squeeze =
      new_lo + (z_hi - z_lo) > ceiling && z_hi > z_lo ? std::max(0.0, ceiling - new_lo) / (z_hi - z_lo) : 1.0;
  std::vector<ViewPose> flown;
  for (const ViewPose& p : poses) {
    const double z = std::min(ceiling, new_lo + squeeze * (p.position_m.z() - z_lo));
    const Vec3 want(p.position_m.x(), p.position_m.y(), z);
    Vec2 inward = centre.head<2>() - want.head<2>();
    const double max_in = std::min(max_walk_m, inward.norm());
    if (inward.norm() > 1e-9) inward.normalize();
    // Nearest safe position: at the pattern's height, higher, or lower down to just above the
    // ROI (the map knows free space only as far as the initial scan saw it often enough); then
    // the same a step further in towards the centre.
    std::optional<Vec3> found;
    for (double in = 0; in <= max_in && !found; in += res) {
      const Vec2 xy = want.head<2>() + in * inward;
      for (double dz = 0; want.z() + dz <= ceiling && dz <= max_walk_m && !found; dz += res)
        if (validator.valid(Vec3(xy.x(), xy.y(), want.z() + dz))) found = Vec3(xy.x(), xy.y(), want.z() + dz);
      for (double down = want.z() - res; down >= lowest_z && !found; down -= res)
        if (validator.valid(Vec3(xy.x(), xy.y(), down))) found = Vec3(xy.x(), xy.y(), down);
    }
    if (found) flown.push_back(ViewPose::lookingAt(*found, patternTarget(*found, centre, look_within_m)));
  }
  return flown;
}

ViewpointPath patternTour(const PlanningProblem& base, const std::vector<uint32_t>& nodes, const Vec3& near,
                          const ViewpointGraph& g) {
  ViewpointPath path;
  path.method = "pattern";
  if (nodes.empty()) return path;
  // Only views joined to each other can be flown in one tour: those of the graph component that
  // holds the most of them (of equals, the one nearest `near`), from its view nearest `near`.
  std::map<uint32_t, size_t> in_component;
  for (uint32_t v : nodes) ++in_component[g.componentOf(v)];
  size_t start_i = 0;
  double best = INFINITY;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const double d = (g.views[nodes[i]].position_m - near).norm();
    const size_t count = in_component[g.componentOf(nodes[i])], best_count = in_component[g.componentOf(nodes[start_i])];
    if (count > best_count || (count == best_count && d < best)) {
      best = d;
      start_i = i;
    }
  }
  std::vector<uint32_t> ring;
  for (size_t k = 0; k < nodes.size(); ++k) {
    const uint32_t v = nodes[(start_i + k) % nodes.size()];
    if (g.componentOf(v) == g.componentOf(nodes[start_i])) ring.push_back(v);
  }
  PlanningProblem p = base;
  p.start = p.end = ring[0];
  // As many views as fit: the whole pattern thinned out evenly, else the longest stretch of it
  // from the start (a thinned circle is as long as the full one: half the budget flies half of it).
  // Each form's count is found by bisection (more of its views cost more travel).
  auto tour = [&](std::vector<uint32_t> views) -> std::optional<std::vector<uint32_t>> {
    views.push_back(ring[0]);
    ViewpointPath trial;
    trial.views = std::move(views);
    twoOpt(p, &trial);
    if (pathCost(p, trial.views) > p.budget_m) return std::nullopt;
    return trial.views;
  };
  auto thinned = [&](size_t count) {
    std::vector<uint32_t> views;
    for (size_t k = 0; k < count; ++k) views.push_back(ring[(k * ring.size()) / count]);
    return views;
  };
  auto stretch = [&](size_t count) { return std::vector<uint32_t>(ring.begin(), ring.begin() + static_cast<long>(count)); };
  auto most = [&](auto make) {
    std::pair<size_t, std::vector<uint32_t>> best{0, {}};
    size_t lo = 0, hi = ring.size();  // the answer is in [lo, hi]; lo views are known to fit
    while (lo < hi) {
      const size_t mid = (lo + hi + 1) / 2;
      if (auto views = tour(make(mid))) {
        lo = mid;
        best = {mid, std::move(*views)};
      } else {
        hi = mid - 1;
      }
    }
    return best;
  };
  auto by_thinning = most(thinned);
  auto by_stretch = by_thinning.first == ring.size() ? decltype(by_thinning){} : most(stretch);
  path.views = by_stretch.first > by_thinning.first ? by_stretch.second : by_thinning.second;
  if (path.views.empty()) path.views = {ring[0], ring[0]};
  finishPath(p, &path);
  return path;
}

}  // namespace plan3d
