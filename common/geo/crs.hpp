#pragma once
/// Coordinate reference systems through GDAL's OSR (PROJ): a source CRS (an EPSG code, WKT,
/// PROJ string, anything OGRSpatialReference::SetFromUserInput takes) to WGS84 longitude,
/// latitude and ellipsoidal height.

#include <memory>
#include <string>

#include "core/geodetic.hpp"
#include "core/geometry.hpp"

class OGRSpatialReference;
class OGRCoordinateTransformation;

namespace plan3d {

/// Registers GDAL's drivers once and keeps its own error printing quiet: plan3d's errors carry
/// GDAL's message (CPLGetLastErrorMsg) with the field that caused it. Thread-safe.
void initGdal();

/// NOT thread-safe (PROJ transformation objects keep state); one per thread.
class CrsToWgs84 {
 public:
  /// @param crs    "EPSG:28992", WKT, ... Throws InputError(field, crs) when GDAL does not know it.
  /// @param field  the input that named the CRS, for the error (e.g. "scene_crs")
  CrsToWgs84(const std::string& crs, const std::string& field);
  /// Takes ownership of a copy of `source` (a layer's CRS).
  CrsToWgs84(const OGRSpatialReference& source, const std::string& field);
  ~CrsToWgs84();
  CrsToWgs84(const CrsToWgs84&) = delete;
  CrsToWgs84& operator=(const CrsToWgs84&) = delete;

  /// The WGS84 point of source coordinates (x, y in the CRS's own units and axis order as GIS
  /// software writes them, i.e. easting/longitude first; z kept as a height in the same vertical
  /// datum when the CRS is 2D). Throws InputError(field) when PROJ cannot transform it.
  GeoPoint transform(const Vec3& xyz, const std::string& field) const;
  /// The CRS's name (e.g. "Amersfoort / RD New").
  std::string name() const;

 private:
  void init(const std::string& field);
  std::unique_ptr<OGRSpatialReference> source_;
  std::unique_ptr<OGRSpatialReference> wgs84_;
  OGRCoordinateTransformation* transform_ = nullptr;
};

}  // namespace plan3d
