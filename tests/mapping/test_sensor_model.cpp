#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "mapping/occupancy_map.hpp"

using namespace plan3d;

namespace {
// One ray along +x from the origin voxel to x = 2.1 m: voxels 0..9 are passed, voxel 10 is hit.
ScanPoints oneRay() {
  ScanPoints s;
  s.origins_m.push_back(Eigen::Vector3f(0.1f, 0.1f, 0.1f));
  s.points_m.push_back(Eigen::Vector3f(2.1f, 0.1f, 0.1f));
  return s;
}
double probAt(const OccupancyMap& m, double x) {
  const ObservedNode* n = m.tree().search(x, 0.1, 0.1);
  REQUIRE(n != nullptr);
  return n->getOccupancy();
}
}  // namespace

TEST_CASE("the paper's sensor model: probability after k hits and k misses, with clamping", "[mapping]") {
  OccupancyMap map;  // defaults: Plan3D Sec. 7
  const double hits[] = {0.7, 0.8448, 0.9270, 0.9674, 0.97, 0.97};
  const double misses[] = {0.4, 0.3077, 0.2286, 0.1649, 0.12, 0.12};
  for (int k = 0; k < 6; ++k) {
    map.integrate(oneRay());
    INFO("after " << k + 1 << " scans");
    CHECK(probAt(map, 2.1) == Approx(hits[k]).margin(1e-3));
    CHECK(probAt(map, 1.1) == Approx(misses[k]).margin(1e-3));
    CHECK(map.tree().search(1.1, 0.1, 0.1)->observations() == k + 1);
  }
  CHECK(map.scans() == 6);
}

TEST_CASE("free means below 0.25: two misses are not yet free, three are; never seen is unknown", "[mapping]") {
  OccupancyMap map;
  const octomap::OcTreeKey passed = map.tree().coordToKey(1.1, 0.1, 0.1);
  const octomap::OcTreeKey hit = map.tree().coordToKey(2.1, 0.1, 0.1);
  CHECK(map.state(passed) == VoxelState::kUnknown);
  map.integrate(oneRay());
  CHECK(map.state(passed) == VoxelState::kOccupied);  // p = 0.4: observed but not free
  map.integrate(oneRay());
  CHECK(map.state(passed) == VoxelState::kOccupied);  // p = 0.31
  map.integrate(oneRay());
  CHECK(map.state(passed) == VoxelState::kFree);      // p = 0.23
  CHECK(map.state(hit) == VoxelState::kOccupied);
  CHECK(map.state(Vec3(3.1, 0.1, 0.1)) == VoxelState::kUnknown);  // behind the hit
}

TEST_CASE("beyond the max range only free space up to the range is added", "[mapping]") {
  MapParams p;
  p.max_range_m = 1.0;
  OccupancyMap map(p);
  map.integrate(oneRay());  // the end point is 2 m away
  CHECK(map.tree().search(0.5, 0.1, 0.1) != nullptr);
  CHECK(map.tree().search(0.5, 0.1, 0.1)->getOccupancy() == Approx(0.4).margin(1e-4));
  CHECK(map.tree().search(1.5, 0.1, 0.1) == nullptr);
  CHECK(map.tree().search(2.1, 0.1, 0.1) == nullptr);
}

TEST_CASE("each voxel is updated once per scan even when many rays cross it", "[mapping]") {
  OccupancyMap map;
  ScanPoints s;
  s.origins_m.push_back(Eigen::Vector3f(0.1f, 0.1f, 0.1f));
  for (int i = 0; i < 50; ++i) s.points_m.push_back(Eigen::Vector3f(2.1f, 0.1f + 0.001f * i, 0.1f));
  map.integrate(s);
  CHECK(probAt(map, 1.1) == Approx(0.4).margin(1e-4));
  CHECK(probAt(map, 2.1) == Approx(0.7).margin(1e-4));
  // Per-point origins: two rays from different origins through the same voxel, one update.
  OccupancyMap two;
  ScanPoints t;
  t.origins_m = {Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(1.1f, -1.9f, 0.1f)};
  t.points_m = {Eigen::Vector3f(2.1f, 0.1f, 0.1f), Eigen::Vector3f(1.1f, 2.1f, 0.1f)};
  two.integrate(t);
  CHECK(probAt(two, 1.1) == Approx(0.4).margin(1e-4));
  CHECK(two.tree().search(1.1, 0.1, 0.1)->observations() == 1);
}

TEST_CASE("bad sensor parameters and scans are clear errors", "[mapping]") {
  MapParams p;
  p.prob_hit = 0.4;
  CHECK_THROWS_WITH(OccupancyMap(p), Catch::Contains("map.prob_hit"));
  p = MapParams();
  p.resolution_m = 0;
  CHECK_THROWS_WITH(OccupancyMap(p), Catch::Contains("map.resolution"));
  p = MapParams();
  p.max_range_m = std::nan("");
  CHECK_THROWS_WITH(OccupancyMap(p), Catch::Contains("map.max_range"));
  OccupancyMap map;
  ScanPoints s;
  s.points_m.push_back(Eigen::Vector3f(1, 1, 1));
  CHECK_THROWS_WITH(map.integrate(s), Catch::Contains("scan.origins"));
  s.origins_m.push_back(Eigen::Vector3f(0, 0, 0));
  s.points_m.push_back(Eigen::Vector3f(NAN, 1, 1));
  CHECK_THROWS_WITH(map.integrate(s), Catch::Contains("scan.origins") || Catch::Contains("scan.points[1]"));
}
