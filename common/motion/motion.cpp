#include "motion/motion.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <limits>
#include <cmath>
#include <mutex>

#include "core/error.hpp"

namespace plan3d {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL's RNGs draw their seeds from one global generator: give the planner and its sampler
// seeds of their own so that a motion does not depend on what other threads planned before.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, uint32_t seed) : og::RRTstar(si) { rng_.setLocalSeed(seed); }
};

void quietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

Vec3 toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return Vec3(r->values[0], r->values[1], r->values[2]);
}

}  // namespace

void MotionParams::check() const {
  requireInRange(check_step_m, 0.005, 5.0, "motion.check_step");
  if (rrt_iterations < 0 || rrt_iterations > 1000000)
    throw InputError("motion.rrt_iterations", toText(rrt_iterations), "must be within [0, 1000000]");
  requireInRange(rrt_time_limit_s, 0.0, 60.0, "motion.rrt_time_limit");
  requireInRange(rrt_box_growth, 0.0, 10.0, "motion.rrt_box_growth");
}

namespace {

// Segment a-b against a box grown by `half` (the drone's box swept along the segment meets
// the zone iff the centre's segment meets the grown zone): slab test.
bool segmentHitsBox(const Vec3& a, const Vec3& b, const Box3& zone, const Vec3& half) {
  const Vec3 lo = zone.min_m - half, hi = zone.max_m + half;
  double t0 = 0, t1 = 1;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

bool MotionChecker::segmentValid(const Vec3& a, const Vec3& b, double step_m) const {
  const PositionValidator& v = validator_;
  const FlightSpace& space = v.space();
  const Vec3& half = v.halfExtent();
  // Bounds and minimum altitude are convex: the ends decide.
  if (!space.bounds.contains(a) || !space.bounds.contains(b)) return false;
  if (std::min(a.z(), b.z()) - space.ground_z_m < space.min_altitude_m) return false;
  // No-fly zones: exact for boxes; prisms at the check step, with the box grown to cover the
  // motion between two checks.
  const double len = (b - a).norm();
  for (const Region& zone : space.no_fly) {
    if (zone.kind == Region::Kind::kBox) {
      if (segmentHitsBox(a, b, zone.box, half)) return false;
      continue;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
    const Vec3 grown = half + Vec3::Constant(0.5 * step_m);
    for (int k = 0; k <= n; ++k) {
      const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
      if (zone.intersects(Box3(p - grown, p + grown))) return false;
    }
  }
  // Free space: every voxel the centre passes through must be safe (3D DDA, Amanatides & Woo).
  // This is exact, so no step can skip the corner of an unsafe voxel.
  const VoxelGrid& grid = v.grid();
  Eigen::Vector3i c = grid.voxelOf(a);
  const Eigen::Vector3i end = grid.voxelOf(b);
  if (!v.safeVoxel(c.x(), c.y(), c.z())) return false;
  const Vec3 d = b - a;
  const Vec3 origin = grid.minCorner();
  const double res = grid.resolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
    if (step[i] == 0) {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double border = origin[i] + (c[i] + (step[i] > 0 ? 1 : 0)) * res;
    t_max[i] = (border - a[i]) / d[i];
    t_delta[i] = res / std::abs(d[i]);
  }
  for (int guard = 0; c != end && guard < 10000000; ++guard) {
    const int axis = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    if (t_max[axis] > 1.0) break;  // rounding: the end voxel lies just past t = 1
    c[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    if (!v.safeVoxel(c.x(), c.y(), c.z())) return false;
  }
  return v.safeVoxel(end.x(), end.y(), end.z());
}

bool MotionChecker::pathValid(const std::vector<Vec3>& points, double step_m) const {
  if (points.empty()) return false;
  if (points.size() == 1) return positionValid(points[0]);
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    if (!segmentValid(points[i], points[i + 1], step_m)) return false;
  }
  return true;
}

double polylineLength(const std::vector<Vec3>& points) {
  double len = 0;
  for (size_t i = 0; i + 1 < points.size(); ++i) len += (points[i + 1] - points[i]).norm();
  return len;
}

std::optional<std::vector<Vec3>> planRrtStar(const MotionChecker& checker, const Vec3& from, const Vec3& to,
                                             const MotionParams& params, uint64_t seed) {
  quietOmpl();
  if (!checker.positionValid(from) || !checker.positionValid(to)) return std::nullopt;
  const double dist = (to - from).norm();
  const double grow = std::max(2.0, params.rrt_box_growth * dist);
  Box3 box(from.cwiseMin(to) - Vec3::Constant(grow), from.cwiseMax(to) + Vec3::Constant(grow));
  box = box.intersection(checker.validator().space().bounds);
  if (box.empty()) return std::nullopt;

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, box.min_m[i]);
    bounds.setHigh(i, box.max_m[i]);
  }
  space->setBounds(bounds);
  const auto sampler_seed = static_cast<uint32_t>(seed * 2654435761u + 1);
  space->setStateSamplerAllocator(
      [sampler_seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, sampler_seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&checker](const ob::State* s) { return checker.positionValid(toVec(s)); });
  si->setStateValidityCheckingResolution(params.check_step_m / space->getMaximumExtent());
  si->setup();

  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < 3; ++i) {
    start[i] = from[i];
    goal[i] = to[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, 1e-6);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  auto planner = std::make_shared<SeededRrtStar>(si, static_cast<uint32_t>(seed));
  planner->setRange(std::max(1.0, 0.25 * box.size().maxCoeff()));
  planner->setProblemDefinition(pdef);
  planner->setup();

  int iterations = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(params.rrt_time_limit_s);
  const ob::PlannerTerminationCondition ptc([&] {
    return ++iterations > params.rrt_iterations || std::chrono::steady_clock::now() > deadline;
  });
  planner->solve(ptc);
  if (!pdef->hasExactSolution()) return std::nullopt;
  const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Vec3> points;
  for (size_t i = 0; i < path->getStateCount(); ++i) points.push_back(toVec(path->getState(i)));
  points.front() = from;
  points.back() = to;
  // Shortcut: keep a vertex only where the straight line past it is blocked.
  std::vector<Vec3> shortcut{points.front()};
  size_t i = 0;
  while (i + 1 < points.size()) {
    size_t j = points.size() - 1;
    while (j > i + 1 && !checker.segmentValid(points[i], points[j])) --j;
    shortcut.push_back(points[j]);
    i = j;
  }
  if (!checker.pathValid(shortcut)) return std::nullopt;
  return shortcut;
}

}  // namespace plan3d
