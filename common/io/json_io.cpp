#include "io/json_io.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"

namespace plan3d {
namespace {

double numberAt(const Json& j, const std::string& field) {
  if (!j.is_number()) throw InputError(field, j.dump(), "must be a number");
  const double v = j.get<double>();
  requireFinite(v, field);
  return v;
}

const Json& member(const Json& j, const char* name, const std::string& field) {
  if (!j.is_object()) throw InputError(field, j.dump(), "must be a JSON object");
  auto it = j.find(name);
  if (it == j.end()) throw InputError(field + "." + name, "missing", "is required");
  return *it;
}

}  // namespace

Json toJson(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }
Json toJson(const Box3& b) { return {{"min", toJson(b.min_m)}, {"max", toJson(b.max_m)}}; }

Json toJson(const Region& r) {
  if (r.kind == Region::Kind::kBox) return {{"box", toJson(r.box)}};
  Json poly = Json::array();
  for (const Vec2& v : r.prism.footprint_m) poly.push_back({v.x(), v.y()});
  return {{"polygon", poly}, {"z_min", r.prism.z_min_m}, {"z_max", r.prism.z_max_m}};
}

Json toJson(const FlightSpace& s) {
  Json zones = Json::array();
  for (const Region& z : s.no_fly) zones.push_back(toJson(z));
  return {{"bounds", toJson(s.bounds)},
          {"ground_z_m", s.ground_z_m},
          {"min_altitude_m", s.min_altitude_m},
          {"no_fly", zones}};
}

Json toJson(const GeoOrigin& o) {
  return {{"latitude_deg", o.latitude_deg}, {"longitude_deg", o.longitude_deg}, {"height_m", o.height_m}};
}

GeoOrigin geoOriginFromJson(const Json& j, const std::string& field) {
  if (!j.is_object()) throw InputError(field, j.dump(), "must be {\"latitude_deg\", \"longitude_deg\", \"height_m\"}");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "latitude_deg" && it.key() != "longitude_deg" && it.key() != "height_m")
      throw InputError(field + "." + it.key(), "present", "unknown field (known: latitude_deg, longitude_deg, height_m)");
  }
  GeoOrigin o;
  o.latitude_deg = numberAt(member(j, "latitude_deg", field), field + ".latitude_deg");
  o.longitude_deg = numberAt(member(j, "longitude_deg", field), field + ".longitude_deg");
  o.height_m = j.contains("height_m") ? numberAt(j["height_m"], field + ".height_m") : 0.0;
  o.check(field);
  return o;
}

Json toJson(const VoxelCounts& c) {
  return {{"free", c.free}, {"occupied", c.occupied}, {"unknown", c.unknown}, {"total", c.total()}};
}

Json toJson(const ViewPose& p) {
  return {{"position", toJson(p.position_m)},
          {"yaw_deg", radToDeg(p.yaw_rad)},
          {"pitch_deg", radToDeg(p.pitch_rad)}};
}

Vec3 vec3FromJson(const Json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) throw InputError(field, j.dump(), "must be an array [x, y, z]");
  return Vec3(numberAt(j[0], field + "[0]"), numberAt(j[1], field + "[1]"), numberAt(j[2], field + "[2]"));
}

Box3 boxFromJson(const Json& j, const std::string& field) {
  Box3 b(vec3FromJson(member(j, "min", field), field + ".min"),
         vec3FromJson(member(j, "max", field), field + ".max"));
  b.check(field);
  return b;
}

Region regionFromJson(const Json& j, const std::string& field) {
  if (!j.is_object()) throw InputError(field, j.dump(), "must be a JSON object with \"box\" or \"polygon\"");
  if (j.contains("box")) return Region::fromBox(boxFromJson(j["box"], field + ".box"));
  if (j.contains("polygon")) {
    PolygonPrism p;
    const Json& poly = j["polygon"];
    if (!poly.is_array()) throw InputError(field + ".polygon", poly.dump(), "must be an array of [x, y]");
    for (size_t i = 0; i < poly.size(); ++i) {
      const std::string f = field + ".polygon[" + toText(i) + "]";
      if (!poly[i].is_array() || poly[i].size() != 2) throw InputError(f, poly[i].dump(), "must be [x, y]");
      p.footprint_m.emplace_back(numberAt(poly[i][0], f + "[0]"), numberAt(poly[i][1], f + "[1]"));
    }
    p.z_min_m = numberAt(member(j, "z_min", field), field + ".z_min");
    p.z_max_m = numberAt(member(j, "z_max", field), field + ".z_max");
    p.check(field);
    return Region::fromPrism(p);
  }
  throw InputError(field, j.dump(), "needs a \"box\" or a \"polygon\"");
}

ViewPose viewPoseFromJson(const Json& j, const std::string& field) {
  ViewPose p;
  p.position_m = vec3FromJson(member(j, "position", field), field + ".position");
  p.yaw_rad = degToRad(numberAt(member(j, "yaw_deg", field), field + ".yaw_deg"));
  p.pitch_rad = degToRad(numberAt(member(j, "pitch_deg", field), field + ".pitch_deg"));
  p.check(field);
  return p;
}

Site siteFromJson(const Json& j, const std::string& field) {
  if (!j.is_object()) throw InputError(field, j.dump().substr(0, 80), "must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "roi" && it.key() != "no_fly" && it.key() != "flight_space" && it.key() != "origin")
      throw InputError(field + "." + it.key(), "present", "unknown field (known: origin, roi, no_fly, flight_space)");
  }
  Site site;
  if (j.contains("origin")) site.origin = geoOriginFromJson(j["origin"], field + ".origin");
  if (j.contains("roi")) {
    site.has_roi = true;
    site.roi = regionFromJson(j["roi"], field + ".roi");
  }
  if (j.contains("no_fly")) {
    const Json& zones = j["no_fly"];
    if (!zones.is_array()) throw InputError(field + ".no_fly", zones.dump(), "must be an array");
    for (size_t i = 0; i < zones.size(); ++i)
      site.no_fly.push_back(regionFromJson(zones[i], field + ".no_fly[" + toText(i) + "]"));
  }
  if (j.contains("flight_space")) {
    const Json& fs = j["flight_space"];
    const std::string f = field + ".flight_space";
    if (!fs.is_object()) throw InputError(f, fs.dump(), "must be a JSON object");
    if (fs.contains("box")) {
      site.has_flight_bounds = true;
      site.flight_bounds = boxFromJson(fs["box"], f + ".box");
    }
    if (fs.contains("area")) {
      const Region area = regionFromJson(fs["area"], f + ".area");
      if (area.kind != Region::Kind::kPrism)
        throw InputError(f + ".area", fs["area"].dump().substr(0, 80), "must be a polygon with z_min and z_max");
      site.flight_area = area.prism;
    }
    if (fs.contains("ground_z_m")) site.ground_z_m = numberAt(fs["ground_z_m"], f + ".ground_z_m");
    if (fs.contains("min_altitude_m")) {
      site.has_min_altitude = true;
      site.min_altitude_m = numberAt(fs["min_altitude_m"], f + ".min_altitude_m");
      requireNonNegative(site.min_altitude_m, f + ".min_altitude_m");
    }
  }
  return site;
}

Json parseJson(const std::string& text, const std::string& what) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(what, "byte " + toText(e.byte), std::string("is not valid JSON: ") + e.what());
  } catch (const Json::out_of_range& e) {  // a number beyond double's range (found by fuzzing)
    throw InputError(what, "a number", std::string("is out of range: ") + e.what());
  }
}

Site loadSite(const std::string& path) { return siteFromJson(parseJson(readFile(path, "site"), path)); }

void writeJsonFile(const std::string& path, const Json& j) {
  writeFileAtomic(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; }, "json file");
}

}  // namespace plan3d
