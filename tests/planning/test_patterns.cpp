// The patterns as flown (planning/patterns.hpp) on the built-in house, and on the city windows in
// ../shared/scenes (PLAN3D_SCENE_FILE names one; registered only when they are there).
#include <catch2/catch.hpp>
#include <cstdlib>

#include "house_fixture.hpp"
#include "pipeline/plan_job.hpp"
#include "planning/patterns.hpp"

using namespace plan3d;

namespace {

// Every size the bench flies of every pattern: inside the flight area, in safe space, above the
// ROI, and (nearly) all of its views kept.
void checkFlyable(const Job& job, const PositionValidator& validator) {
  const Box3 roi = job.roi.bounds();
  const Box3& bounds = validator.space().bounds;
  for (PatternKind kind : {PatternKind::kCircle, PatternKind::kMeander, PatternKind::kHemisphere}) {
    for (const auto& [name, options] : benchPatternSizes(kind, "pattern", roi, job.scene.ground_z_m)) {
      INFO(name << " (kind " << static_cast<int>(kind) << ")");
      const std::vector<ViewPose> poses = flyablePatternPoses(kind, roi, job.scene.ground_z_m, options, validator);
      CHECK(poses.size() >= static_cast<size_t>(0.9 * options.views));
      double lowest = INFINITY;
      for (const ViewPose& p : poses) {
        CHECK(validator.valid(p.position_m));
        CHECK(bounds.contains(p.position_m));
        lowest = std::min(lowest, p.position_m.z());
        // It looks at the ROI.
        CHECK(p.forward().dot((roi.center() - p.position_m).normalized()) > 0.99);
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

// Hidden from the plain listing: CTest runs it once per city window, with PLAN3D_SCENE_FILE set.
TEST_CASE("patterns fly above a city window, inside the flight area", "[.][shared]") {
  const char* path = std::getenv("PLAN3D_SCENE_FILE");
  REQUIRE(path != nullptr);
  PrepareOptions o = test::smallHouseOptions(500);
  o.site.scene = path;
  Preparation prep(o);
  checkFlyable(prep.job(), *prep.space().validator);
}
