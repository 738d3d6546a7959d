#include "geo/enu.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <cmath>
#include <cstdio>

#include "core/camera.hpp"

namespace plan3d {

namespace {
GeoOrigin checked(const GeoOrigin& o) {
  o.check("origin");
  return o;
}
}  // namespace

EnuFrame::EnuFrame(const GeoOrigin& origin)
    : origin_(checked(origin)),
      frame_(origin.latitude_deg, origin.longitude_deg, origin.height_m, GeographicLib::Geocentric::WGS84()) {}

Vec3 EnuFrame::toLocal(const GeoPoint& p) const {
  Vec3 enu;
  frame_.Forward(p.latitude_deg, p.longitude_deg, p.height_m, enu.x(), enu.y(), enu.z());
  return enu;
}

GeoPoint EnuFrame::toGeo(const Vec3& enu_m) const {
  GeoPoint p;
  frame_.Reverse(enu_m.x(), enu_m.y(), enu_m.z(), p.latitude_deg, p.longitude_deg, p.height_m);
  return p;
}

Vec3 EnuFrame::ecefOf(const GeoPoint& p) const {
  Vec3 ecef;
  GeographicLib::Geocentric::WGS84().Forward(p.latitude_deg, p.longitude_deg, p.height_m, ecef.x(), ecef.y(),
                                             ecef.z());
  return ecef;
}

Eigen::Isometry3d EnuFrame::enuFromEcef() const {
  // The ENU axes in ECEF (Hofmann-Wellenhof, GNSS, eq. 10.13): east, north, up at the origin.
  const double lat = degToRad(origin_.latitude_deg), lon = degToRad(origin_.longitude_deg);
  Eigen::Matrix3d ecef_from_enu_rot;
  ecef_from_enu_rot.col(0) = Vec3(-std::sin(lon), std::cos(lon), 0);
  ecef_from_enu_rot.col(1) = Vec3(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  ecef_from_enu_rot.col(2) = Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  Eigen::Isometry3d ecef_from_enu = Eigen::Isometry3d::Identity();
  ecef_from_enu.linear() = ecef_from_enu_rot;
  ecef_from_enu.translation() = ecefOf(origin_);
  return ecef_from_enu.inverse();
}

bool sameOrigin(const GeoOrigin& a, const GeoOrigin& b) {
  Vec3 pa, pb;
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  earth.Forward(a.latitude_deg, a.longitude_deg, a.height_m, pa.x(), pa.y(), pa.z());
  earth.Forward(b.latitude_deg, b.longitude_deg, b.height_m, pb.x(), pb.y(), pb.z());
  return (pa - pb).norm() < kSameOrigin_m;
}

std::string originText(const GeoOrigin& o) {
  char text[96];
  std::snprintf(text, sizeof(text), "%.7f, %.7f, %.3f m", o.latitude_deg, o.longitude_deg, o.height_m);
  return text;
}

double compassHeadingDeg(double yaw_rad) {
  double h = std::fmod(90.0 - radToDeg(yaw_rad), 360.0);
  if (h < 0) h += 360.0;
  // -1e-14 (north through rounding) is north, not 359.99999999999997.
  if (h >= 360.0 - 1e-9) h = 0.0;
  return h;
}

double yawFromCompassDeg(double heading_deg) { return degToRad(90.0 - heading_deg); }

}  // namespace plan3d
