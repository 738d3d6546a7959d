#pragma once
/// JSON forms of plan3d's types (nlohmann-json), and the site file: ROI, no-fly zones and the
/// flight space. Readers throw InputError naming the JSON field (e.g. "site.no_fly[2].max").

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/camera.hpp"
#include "core/geodetic.hpp"
#include "core/geometry.hpp"
#include "mapping/occupancy_map.hpp"

namespace plan3d {

using Json = nlohmann::json;

Json toJson(const Vec3& v);
Json toJson(const Box3& b);
Json toJson(const Region& r);
Json toJson(const FlightSpace& s);
Json toJson(const VoxelCounts& c);
Json toJson(const ViewPose& p);  ///< position, yaw_deg, pitch_deg

Vec3 vec3FromJson(const Json& j, const std::string& field);
Box3 boxFromJson(const Json& j, const std::string& field);
/// {"box": {"min": [x,y,z], "max": [x,y,z]}} or {"polygon": [[x,y], ...], "z_min": a, "z_max": b}
Region regionFromJson(const Json& j, const std::string& field);
ViewPose viewPoseFromJson(const Json& j, const std::string& field);

/// A site: where to look (ROI), where not to fly (no-fly zones), where the drone may be.
struct Site {
  bool has_roi = false;
  Region roi;
  std::vector<Region> no_fly;
  bool has_flight_bounds = false;
  Box3 flight_bounds;
  bool has_min_altitude = false;
  double min_altitude_m = 0;
  std::optional<double> ground_z_m;  ///< the ground's height (altitudes are above it); default: the scene's
  /// The flight area (a prism: footprint and floor/ceiling); the flight bounds are its bounds
  /// (within flight_bounds if both are given).
  std::optional<PolygonPrism> flight_area;
  /// Where the local frame (ENU, m) sits on WGS84; needed by the geographic forms and the exports.
  std::optional<GeoOrigin> origin;
};

Json toJson(const GeoOrigin& o);
GeoOrigin geoOriginFromJson(const Json& j, const std::string& field);

/// Parses a site JSON document in local coordinates (m); missing parts stay unset (has_* false).
/// The geographic forms (lon/lat polygons, OGR zone files) are geo/'s loadGeoSite, which turns
/// them into this form first.
Site siteFromJson(const Json& j, const std::string& field = "site");
/// Reads and parses a site file. Throws InputError on a missing file, bad JSON or bad values.
Site loadSite(const std::string& path);

/// Parses JSON text; throws InputError naming `what` and the parse position on bad syntax.
Json parseJson(const std::string& text, const std::string& what);

/// Writes JSON (indented) through writeFileAtomic.
void writeJsonFile(const std::string& path, const Json& j);

}  // namespace plan3d
