#include "geo/crs.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <mutex>

#include "core/error.hpp"

namespace plan3d {

void initGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

CrsToWgs84::CrsToWgs84(const std::string& crs, const std::string& field)
    : source_(std::make_unique<OGRSpatialReference>()) {
  initGdal();
  CPLErrorReset();
  if (crs.empty() || source_->SetFromUserInput(crs.c_str()) != OGRERR_NONE)
    throw InputError(field, crs.empty() ? "empty" : crs,
                     "unknown CRS (give an EPSG code such as EPSG:28992, or WKT)");
  init(field);
}

CrsToWgs84::CrsToWgs84(const OGRSpatialReference& source, const std::string& field)
    : source_(std::make_unique<OGRSpatialReference>(source)) {
  init(field);
}

void CrsToWgs84::init(const std::string& field) {
  // Longitude/easting first, as GIS files store them (else PROJ follows the EPSG axis order and
  // latitude and longitude swap).
  source_->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs84_ = std::make_unique<OGRSpatialReference>();
  wgs84_->importFromEPSG(4979);  // WGS84 geographic 3D: lon, lat, ellipsoidal height
  wgs84_->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  transform_ = OGRCreateCoordinateTransformation(source_.get(), wgs84_.get());
  if (!transform_)
    throw InputError(field, name(), std::string("GDAL/PROJ cannot transform this CRS to WGS84: ") + CPLGetLastErrorMsg());
}

CrsToWgs84::~CrsToWgs84() { OGRCoordinateTransformation::DestroyCT(transform_); }

GeoPoint CrsToWgs84::transform(const Vec3& xyz, const std::string& field) const {
  double x = xyz.x(), y = xyz.y(), z = xyz.z();
  if (!transform_->Transform(1, &x, &y, &z))
    throw InputError(field, toText(xyz.x()) + ", " + toText(xyz.y()), "cannot be transformed to WGS84 from " + name());
  GeoPoint p;
  p.longitude_deg = x;
  p.latitude_deg = y;
  // A 2D source CRS has no vertical datum: the height stays what the file gave.
  p.height_m = source_->GetAxesCount() >= 3 ? z : xyz.z();
  return p;
}

std::string CrsToWgs84::name() const {
  const char* n = source_->GetName();
  return n ? n : "unnamed CRS";
}

}  // namespace plan3d
