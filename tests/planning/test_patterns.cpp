// The patterns as flown (planning/patterns.hpp) on the built-in house, and on the city windows in
// ../shared/scenes (PLAN3D_SCENE_FILE names one; registered only when they are there).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdlib>
#include <set>

#include "house_fixture.hpp"
#include "pipeline/plan_job.hpp"
#include "planning/patterns.hpp"
#include "scoring/information.hpp"

using namespace plan3d;

namespace {

// Every size the bench flies of every pattern: inside the flight area, in safe space, above the
// ROI, (nearly) all of its views kept, and each looking towards the ROI centre at a point no
// farther than `look_within_m` (the centre itself where that is close enough, else 45 deg down or
// steeper).
void checkFlyable(const Job& job, const PositionValidator& validator) {
  const Box3 roi = job.roi.bounds();
  const Vec3 centre = roi.center();
  const Box3& bounds = validator.space().bounds;
  const double look_within_m = InfoParams().max_range_m;  // what plan3d plan passes by default
  for (PatternKind kind : {PatternKind::kCircle, PatternKind::kMeander, PatternKind::kHemisphere}) {
    for (const auto& [name, options] : benchPatternSizes(kind, "pattern", roi, job.scene.ground_z_m, look_within_m)) {
      INFO(name << " (kind " << static_cast<int>(kind) << ")");
      const std::vector<ViewPose> poses =
          flyablePatternPoses(kind, roi, job.scene.ground_z_m, options, validator, look_within_m);
      CHECK(poses.size() >= static_cast<size_t>(0.9 * options.views));
      double lowest = INFINITY;
      for (const ViewPose& p : poses) {
        CHECK(validator.valid(p.position_m));
        CHECK(bounds.contains(p.position_m));
        lowest = std::min(lowest, p.position_m.z());
        const Vec3 to_centre = centre - p.position_m;
        const Vec3 f = p.forward();
        if (to_centre.norm() <= look_within_m) {
          CHECK(f.dot(to_centre.normalized()) > 0.99);  // the centre itself
          continue;
        }
        // Farther: down (45 deg or steeper) and towards the centre, its axis meeting the centre's
        // height within reach.
        REQUIRE(f.z() < 0);
        CHECK(-f.z() >= std::sin(degToRad(45)) - 1e-6);
        const double axis_m = (p.position_m.z() - centre.z()) / -f.z();
        CHECK(axis_m <= look_within_m + 1e-6);
        const Vec2 horizontal = f.head<2>();
        if (horizontal.norm() > 1e-6) CHECK(horizontal.normalized().dot(to_centre.head<2>().normalized()) > 0.99);
      }
      // Above everything in the ROI, with the drone's box (the clearance where the map knows it free).
      CHECK(lowest > roi.max_m.z() + validator.halfExtent().z());
    }
  }
}

}  // namespace

TEST_CASE("patterns fly above the house, inside the flight area, as much as the budget allows", "[planning]") {
  const test::House& h = test::house();
  checkFlyable(h.job(), *h.space().validator);
  // Planned: a small budget flies part of the circle, a large one all of it.
  PlanJobOptions o;
  o.method = "circle";
  o.pattern.views = 24;
  o.budget = {Budget::Kind::kDistance, 5000.0};
  const PlanJobResult all = planJob(h.prep, o);
  CHECK(all.check_errors.empty());
  CHECK(all.plan.captures() >= 22);
  o.budget.value = 0.5 * all.plan.length_m;
  const PlanJobResult half = planJob(h.prep, o);
  CHECK(half.check_errors.empty());
  CHECK(half.plan.length_m <= o.budget.value + 1e-6);
  CHECK(half.plan.captures() >= 6);
  CHECK(half.plan.captures() < all.plan.captures());
}

TEST_CASE("a pattern view farther from the ROI centre than its reach looks down towards it at 45 deg, within reach",
          "[planning]") {
  const Vec3 centre(0, 0, 10);
  // Within reach: the centre.
  CHECK((patternTarget(Vec3(30, 0, 30), centre, 60) - centre).norm() < 1e-9);
  // 120 m out, 20 m above the centre's height: 45 deg down towards the centre.
  const Vec3 view(120, 0, 30), t = patternTarget(view, centre, 60);
  CHECK(t.x() == Approx(100));
  CHECK(t.y() == Approx(0).margin(1e-9));
  CHECK(t.z() == Approx(10));
  // 50 m above it: 45 deg would reach the centre's height 71 m away; steeper, so the axis is 60 m.
  const Vec3 mid(120, 0, 60), steep = patternTarget(mid, centre, 60);
  CHECK((steep - mid).norm() == Approx(60));
  CHECK(steep.z() == Approx(10));
  CHECK(steep.x() < mid.x());
  // Higher than the reach: straight down.
  const Vec3 high(120, 0, 100), down = patternTarget(high, centre, 60);
  CHECK(down.x() == Approx(120));
  CHECK(down.z() == Approx(10));
}

TEST_CASE("a pattern's tour flies its largest joined group, not the lone view nearest the start", "[planning]") {
  const ViewpointGraph& g = test::house().graph();
  const uint32_t largest = g.componentOf([&] {
    uint32_t v = 0;
    while (g.componentSize(g.componentOf(v)) != g.largestComponentSize()) ++v;
    return v;
  }());
  std::vector<uint32_t> nodes;
  for (uint32_t v = 0; v < g.nodeCount() && nodes.empty(); ++v)
    if (g.componentOf(v) != largest) nodes.push_back(v);  // a view joined to none of the others
  REQUIRE(nodes.size() == 1);
  for (uint32_t v = 0; v < g.nodeCount() && nodes.size() < 9; ++v)
    if (g.componentOf(v) == largest) nodes.push_back(v);
  const Objective objective(g, ObjectiveParams{});
  const TravelDistances travel(g, 64);
  const PlanningProblem problem{objective, travel, nodes[0], nodes[0], 1e6, 0, {}};
  const ViewpointPath path = patternTour(problem, nodes, g.views[nodes[0]].position_m, g);
  std::set<uint32_t> flown(path.views.begin(), path.views.end());
  CHECK(flown == std::set<uint32_t>(nodes.begin() + 1, nodes.end()));
  CHECK(path.views.front() == path.views.back());
}

TEST_CASE("the small meander's views offered as candidates: scored, joined view to view, and planned on",
          "[planning]") {
  PrepareOptions o = test::smallHouseOptions(200);
  o.graph.meander_candidates = true;
  Preparation prep(o);
  const ViewpointGraph& g = prep.graph();
  const GraphBuildStats& stats = prep.stats();
  // Exactly the bench's small meander as flown, after Alg. 2's candidates.
  const Job& job = prep.job();
  const double reach_m = o.graph.scoring.max_range_m;
  const PatternOptions small =
      benchPatternSizes(PatternKind::kMeander, "meander", job.roi.bounds(), job.scene.ground_z_m, reach_m).front().second;
  const std::vector<ViewPose> meander = flyablePatternPoses(PatternKind::kMeander, job.roi.bounds(), job.scene.ground_z_m,
                                                            small, *prep.space().validator, reach_m);
  REQUIRE(meander.size() >= 40);
  REQUIRE(stats.from_meander == meander.size());
  REQUIRE(g.nodeCount() == stats.from_growth + stats.from_random + meander.size());
  const uint32_t first = static_cast<uint32_t>(g.nodeCount() - meander.size());
  // Flown view to view: each is joined to every one of its kPatternNeighbours nearest meander
  // views that it can match (Eq. 8) by a free straight line (whatever Alg. 3's K nearest were).
  const MotionChecker& checker = *prep.space().checker;
  size_t seeing = 0, required = 0;
  for (uint32_t i = 0; i < meander.size(); ++i) {
    const uint32_t v = first + i;
    CHECK((g.views[v].position_m - meander[i].position_m).norm() < 1e-9);
    if (g.observations[v].voxelCount() > 0) ++seeing;
    std::vector<uint32_t> nearest;
    for (uint32_t j = first; j < g.nodeCount(); ++j)
      if (j != v) nearest.push_back(j);
    std::sort(nearest.begin(), nearest.end(), [&](uint32_t a, uint32_t b) {
      return (g.views[a].position_m - g.views[v].position_m).squaredNorm() <
             (g.views[b].position_m - g.views[v].position_m).squaredNorm();
    });
    nearest.resize(std::min<size_t>(nearest.size(), kPatternNeighbours));
    for (uint32_t j : nearest) {
      if (!matchable(g.observations[v], g.observations[j], o.graph.graph.alpha) ||
          !checker.segmentValid(g.views[v].position_m, g.views[j].position_m))
        continue;
      ++required;
      bool edge = false;
      for (const auto* n = g.neighborsBegin(v); n != g.neighborsEnd(v); ++n) edge = edge || n->node == j;
      INFO("meander view " << i << " and " << j - first);
      CHECK(edge);
    }
  }
  CHECK(seeing >= meander.size() * 9 / 10);  // above the house, nearly every view sees some of it
  CHECK(required >= meander.size());         // the check above is not empty
  // The planner may take them: a plan on this graph passes its recheck.
  PlanJobOptions plan;
  plan.method = "portfolio";
  plan.budget = {Budget::Kind::kDistance, 300.0};
  const PlanJobResult r = planJob(prep, plan);
  CHECK(r.check_errors.empty());
  CHECK(r.plan.captures() > 10);
}

// Hidden from the plain listing: CTest runs it once per city window, with PLAN3D_SCENE_FILE set.
TEST_CASE("patterns fly above a city window, inside the flight area", "[.][shared]") {
  const char* path = std::getenv("PLAN3D_SCENE_FILE");
  REQUIRE(path != nullptr);
  PrepareOptions o = test::smallHouseOptions(500);
  o.site.scene = path;
  Preparation prep(o);
  checkFlyable(prep.job(), *prep.space().validator);
  // Flown: with budget to spare, each size of each pattern flies a tour of several views (those of
  // its largest joined group; on a city block at 500 candidates that is still far from all of its
  // flyable views, as neighbours are often not matchable or have unknown space between them), and
  // its plan passes the recheck.
  const Box3 roi = prep.job().roi.bounds();
  const double look_within_m = InfoParams().max_range_m;
  for (const char* method : {"circle", "meander", "hemisphere"}) {
    const PlanMethod& m = findPlanMethod(method);
    for (const auto& [name, size] : benchPatternSizes(*m.pattern, method, roi, prep.job().scene.ground_z_m, look_within_m)) {
      INFO(name);
      const size_t flyable =
          flyablePatternPoses(*m.pattern, roi, prep.job().scene.ground_z_m, size, *prep.space().validator, look_within_m)
              .size();
      PlanJobOptions plan;
      plan.method = method;
      plan.pattern = size;
      plan.budget = {Budget::Kind::kDistance, 100000.0};
      const PlanJobResult r = planJob(prep, plan);
      CHECK(r.check_errors.empty());
      CHECK(flyable >= 0.9 * size.views);
      CHECK(r.plan.captures() >= 3);
    }
  }
}
