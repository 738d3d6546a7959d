// The local ENU frame against GeographicLib's geodesic solutions and Geocentric.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <catch2/catch.hpp>
#include <random>

#include "core/camera.hpp"
#include "core/error.hpp"
#include "geo/enu.hpp"

using namespace plan3d;

namespace {
const GeoOrigin kDelft{52.0, 4.37, 43.0};

// Horizontal distance (m) between two WGS84 points, by the geodesic inverse problem.
double horizontalDistance(const GeoPoint& a, const GeoPoint& b) {
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latitude_deg, a.longitude_deg, b.latitude_deg, b.longitude_deg, s12);
  return s12;
}
}  // namespace

TEST_CASE("enu: 100 m east and 100 m north of the origin is the geodesic direct problem's point", "[geo]") {
  for (const GeoOrigin& o : {kDelft, GeoOrigin{-33.9, 151.2, 20.0}, GeoOrigin{64.1, -21.9, 0.0}}) {
    const EnuFrame frame(o);
    const GeoPoint p = frame.toGeo(Vec3(100, 100, 0));
    double lat = 0, lon = 0;
    // Azimuth 45 degrees (north-east) over the diagonal's length.
    GeographicLib::Geodesic::WGS84().Direct(o.latitude_deg, o.longitude_deg, 45.0, std::hypot(100.0, 100.0), lat, lon);
    CHECK(horizontalDistance(p, GeoPoint{lat, lon, 0}) < 1e-3);
    // The tangent plane rises above the ellipsoid by d^2 / 2R there (1.6 mm).
    CHECK(p.height_m - o.height_m == Approx(20000.0 / (2 * 6.37e6)).margin(2e-4));
  }
}

TEST_CASE("enu: local -> WGS84 -> local within 1 mm over a whole site", "[geo]") {
  const EnuFrame frame(kDelft);
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> xy(-2000, 2000), z(-20, 200);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    CHECK((frame.toLocal(frame.toGeo(p)) - p).norm() < 1e-3);
  }
}

TEST_CASE("enu: the ECEF rigid motion agrees with LocalCartesian", "[geo]") {
  const EnuFrame frame(kDelft);
  const Eigen::Isometry3d enu_from_ecef = frame.enuFromEcef();
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(120, -40, 30), Vec3(-800, 950, 80)}) {
    const GeoPoint g = frame.toGeo(p);
    double x, y, z;
    GeographicLib::Geocentric::WGS84().Forward(g.latitude_deg, g.longitude_deg, g.height_m, x, y, z);
    CHECK((enu_from_ecef * Vec3(x, y, z) - p).norm() < 1e-6);
  }
}

TEST_CASE("enu: compass headings are 0 at north, clockwise", "[geo]") {
  CHECK(compassHeadingDeg(0.0) == Approx(90));              // local yaw 0 looks east
  CHECK(compassHeadingDeg(kPi / 2) == Approx(0).margin(1e-9));  // +y is north
  CHECK(compassHeadingDeg(kPi) == Approx(270));
  CHECK(compassHeadingDeg(-kPi / 2) == Approx(180));
  CHECK(compassHeadingDeg(kPi / 4) == Approx(45));
  for (double h : {0.0, 10.0, 135.0, 359.0}) CHECK(compassHeadingDeg(yawFromCompassDeg(h)) == Approx(h).margin(1e-9));
}

TEST_CASE("enu: an origin outside WGS84's ranges names its field", "[geo]") {
  CHECK_THROWS_WITH(EnuFrame(GeoOrigin{95, 4, 0}), Catch::Contains("origin.latitude_deg = 95"));
  CHECK_THROWS_WITH(EnuFrame(GeoOrigin{52, 190, 0}), Catch::Contains("origin.longitude_deg = 190"));
  CHECK_THROWS_AS(EnuFrame(GeoOrigin{52, 4, 1e6}), InputError);
}
