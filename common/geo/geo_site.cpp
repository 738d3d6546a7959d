#include "geo/geo_site.hpp"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "core/error.hpp"
#include "core/files.hpp"
#include "geo/crs.hpp"

namespace plan3d {
namespace {


std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// "no-fly", "No fly zone 2", "nofly" -> no_fly; roi; flight_area / flight area / geofence; origin / home.
std::optional<std::string> roleOf(const std::string& text) {
  const std::string t = lower(text);
  auto starts = [&](const char* p) { return t.rfind(p, 0) == 0; };
  if (starts("roi")) return "roi";
  if (starts("no_fly") || starts("no-fly") || starts("no fly") || starts("nofly")) return "no_fly";
  if (starts("flight_area") || starts("flight area") || starts("flight-area")) return "flight_area";
  if (starts("origin")) return "origin";
  return std::nullopt;
}

// A numeric attribute (KML's ExtendedData arrives as text): nullopt if absent or empty.
std::optional<double> numberField(const OGRFeature& f, const char* name, const std::string& field) {
  const int i = f.GetFieldIndex(name);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) return std::nullopt;
  const std::string text = f.GetFieldAsString(i);
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v))
    throw InputError(field + "." + name, text, "must be a number (m)");
  return v;
}

std::string textField(const OGRFeature& f, const char* name) {
  const int i = f.GetFieldIndex(name);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) return "";
  return f.GetFieldAsString(i);
}

std::vector<GeoPoint> ringPoints(const OGRLinearRing& ring, const CrsToWgs84* crs, const std::string& field) {
  std::vector<GeoPoint> pts;
  const int n = ring.getNumPoints();
  for (int k = 0; k < n; ++k) {
    const Vec3 xyz(ring.getX(k), ring.getY(k), ring.getZ(k));
    GeoPoint p;
    if (crs) {
      p = crs->transform(xyz, field + ".polygon[" + toText(k) + "]");
    } else {
      p.longitude_deg = xyz.x();
      p.latitude_deg = xyz.y();
      p.height_m = xyz.z();
    }
    p.check(field + ".polygon[" + toText(k) + "]");
    pts.push_back(p);
  }
  // OGR rings repeat the first point at the end; the planner's polygons do not.
  if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  return pts;
}

}  // namespace

GeoSource readGeoSource(const std::string& path, const std::string& crs_override) {
  initGdal();
  CPLErrorReset();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) {
    const std::string why = CPLGetLastErrorMsg();
    throw InputError(path, std::filesystem::exists(path) ? "unreadable" : "missing",
                     "is not a vector source GDAL/OGR can read" + (why.empty() ? "" : ": " + why));
  }
  const std::string file = std::filesystem::path(path).filename().string();
  std::unique_ptr<CrsToWgs84> override_crs;
  if (!crs_override.empty()) override_crs = std::make_unique<CrsToWgs84>(crs_override, path + ".crs");
  GeoSource source;
  size_t feature_no = 0;
  for (OGRLayer* layer : ds->GetLayers()) {
    std::unique_ptr<CrsToWgs84> layer_crs;
    if (!override_crs && layer->GetSpatialRef())
      layer_crs = std::make_unique<CrsToWgs84>(*layer->GetSpatialRef(), path + " layer " + layer->GetName());
    const CrsToWgs84* to_wgs84 = override_crs ? override_crs.get() : layer_crs.get();
    layer->ResetReading();
    for (auto& feature : *layer) {
      const std::string base = file + " feature " + toText(feature_no++);
      const OGRGeometry* g = feature->GetGeometryRef();
      if (!g) continue;
      std::string name = textField(*feature, "name");
      if (name.empty()) name = textField(*feature, "Name");
      std::string role_text = textField(*feature, "role");
      std::optional<std::string> role = roleOf(role_text.empty() ? name : role_text);
      const OGRwkbGeometryType type = wkbFlatten(g->getGeometryType());
      if (type == wkbPoint) {
        if (role != std::optional<std::string>("origin")) continue;  // other points are annotations
        const OGRPoint& pt = *g->toPoint();
        const Vec3 xyz(pt.getX(), pt.getY(), pt.getZ());
        GeoPoint o = to_wgs84 ? to_wgs84->transform(xyz, base) : GeoPoint{xyz.y(), xyz.x(), xyz.z()};
        if (const auto h = numberField(*feature, "height_m", base)) o.height_m = *h;
        o.check(base + " (origin)");
        if (source.origin) throw InputError(base, "a second origin", "a site has one origin");
        source.origin = o;
        continue;
      }
      std::vector<const OGRPolygon*> polygons;
      if (type == wkbPolygon) {
        polygons.push_back(g->toPolygon());
      } else if (type == wkbMultiPolygon) {
        for (const OGRPolygon* p : *g->toMultiPolygon()) polygons.push_back(p);
      } else {
        continue;  // lines (e.g. an exported path) are not zones
      }
      if (!role_text.empty() && (!role || *role == "origin"))
        throw InputError(base + ".role", role_text, "a polygon's role must be roi, no_fly or flight_area");
      if (!role)
        throw InputError(base + ".role", name.empty() ? "missing" : name,
                         "a polygon needs a role attribute (roi, no_fly or flight_area) or such a name");
      for (size_t part = 0; part < polygons.size(); ++part) {
        GeoZone z;
        z.role = *role == "roi" ? GeoZone::Role::kRoi
                 : *role == "no_fly" ? GeoZone::Role::kNoFly
                                     : GeoZone::Role::kFlightArea;
        z.name = name;
        z.field = base + (polygons.size() > 1 ? "[" + toText(part) + "]" : "") + " (" + *role + ")";
        const OGRPolygon& poly = *polygons[part];
        if (poly.getNumInteriorRings() > 0)
          throw InputError(z.field, toText(poly.getNumInteriorRings()) + " holes",
                           "polygons with holes are not supported: draw each hole as its own zone");
        if (!poly.getExteriorRing()) continue;
        z.ring = ringPoints(*poly.getExteriorRing(), to_wgs84, z.field);
        z.floor_m = numberField(*feature, "floor_m", z.field);
        z.ceiling_m = numberField(*feature, "ceiling_m", z.field);
        const std::string heights = textField(*feature, "heights");
        if (!heights.empty() && heights != "ground" && heights != "origin")
          throw InputError(z.field + ".heights", heights, "must be ground or origin");
        z.above_ground = heights != "origin";
        source.zones.push_back(std::move(z));
      }
    }
  }
  if (source.zones.empty())
    throw InputError(path, "no polygons",
                     "a site source needs polygon features (roi, no_fly, flight_area); found none");
  return source;
}

PolygonPrism localPrism(const GeoZone& zone, const EnuFrame& frame, double ground_z_m) {
  if (!zone.floor_m) throw InputError(zone.field + ".floor_m", "missing", "every zone needs its floor and ceiling (m)");
  if (!zone.ceiling_m) throw InputError(zone.field + ".ceiling_m", "missing", "every zone needs its floor and ceiling (m)");
  PolygonPrism p;
  for (size_t k = 0; k < zone.ring.size(); ++k) {
    GeoPoint g = zone.ring[k];
    g.height_m = frame.origin().height_m;
    const Vec3 local = frame.toLocal(g);
    const double d = local.head<2>().norm();
    if (d > kMaxSiteRadius_m) {
      throw InputError(zone.field + "." + zone.vertices_key + "[" + toText(k) + "]",
                       toText(g.longitude_deg) + ", " + toText(g.latitude_deg),
                       "lies " + toText(std::round(d / 100.0) / 10.0) + " km from the site's origin (at most " +
                           toText(kMaxSiteRadius_m / 1000.0) + " km): check the origin and the zone's CRS");
    }
    p.footprint_m.push_back(local.head<2>());
  }
  const double base = zone.above_ground ? ground_z_m : 0.0;
  p.z_min_m = base + *zone.floor_m;
  p.z_max_m = base + *zone.ceiling_m;
  p.check(zone.field);
  return p;
}

namespace {

// The local JSON form of a region given in longitude/latitude (the site JSON's geographic form).
Json localRegionJson(const Json& j, const std::string& field, const std::optional<EnuFrame>& frame, double ground_z_m) {
  if (!j.is_object() || !j.contains("polygon_lonlat")) return j;
  if (!frame) throw InputError(field + ".polygon_lonlat", "present", "a geographic polygon needs the site's origin");
  GeoZone z;
  z.field = field;
  z.vertices_key = "polygon_lonlat";
  const Json& poly = j["polygon_lonlat"];
  if (!poly.is_array()) throw InputError(field + ".polygon_lonlat", poly.dump(), "must be an array of [lon, lat]");
  for (size_t i = 0; i < poly.size(); ++i) {
    const std::string f = field + ".polygon_lonlat[" + toText(i) + "]";
    if (!poly[i].is_array() || poly[i].size() < 2 || !poly[i][0].is_number() || !poly[i][1].is_number())
      throw InputError(f, poly[i].dump(), "must be [longitude_deg, latitude_deg]");
    GeoPoint p{poly[i][1].get<double>(), poly[i][0].get<double>(), 0.0};
    p.check(f);
    z.ring.push_back(p);
  }
  if (z.ring.size() > 1 && z.ring.front() == z.ring.back()) z.ring.pop_back();
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "polygon_lonlat" && it.key() != "floor_m" && it.key() != "ceiling_m" && it.key() != "heights")
      throw InputError(field + "." + it.key(), "present",
                       "unknown field (known: polygon_lonlat, floor_m, ceiling_m, heights)");
  }
  if (j.contains("floor_m")) {
    if (!j["floor_m"].is_number()) throw InputError(field + ".floor_m", j["floor_m"].dump(), "must be a number (m)");
    z.floor_m = j["floor_m"].get<double>();
  }
  if (j.contains("ceiling_m")) {
    if (!j["ceiling_m"].is_number()) throw InputError(field + ".ceiling_m", j["ceiling_m"].dump(), "must be a number (m)");
    z.ceiling_m = j["ceiling_m"].get<double>();
  }
  std::string heights = "ground";
  if (const auto it = j.find("heights"); it != j.end()) {
    if (!it->is_string()) throw InputError(field + ".heights", it->dump(), "must be ground or origin");
    heights = it->get_ref<const std::string&>();
  }
  if (heights != "ground" && heights != "origin") throw InputError(field + ".heights", heights, "must be ground or origin");
  z.above_ground = heights == "ground";
  return toJson(Region::fromPrism(localPrism(z, *frame, ground_z_m)));
}

}  // namespace

namespace {

// The site JSON's geographic parts placed in the ENU frame at its origin (else the source's
// origin point, else fallback_origin): its own lon/lat regions and the zones of an OGR source.
Site placeGeoParts(Json j, const std::string& field, const std::optional<GeoSource>& source,
                   const std::optional<GeoOrigin>& fallback_origin) {
  if (source && source->origin && !j.contains("origin")) j["origin"] = toJson(*source->origin);
  std::optional<EnuFrame> frame;
  if (j.contains("origin")) {
    frame.emplace(geoOriginFromJson(j["origin"], field + ".origin"));
  } else if (fallback_origin) {
    frame.emplace(*fallback_origin);
  }
  if (source && !frame)
    throw InputError(field + ".origin", "missing",
                     "geographic zones need the site's origin: give \"origin\" in the site JSON or a Point "
                     "feature with role origin");
  double ground_z_m = 0;  // the origin is on the ground unless the site says where the ground is
  if (j.contains("flight_space") && j["flight_space"].is_object() && j["flight_space"].contains("ground_z_m") &&
      j["flight_space"]["ground_z_m"].is_number())
    ground_z_m = j["flight_space"]["ground_z_m"].get<double>();
  // The JSON's own geographic regions.
  if (j.contains("roi")) j["roi"] = localRegionJson(j["roi"], field + ".roi", frame, ground_z_m);
  if (j.contains("no_fly") && j["no_fly"].is_array()) {
    for (size_t i = 0; i < j["no_fly"].size(); ++i)
      j["no_fly"][i] = localRegionJson(j["no_fly"][i], field + ".no_fly[" + toText(i) + "]", frame, ground_z_m);
  }
  if (j.contains("flight_space") && j["flight_space"].is_object() && j["flight_space"].contains("area"))
    j["flight_space"]["area"] = localRegionJson(j["flight_space"]["area"], field + ".flight_space.area", frame, ground_z_m);
  // The zones of the OGR source.
  if (source) {
    for (const GeoZone& z : source->zones) {
      const Json local = toJson(Region::fromPrism(localPrism(z, *frame, ground_z_m)));
      switch (z.role) {
        case GeoZone::Role::kRoi:
          if (j.contains("roi")) throw InputError(z.field, "a second ROI", "a site has one ROI");
          j["roi"] = local;
          break;
        case GeoZone::Role::kNoFly:
          if (!j.contains("no_fly")) j["no_fly"] = Json::array();
          j["no_fly"].push_back(local);
          break;
        case GeoZone::Role::kFlightArea:
          if (!j.contains("flight_space")) j["flight_space"] = Json::object();
          if (j["flight_space"].contains("area")) throw InputError(z.field, "a second flight area", "a site has one flight area");
          j["flight_space"]["area"] = local;
          break;
      }
    }
  }
  Site site = siteFromJson(j, field);
  if (!site.origin && frame) site.origin = frame->origin();
  return site;
}

// A site file's JSON and the OGR source it names (or is).
struct SiteFileParts {
  Json json = Json::object();
  std::optional<GeoSource> source;
};

SiteFileParts readSiteFile(const std::string& path) {
  SiteFileParts parts;
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  Json& j = parts.json;
  if (ext == ".json") {
    j = parseJson(readFile(path, "site"), path);
    if (!j.is_object()) throw InputError(path, j.dump().substr(0, 80), "a site file is a JSON object");
    if (j.contains("zones")) {
      const Json& zones = j["zones"];
      if (!zones.is_object() || !zones.contains("file") || !zones["file"].is_string())
        throw InputError(path + ".zones", zones.dump(), "must be {\"file\": PATH, \"crs\": optional CRS}");
      std::filesystem::path file = zones["file"].get<std::string>();
      if (file.is_relative()) file = std::filesystem::path(path).parent_path() / file;
      const std::string crs = zones.contains("crs") && zones["crs"].is_string() ? zones["crs"].get<std::string>() : "";
      if (zones.contains("crs") && !zones["crs"].is_string())
        throw InputError(path + ".zones.crs", zones["crs"].dump(), "must be a CRS name such as EPSG:28992");
      parts.source = readGeoSource(file.string(), crs);
      j.erase("zones");
    }
  } else {
    parts.source = readGeoSource(path);
  }
  return parts;
}

// A zone of an OGR source in the site JSON's geographic form.
Json lonLatRegionJson(const GeoZone& z) {
  Json ring = Json::array();
  for (const GeoPoint& p : z.ring) ring.push_back({p.longitude_deg, p.latitude_deg});
  Json r = {{"polygon_lonlat", ring}, {"heights", z.above_ground ? "ground" : "origin"}};
  if (z.floor_m) r["floor_m"] = *z.floor_m;
  if (z.ceiling_m) r["ceiling_m"] = *z.ceiling_m;
  return r;
}

}  // namespace

Site loadGeoSite(const std::string& path) {
  const SiteFileParts parts = readSiteFile(path);
  return placeGeoParts(parts.json, path, parts.source, std::nullopt);
}

Site geoSiteFromJson(const Json& j, const std::string& field, const std::optional<GeoOrigin>& fallback_origin) {
  if (!j.is_object()) throw InputError(field, j.dump().substr(0, 80), "a site is a JSON object");
  if (j.contains("zones"))
    throw InputError(field + ".zones", j["zones"].dump().substr(0, 80),
                     "a zones file is read only from a site file: give its polygons as polygon_lonlat regions "
                     "(plan3d call plan --site FILE does)");
  return placeGeoParts(j, field, std::nullopt, fallback_origin);
}

Json selfContainedSiteJson(const std::string& path) {
  (void)loadGeoSite(path);  // every error named by the file and its feature, before anything is made of it
  SiteFileParts parts = readSiteFile(path);
  Json& j = parts.json;
  if (!parts.source) return j;
  if (parts.source->origin && !j.contains("origin")) j["origin"] = toJson(*parts.source->origin);
  for (const GeoZone& z : parts.source->zones) {
    switch (z.role) {
      case GeoZone::Role::kRoi:
        j["roi"] = lonLatRegionJson(z);
        break;
      case GeoZone::Role::kNoFly:
        if (!j.contains("no_fly")) j["no_fly"] = Json::array();
        j["no_fly"].push_back(lonLatRegionJson(z));
        break;
      case GeoZone::Role::kFlightArea:
        if (!j.contains("flight_space")) j["flight_space"] = Json::object();
        j["flight_space"]["area"] = lonLatRegionJson(z);
        break;
    }
  }
  return j;
}

}  // namespace plan3d
