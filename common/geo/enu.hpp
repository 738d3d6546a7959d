#pragma once
/// The local planning frame: East-North-Up (x east, y north, z up, metres) at a site's WGS84
/// origin, through GeographicLib's LocalCartesian (exact, no flat-earth approximation). Every
/// conversion between plan3d's local metres and WGS84 goes through this one class.

#include <GeographicLib/LocalCartesian.hpp>
#include <Eigen/Geometry>
#include <string>

#include "core/geodetic.hpp"
#include "core/geometry.hpp"

namespace plan3d {

/// Thread-safe after construction (its methods are const and keep no state).
class EnuFrame {
 public:
  /// Throws InputError (field "origin") for an origin outside the WGS84 ranges.
  explicit EnuFrame(const GeoOrigin& origin);
  const GeoOrigin& origin() const { return origin_; }
  /// ENU metres of a WGS84 point.
  Vec3 toLocal(const GeoPoint& p) const;
  /// The WGS84 point at ENU metres.
  GeoPoint toGeo(const Vec3& enu_m) const;
  /// Earth-centred, earth-fixed (WGS84, m) <-> ENU: a rigid motion.
  Eigen::Isometry3d enuFromEcef() const;
  Vec3 ecefOf(const GeoPoint& p) const;

 private:
  GeoOrigin origin_;
  GeographicLib::LocalCartesian frame_;
};

/// Compass heading (degrees, 0 = north, clockwise, in [0, 360)) of a local yaw (radians from the
/// x axis = east, counter-clockwise, the ViewPose convention).
double compassHeadingDeg(double yaw_rad);
/// The local yaw (radians, from east, counter-clockwise) of a compass heading (degrees).
double yawFromCompassDeg(double heading_deg);

/// Two origins closer than this (m, in ECEF) are one frame: a plan's and its site's, a plan
/// request's and the planner's. Below what a GNSS fix can tell apart, above rounding.
constexpr double kSameOrigin_m = 1e-3;
/// Whether a and b are one point within kSameOrigin_m.
bool sameOrigin(const GeoOrigin& a, const GeoOrigin& b);
/// "52.0000000, 4.3700000, 45.000 m": an origin in messages.
std::string originText(const GeoOrigin& o);

/// The farthest a site's zones may lie from its origin (horizontally, m). Beyond it a site is
/// almost surely a typo in the origin or a zone in the wrong CRS, and far beyond line of sight.
constexpr double kMaxSiteRadius_m = 2000.0;

}  // namespace plan3d
