# Geodesy (GeographicLib: the ENU frame), GIS input (GDAL/OGR, PROJ through OSR) and the mission
# exports. Sits above io (sites, plans) and below pipeline, which loads geographic sites.
plan3d_add_module(geo
  SOURCES enu.cpp crs.cpp geo_site.cpp mission.cpp
  PUBLIC_DEPS plan3d::core plan3d::planning plan3d::io PkgConfig::GEOGRAPHICLIB
  PRIVATE_DEPS GDAL::GDAL)
