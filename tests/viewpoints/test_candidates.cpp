#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "mapping/voxel_grid.hpp"
#include "house_fixture.hpp"
#include "viewpoints/candidates.hpp"

using namespace plan3d;

namespace {

// Candidates grown on the house's map from its initial scan's views.
CandidateSet grow(const test::House& h, const FlightSpace& space, const CandidateParams& p) {
  const PositionValidator validator(h.grid(), space, p.drone);
  return generateCandidates(validator, h.job().roi, h.scan().views, p);
}

double distanceToBox(const Vec3& p, const Box3& b) {
  return (b.min_m - p).cwiseMax(p - b.max_m).cwiseMax(Vec3::Zero()).norm();
}

}  // namespace

TEST_CASE("every candidate's drone box is in known free space, inside the flight space, outside no-fly zones", "[viewpoints]") {
  const test::House& h = test::house();
  FlightSpace space = h.job().space;
  // A no-fly zone over the garage.
  space.no_fly.push_back(Region::fromBox(Box3(Vec3(5, -5, 0), Vec3(15, 5, 40))));
  CandidateParams p;
  p.max_count = 1500;
  const CandidateSet set = grow(h, space, p);
  REQUIRE(set.views.size() >= 1000);
  CHECK(set.seeds_used > 0);
  const Vec3 half = p.drone.collisionHalfExtent();
  for (const ViewPose& v : set.views) {
    const Vec3& c = v.position_m;
    // Every voxel the box touches, checked one by one against the map itself.
    const Eigen::Vector3i lo = h.grid().voxelOf(c - half), hi = h.grid().voxelOf(c + half);
    bool all_free = true;
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x)
          all_free &= h.map().state(h.grid().center(x, y, z)) == VoxelState::kFree;
    CHECK(all_free);
    CHECK(space.bounds.contains(c));
    CHECK(c.z() - space.ground_z_m >= space.min_altitude_m);
    CHECK_FALSE(space.no_fly[0].intersects(Box3(c - half, c + half)));
    CHECK(v.pitch_rad <= 0.0);
    CHECK(v.pitch_rad >= -kPi / 2);
  }
}

TEST_CASE("candidates are dense near the ROI and sparse far from it, and look towards it", "[viewpoints]") {
  const test::House& h = test::house();
  CandidateParams p;
  p.max_count = 3000;
  const CandidateSet set = grow(h, h.job().space, p);
  const Box3 roi = h.job().roi.bounds();
  double near_nn = 0, far_nn = 0;
  int near_n = 0, far_n = 0;
  double cos_sum = 0, far_cos = 0;
  for (size_t i = 0; i < set.views.size(); ++i) {
    double nn = INFINITY;
    for (size_t j = 0; j < set.views.size(); ++j)
      if (j != i) nn = std::min(nn, (set.views[i].position_m - set.views[j].position_m).norm());
    const double d = distanceToBox(set.views[i].position_m, roi);
    if (d < 3) {
      near_nn += nn;
      ++near_n;
    } else if (d > 10) {
      far_nn += nn;
      ++far_n;
      far_cos += set.views[i].forward().dot((roi.center() - set.views[i].position_m).normalized());
    }
    cos_sum += set.views[i].forward().dot((roi.center() - set.views[i].position_m).normalized());
  }
  REQUIRE(near_n > 10);
  REQUIRE(far_n > 10);
  CHECK(far_nn / far_n > 1.3 * near_nn / near_n);
  CHECK(near_nn / near_n >= p.min_separation * p.base_step_m - 1e-9);
  // The noise (std = the ROI's angular range) spreads views near the ROI, but they face it on
  // average, and more so farther out where it spans a narrower angle.
  CHECK(cos_sum / set.views.size() > 0.15);
  CHECK(far_cos / far_n > 0.15);
}

TEST_CASE("orientations: towards the ROI centre, Gaussian with the ROI's angular radius as std", "[viewpoints]") {
  const Box3 roi(Vec3(-10, -10, 0), Vec3(10, 10, 10));
  std::mt19937_64 rng(3);
  // From 100 m away the box spans atan(10 / 100) * 2 = 11.4 degrees of yaw.
  const Vec3 p(100, 0, 5);
  double sum = 0, sum_sq = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const ViewPose v = sampleOrientation(p, roi, 1.0, rng);
    double dyaw = v.yaw_rad - kPi;  // the centre is at yaw 180 deg
    while (dyaw > kPi) dyaw -= 2 * kPi;
    while (dyaw < -kPi) dyaw += 2 * kPi;
    sum += dyaw;
    sum_sq += dyaw * dyaw;
    CHECK(v.pitch_rad <= 0.0);
    CHECK(v.pitch_rad >= -kPi / 2);
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  const double radius = std::atan2(10.0, 90.0);  // nearest corners at x = 90 m span the most
  CHECK(std::abs(mean) < 0.01);
  CHECK(sd == Approx(radius).epsilon(0.1));
  // With no noise, exactly towards the centre.
  const ViewPose exact = sampleOrientation(p, roi, 0.0, rng);
  CHECK(exact.forward().isApprox((roi.center() - p).normalized(), 1e-9));
}

TEST_CASE("candidate generation is deterministic for a seed", "[viewpoints]") {
  const test::House& h = test::house();
  CandidateParams p;
  p.max_count = 800;
  const CandidateSet a = grow(h, h.job().space, p);
  const CandidateSet b = grow(h, h.job().space, p);
  REQUIRE(a.views.size() == b.views.size());
  for (size_t i = 0; i < a.views.size(); ++i) {
    CHECK(a.views[i].position_m == b.views[i].position_m);
    CHECK(a.views[i].yaw_rad == b.views[i].yaw_rad);
  }
  p.seed = 2;
  const CandidateSet c = grow(h, h.job().space, p);
  bool differs = false;
  for (size_t i = 0; i < std::min(a.views.size(), c.views.size()); ++i) differs |= a.views[i].yaw_rad != c.views[i].yaw_rad;
  CHECK(differs);
}

TEST_CASE("too few grown candidates are topped up with random free positions", "[viewpoints]") {
  const test::House& h = test::house();
  CandidateParams p;
  p.max_count = 400;
  p.min_count = 400;
  p.base_step_m = 12;  // a coarse lattice cannot reach 400 ...
  p.min_separation = 0.05;  // ... but random positions may lie between its points
  const CandidateSet set = grow(h, h.job().space, p);
  CHECK(set.from_random > 0);
  CHECK(set.views.size() == 400);
  const PositionValidator validator(h.grid(), h.job().space, p.drone);
  for (const ViewPose& v : set.views) CHECK(validator.valid(v.position_m));
}

TEST_CASE("bad candidate parameters are clear errors", "[viewpoints]") {
  CandidateParams p;
  p.max_count = 0;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("candidates.max_count"));
  p = CandidateParams();
  p.min_count = -1;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("candidates.min_count"));
  p = CandidateParams();
  p.base_step_m = std::nan("");
  CHECK_THROWS_WITH(p.check(), Catch::Contains("candidates.base_step"));
  p = CandidateParams();
  p.drone.margin_m = -1;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("drone.margin"));
}
