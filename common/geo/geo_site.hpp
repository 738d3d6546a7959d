#pragma once
/// Sites in the coordinates an operator has: a WGS84 origin, and the ROI, no-fly zones and flight
/// area as longitude/latitude polygons with floor and ceiling heights, in the site JSON or in any
/// vector source GDAL/OGR reads (GeoJSON, KML, GeoPackage, Shapefile ...), in WGS84 or in a
/// projected CRS (transformed through GDAL's PROJ). See docs/FORMATS.md ("Geographic sites").

#include <optional>
#include <string>
#include <vector>

#include "geo/enu.hpp"
#include "io/json_io.hpp"

namespace plan3d {

/// A zone as an OGR source gives it, before it is placed in the local frame.
struct GeoZone {
  enum class Role { kRoi, kNoFly, kFlightArea };
  Role role = Role::kNoFly;
  std::string name;                                 ///< the feature's, for messages
  std::string field;                                ///< "FILE feature N (ROLE)", for errors
  std::string vertices_key = "polygon";             ///< the vertices' name in errors (FIELD.KEY[k])
  std::vector<GeoPoint> ring;                       ///< outer ring, WGS84, not closed
  std::optional<double> floor_m, ceiling_m;
  bool above_ground = true;                         ///< heights above the ground, else above the origin
};

struct GeoSource {
  std::vector<GeoZone> zones;
  std::optional<GeoPoint> origin;  ///< a Point feature with role "origin"
};

/// Reads the polygons (and the origin point) of an OGR source. Each feature's attributes:
/// `role` (roi | no_fly | flight_area | origin; else its name), `floor_m`, `ceiling_m`,
/// `heights` (ground | origin). `crs`, if given, overrides the layers' own CRS; a layer without
/// one is WGS84 longitude/latitude (as GeoJSON and KML define). Throws InputError naming the file
/// and the feature for an unreadable file, an unknown CRS or role, or a source without polygons.
GeoSource readGeoSource(const std::string& path, const std::string& crs = "");

/// Loads a site file: a JSON site (docs/FORMATS.md), whose regions may be local (m) or
/// geographic (`polygon_lonlat` + `floor_m`/`ceiling_m`) and which may name an OGR `zones` file;
/// or an OGR source itself (any other extension). Geographic parts need the origin (the JSON's
/// `origin` or the source's origin point). Every zone must lie within kMaxSiteRadius_m of it.
/// Throws InputError naming the field and the value.
Site loadGeoSite(const std::string& path);

/// A site JSON document (a site file's form, but no `zones` file: files are read only from a site
/// file), its geographic parts placed in the ENU frame at its `origin`, else at fallback_origin
/// (which the site then has). A DDS plan request's site. Throws InputError naming `field` and the
/// value ("request.site.no_fly[1].polygon_lonlat[0].latitude_deg = 95: ...").
Site geoSiteFromJson(const Json& j, const std::string& field,
                     const std::optional<GeoOrigin>& fallback_origin = std::nullopt);

/// The site file as one self-contained JSON document in WGS84 (what `plan3d call plan --site`
/// sends): the zones of its OGR source (or of the file itself, a GeoJSON/KML ...) as polygon_lonlat
/// regions, its origin point as `origin`. geoSiteFromJson of it places the zones as
/// loadGeoSite(path) does. Throws InputError as loadGeoSite does.
Json selfContainedSiteJson(const std::string& path);

/// The local prism of a geographic zone: ENU footprint and heights (ground_z_m for heights above
/// the ground). Throws InputError naming zone.field for missing heights, a zone too far from the
/// origin, or a bad polygon (self-intersecting, no area ...).
PolygonPrism localPrism(const GeoZone& zone, const EnuFrame& frame, double ground_z_m);

}  // namespace plan3d
