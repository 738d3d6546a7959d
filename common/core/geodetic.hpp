#pragma once
/// A site's geodetic origin: where the local planning frame (East-North-Up, metres) sits on the
/// WGS84 ellipsoid. The conversions live in geo/ (GeographicLib); this is the plain value that
/// site files, plans and messages carry.

#include <string>

namespace plan3d {

/// A WGS84 point: latitude and longitude (degrees) and ellipsoidal height (m; not above mean sea
/// level: no geoid grids are packaged, so every height plan3d writes is ellipsoidal or above home).
struct GeoPoint {
  double latitude_deg = 0;
  double longitude_deg = 0;
  double height_m = 0;
  /// Throws InputError naming `field` (e.g. "site.origin.latitude_deg") for a latitude outside
  /// [-90, 90], a longitude outside [-180, 180] or a height outside [-1000, 10000] m.
  void check(const std::string& field) const;
  bool operator==(const GeoPoint& o) const {
    return latitude_deg == o.latitude_deg && longitude_deg == o.longitude_deg && height_m == o.height_m;
  }
};

/// The point the local planning frame (East-North-Up) is centred at.
using GeoOrigin = GeoPoint;

}  // namespace plan3d
