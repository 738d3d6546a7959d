#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/geometry.hpp"

using namespace plan3d;

TEST_CASE("box check names the field and the value of a bad box", "[core]") {
  Box3 ok(Vec3(0, 0, 0), Vec3(1, 2, 3));
  REQUIRE_NOTHROW(ok.check("roi"));

  Box3 inverted(Vec3(0, 5, 0), Vec3(1, 2, 3));
  try {
    inverted.check("roi");
    FAIL("inverted box accepted");
  } catch (const InputError& e) {
    CHECK(e.field() == "roi.max.y");
    CHECK(std::string(e.what()).find("roi.min.y") != std::string::npos);
  }
  Box3 empty(Vec3(0, 0, 1), Vec3(1, 1, 1));
  CHECK_THROWS_WITH(empty.check("roi"), Catch::Contains("roi.max.z"));
  Box3 nan(Vec3(0, 0, 0), Vec3(1, std::nan(""), 1));
  CHECK_THROWS_WITH(nan.check("no_fly[0]"), Catch::Contains("no_fly[0].max.y") && Catch::Contains("finite"));
  Box3 inf(Vec3(-std::numeric_limits<double>::infinity(), 0, 0), Vec3(1, 1, 1));
  CHECK_THROWS_WITH(inf.check("roi"), Catch::Contains("roi.min.x"));
}

TEST_CASE("box containment, intersection and growth", "[core]") {
  const Box3 b(Vec3(0, 0, 0), Vec3(2, 2, 2));
  CHECK(b.contains(Vec3(0, 0, 0)));
  CHECK(b.contains(Vec3(2, 1, 1)));
  CHECK_FALSE(b.contains(Vec3(2.01, 1, 1)));
  CHECK(b.intersects(Box3(Vec3(1.5, 1.5, 1.5), Vec3(3, 3, 3))));
  CHECK_FALSE(b.intersects(Box3(Vec3(2.5, 0, 0), Vec3(3, 1, 1))));
  CHECK(b.expanded(1).contains(Vec3(-0.9, 2.9, 1)));
}

TEST_CASE("polygon prism: containment, bounds and validation", "[core]") {
  PolygonPrism l_shape;
  l_shape.footprint_m = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  l_shape.z_min_m = 0;
  l_shape.z_max_m = 3;
  REQUIRE_NOTHROW(l_shape.check("roi"));
  CHECK(l_shape.contains(Vec3(0.5, 3, 1)));
  CHECK(l_shape.contains(Vec3(3, 0.5, 1)));
  CHECK_FALSE(l_shape.contains(Vec3(3, 3, 1)));  // the notch
  CHECK_FALSE(l_shape.contains(Vec3(0.5, 0.5, 3.5)));
  CHECK(l_shape.bounds().max_m.isApprox(Vec3(4, 4, 3)));

  PolygonPrism bow_tie = l_shape;
  bow_tie.footprint_m = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  CHECK_THROWS_WITH(bow_tie.check("roi"), Catch::Contains("intersects itself"));
  PolygonPrism two = l_shape;
  two.footprint_m = {{0, 0}, {1, 1}};
  CHECK_THROWS_WITH(two.check("no_fly[1]"), Catch::Contains("no_fly[1].footprint"));
  PolygonPrism flat = l_shape;
  flat.z_max_m = -1;
  CHECK_THROWS_WITH(flat.check("roi"), Catch::Contains("roi.z_max"));
  PolygonPrism nan = l_shape;
  nan.footprint_m[2].x() = std::nan("");
  CHECK_THROWS_WITH(nan.check("roi"), Catch::Contains("roi.footprint[2].x"));
}

TEST_CASE("region of a prism intersects boxes only where the footprint is", "[core]") {
  PolygonPrism tri;
  tri.footprint_m = {{0, 0}, {10, 0}, {0, 10}};
  tri.z_min_m = 0;
  tri.z_max_m = 5;
  const Region r = Region::fromPrism(tri);
  CHECK(r.intersects(Box3(Vec3(1, 1, 1), Vec3(2, 2, 2))));
  CHECK_FALSE(r.intersects(Box3(Vec3(8, 8, 1), Vec3(9, 9, 2))));   // beyond the hypotenuse
  CHECK(r.intersects(Box3(Vec3(-1, -1, -1), Vec3(11, 11, 6))));    // encloses it
  CHECK_FALSE(r.intersects(Box3(Vec3(1, 1, 6), Vec3(2, 2, 7))));   // above
}

TEST_CASE("flight space admits a drone only inside, above the minimum altitude, outside no-fly zones", "[core]") {
  FlightSpace s;
  s.bounds = Box3(Vec3(-10, -10, 0), Vec3(10, 10, 20));
  s.ground_z_m = 0;
  s.min_altitude_m = 2;
  s.no_fly.push_back(Region::fromBox(Box3(Vec3(2, 2, 0), Vec3(4, 4, 20))));
  REQUIRE_NOTHROW(s.check("flight_space"));
  const Vec3 half(0.5, 0.5, 0.3);
  CHECK(s.allows(Vec3(0, 0, 5), half));
  CHECK_FALSE(s.allows(Vec3(0, 0, 1.5), half));      // too low
  CHECK_FALSE(s.allows(Vec3(0, 0, 25), half));       // outside
  CHECK_FALSE(s.allows(Vec3(1.6, 3, 5), half));      // box touches the zone
  CHECK(s.allows(Vec3(1.4, 3, 5), half));
  s.min_altitude_m = 30;
  CHECK_THROWS_WITH(s.check("flight_space"), Catch::Contains("flight_space.min_altitude"));
}

TEST_CASE("numeric requirements report field and value", "[core]") {
  CHECK_THROWS_WITH(requirePositive(-1, "budget_m"), Catch::Contains("budget_m = -1"));
  CHECK_THROWS_WITH(requirePositive(std::nan(""), "budget_m"), Catch::Contains("finite"));
  CHECK_THROWS_WITH(requireInRange(2, 0, 1, "alpha"), Catch::Contains("alpha = 2"));
  CHECK_NOTHROW(requireNonNegative(0, "x"));
}
