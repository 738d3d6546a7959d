#include "geo/mission.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/files.hpp"

namespace plan3d {

const char* toString(MissionWaypoint::Action a) {
  switch (a) {
    case MissionWaypoint::Action::kTakeoff: return "takeoff";
    case MissionWaypoint::Action::kPass: return "pass";
    case MissionWaypoint::Action::kCapture: return "capture";
    case MissionWaypoint::Action::kMatch: return "match";
    case MissionWaypoint::Action::kLand: return "land";
  }
  return "?";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Segments and viewpoints are written by the same code; anything beyond this is a broken file.
constexpr double kJoinTolerance_m = 1e-6;

std::vector<Vec2> footprintOf(const Region& r) {
  if (r.kind == Region::Kind::kPrism) return r.prism.footprint_m;
  const Box3& b = r.box;
  return {b.min_m.head<2>(), Vec2(b.max_m.x(), b.min_m.y()), b.max_m.head<2>(), Vec2(b.min_m.x(), b.max_m.y())};
}

// True if the path passes over (or through) the zone's footprint at any height: a 2D geofence
// exclusion there would stop the drone although the plan keeps clear of the zone's prism.
bool pathOverFootprint(const std::vector<MissionWaypoint>& wps, const Region& zone) {
  constexpr double kStep_m = 0.25;
  const Vec3 tall(0.01, 0.01, 1e7);
  for (size_t i = 0; i + 1 < wps.size(); ++i) {
    const Vec3 a = wps[i].local_m, b = wps[i + 1].local_m;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / kStep_m)));
    for (int k = 0; k <= n; ++k) {
      const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
      if (zone.intersects(Box3(p - tall, p + tall))) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<MissionWaypoint> flownPath(const Plan& plan, const EnuFrame& frame, double view_time_s) {
  const auto& vps = plan.viewpoints;
  if (vps.empty()) throw InputError("plan.viewpoints", "empty", "a mission needs at least one viewpoint");
  if (plan.segments.size() + 1 != vps.size())
    throw InputError("plan.segments", toText(plan.segments.size()) + " segments",
                     "must join the " + toText(vps.size()) + " viewpoints (one fewer segment than viewpoints)");
  for (size_t i = 0; i < plan.segments.size(); ++i) {
    const auto& s = plan.segments[i];
    const std::string f = "plan.segments[" + toText(i) + "]";
    if (s.size() < 2) throw InputError(f, toText(s.size()) + " points", "a segment has at least its two ends");
    if ((s.front() - vps[i].pose.position_m).norm() > kJoinTolerance_m ||
        (s.back() - vps[i + 1].pose.position_m).norm() > kJoinTolerance_m)
      throw InputError(f, "ends", "must start at viewpoint " + toText(i) + " and end at viewpoint " + toText(i + 1));
  }
  auto waypoint = [&](MissionWaypoint::Action action, const Vec3& p, int viewpoint) {
    MissionWaypoint w;
    w.action = action;
    w.local_m = p;
    w.geo = frame.toGeo(p);
    w.viewpoint = viewpoint;
    w.gimbal_pitch_deg = kNaN;
    return w;
  };

  // The path: every viewpoint, and between them every inner vertex of its checked segment.
  std::vector<MissionWaypoint> path;
  for (size_t i = 0; i < vps.size(); ++i) {
    const PlanViewpoint& v = vps[i];
    MissionWaypoint::Action a = v.type == PlanViewpoint::Type::kCapture    ? MissionWaypoint::Action::kCapture
                                : v.type == PlanViewpoint::Type::kMatching ? MissionWaypoint::Action::kMatch
                                                                           : MissionWaypoint::Action::kPass;
    MissionWaypoint w = waypoint(a, v.pose.position_m, static_cast<int>(i));
    if (a != MissionWaypoint::Action::kPass) {
      w.heading_deg = compassHeadingDeg(v.pose.yaw_rad);
      w.gimbal_pitch_deg = radToDeg(v.pose.pitch_rad);  // ViewPose's pitch is MAVLink's: negative down
      w.hold_s = view_time_s;
    }
    path.push_back(w);
    if (i < plan.segments.size()) {
      const auto& s = plan.segments[i];
      for (size_t k = 1; k + 1 < s.size(); ++k) path.push_back(waypoint(MissionWaypoint::Action::kPass, s[k], -1));
    }
  }
  // Pass-through vertices face where they go next (the last one, where it came from).
  double heading = path.front().heading_deg;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i].action != MissionWaypoint::Action::kPass) continue;
    const size_t j = i + 1 < path.size() ? i + 1 : i;
    const size_t k = i + 1 < path.size() ? i : (i > 0 ? i - 1 : i);
    const Vec3 d = path[j].local_m - path[k].local_m;
    if (d.head<2>().norm() > 1e-6) heading = compassHeadingDeg(std::atan2(d.y(), d.x()));
    path[i].heading_deg = heading;
  }
  return path;
}

Mission buildMission(const Plan& plan, const MissionSite& site, const GeoOrigin& origin,
                     const TrajectoryParams& trajectory) {
  const Region& roi = site.roi;
  const FlightSpace& space = site.space;
  const EnuFrame frame(origin);
  trajectory.check();
  std::vector<MissionWaypoint> path = flownPath(plan, frame, trajectory.view_time_s);
  const auto& vps = plan.viewpoints;

  Mission m;
  m.origin = origin;
  m.cruise_speed_m_s = trajectory.cruise_speed_m_s;
  m.hover_speed_m_s = trajectory.slow_speed_m_s;
  const double ground = space.ground_z_m;
  const Vec3 home_local(vps.front().pose.position_m.x(), vps.front().pose.position_m.y(), ground);
  m.home = frame.toGeo(home_local);
  // The height difference to home, as GPS/the autopilot measure it (ENU z drifts from it by
  // d^2 / 2R away from the origin: 3 mm at 200 m).
  auto aboveHome = [&](MissionWaypoint& w) { w.altitude_above_home_m = w.geo.height_m - m.home.height_m; };
  for (MissionWaypoint& w : path) aboveHome(w);
  auto waypoint = [&](MissionWaypoint::Action action, const Vec3& p, int viewpoint) {
    MissionWaypoint w;
    w.action = action;
    w.local_m = p;
    w.geo = frame.toGeo(p);
    aboveHome(w);
    w.viewpoint = viewpoint;
    w.gimbal_pitch_deg = kNaN;
    return w;
  };

  MissionWaypoint takeoff = path.front();
  takeoff.action = MissionWaypoint::Action::kTakeoff;
  takeoff.viewpoint = -1;
  takeoff.hold_s = 0;
  takeoff.gimbal_pitch_deg = kNaN;
  m.waypoints.push_back(takeoff);
  m.waypoints.insert(m.waypoints.end(), path.begin(), path.end());
  const Vec3 last = path.back().local_m;
  const bool closed = (last - home_local).head<2>().norm() < 0.5;
  MissionWaypoint land = waypoint(MissionWaypoint::Action::kLand, Vec3(last.x(), last.y(), ground), -1);
  land.heading_deg = path.back().heading_deg;
  if (!closed) {
    land = waypoint(MissionWaypoint::Action::kLand, home_local, -1);
    m.warnings.push_back("the plan does not end above its start: the mission ends with return-to-launch, whose "
                         "path back is the autopilot's, not checked");
  }
  m.waypoints.push_back(land);

  // The MAVLink items (the home position is the plan file's own field, or the WPL's item 0).
  auto item = [](uint16_t command, uint8_t frame_id, std::array<double, 7> params) {
    MissionItem it;
    it.command = command;
    it.frame = frame_id;
    it.params = params;
    return it;
  };
  const MissionWaypoint& first = path.front();
  m.items.push_back(item(mav::kNavTakeoff, mav::kFrameGlobalRelativeAlt,
                         {0, 0, 0, kNaN, m.home.latitude_deg, m.home.longitude_deg, first.altitude_above_home_m}));
  m.items.push_back(item(mav::kDoChangeSpeed, mav::kFrameMission, {1, trajectory.cruise_speed_m_s, -1, 0, 0, 0, 0}));
  int image = 0;
  for (const MissionWaypoint& w : path) {
    const bool shoots = w.action == MissionWaypoint::Action::kCapture || w.action == MissionWaypoint::Action::kMatch;
    if (shoots)  // the gimbal turns on the way in, so the hold is all settling
      m.items.push_back(item(mav::kDoMountControl, mav::kFrameMission,
                             {w.gimbal_pitch_deg, 0, 0, 0, 0, 0, mav::kMountModeMavlinkTargeting}));
    m.items.push_back(item(mav::kNavWaypoint, mav::kFrameGlobalRelativeAlt,
                           {w.hold_s, 0, 0, w.heading_deg, w.geo.latitude_deg, w.geo.longitude_deg,
                            w.altitude_above_home_m}));
    if (shoots) m.items.push_back(item(mav::kImageStartCapture, mav::kFrameMission, {0, 0, 1, double(++image), 0, 0, 0}));
  }
  if (closed) {
    m.items.push_back(item(mav::kNavLand, mav::kFrameGlobalRelativeAlt,
                           {0, 0, 0, kNaN, land.geo.latitude_deg, land.geo.longitude_deg, 0}));
  } else {
    m.items.push_back(item(mav::kNavReturnToLaunch, mav::kFrameMission, {0, 0, 0, 0, 0, 0, 0}));
  }

  // Zones: heights above home; the flight area is the geofence's inclusion polygon.
  auto zone = [&](const char* role, const std::vector<Vec2>& fp, double z_min, double z_max) {
    MissionZone z;
    z.role = role;
    for (const Vec2& v : fp) z.footprint.push_back(frame.toGeo(Vec3(v.x(), v.y(), ground)));
    z.floor_above_home_m = z_min - ground;
    z.ceiling_above_home_m = z_max - ground;
    return z;
  };
  const Box3 rb = roi.bounds();
  m.zones.push_back(zone("roi", footprintOf(roi), rb.min_m.z(), rb.max_m.z()));
  m.zones.back().in_geofence = false;
  const Box3& fb = space.bounds;
  m.zones.push_back(zone("flight_area", site.flight_area_m.empty() ? footprintOf(Region::fromBox(fb)) : site.flight_area_m,
                         fb.min_m.z(), fb.max_m.z()));
  for (size_t i = 0; i < space.no_fly.size(); ++i) {
    const Region& r = space.no_fly[i];
    const Box3 b = r.bounds();
    MissionZone z = zone("no_fly", footprintOf(r), b.min_m.z(), b.max_m.z());
    if (pathOverFootprint(m.waypoints, r)) {
      z.in_geofence = false;
      m.warnings.push_back("no-fly zone " + toText(i) + ": the path passes over it (above its ceiling, " +
                           toText(z.ceiling_above_home_m) +
                           " m above home); a 2D geofence exclusion would stop the flight, so it is left out of the fence");
    }
    m.zones.push_back(z);
  }
  return m;
}

ExportFormat exportFormatFromName(const std::string& name) {
  if (name == "qgc") return ExportFormat::kQgc;
  if (name == "wpl") return ExportFormat::kWpl;
  if (name == "kml") return ExportFormat::kKml;
  if (name == "geojson") return ExportFormat::kGeoJson;
  if (name == "csv") return ExportFormat::kCsv;
  throw InputError("format", name, "must be qgc, wpl, kml, geojson or csv");
}

namespace {

using Json = nlohmann::json;

std::string qgcPlan(const Mission& m) {
  Json items = Json::array();
  int id = 1;
  for (const MissionItem& it : m.items) {
    Json params = Json::array();
    for (double p : it.params) params.push_back(std::isnan(p) ? Json(nullptr) : Json(p));
    items.push_back({{"type", "SimpleItem"},
                     {"command", it.command},
                     {"frame", it.frame},
                     {"params", params},
                     {"autoContinue", it.auto_continue},
                     {"doJumpId", id++}});
  }
  Json polygons = Json::array();
  for (const MissionZone& z : m.zones) {
    if (!z.in_geofence) continue;
    Json poly = Json::array();
    for (const GeoPoint& p : z.footprint) poly.push_back({p.latitude_deg, p.longitude_deg});
    polygons.push_back({{"inclusion", z.role == "flight_area"}, {"polygon", poly}, {"version", 1}});
  }
  Json j = {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "plan3d"},
      {"mission",
       {{"version", 2},
        {"firmwareType", 0},  // MAV_AUTOPILOT_GENERIC: only common.xml commands are used
        {"vehicleType", 2},   // MAV_TYPE_QUADROTOR
        {"cruiseSpeed", m.cruise_speed_m_s},
        {"hoverSpeed", m.hover_speed_m_s},
        {"globalPlanAltitudeMode", 1},  // relative to home
        // QGC reads this altitude as above mean sea level; plan3d has only ellipsoidal heights
        // (no geoid grids): the items' altitudes are relative to home and do not depend on it.
        {"plannedHomePosition", {m.home.latitude_deg, m.home.longitude_deg, m.home.height_m}},
        {"items", items}}},
      {"geoFence", {{"version", 2}, {"circles", Json::array()}, {"polygons", polygons}}},
      {"rallyPoints", {{"version", 2}, {"points", Json::array()}}}};
  return j.dump(2) + "\n";
}

std::string num(double v, int precision = 12) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
  return buf;
}

std::string qgcWpl(const Mission& m) {
  std::ostringstream out;
  out << "QGC WPL 110\n";
  // Item 0 is the home position, absolute (ellipsoidal) height.
  out << "0\t1\t" << int(mav::kFrameGlobal) << "\t" << mav::kNavWaypoint << "\t0\t0\t0\t0\t"
      << num(m.home.latitude_deg, 15) << "\t" << num(m.home.longitude_deg, 15) << "\t" << num(m.home.height_m) << "\t1\n";
  for (size_t i = 0; i < m.items.size(); ++i) {
    const MissionItem& it = m.items[i];
    out << (i + 1) << "\t0\t" << int(it.frame) << "\t" << it.command;
    for (int k = 0; k < 7; ++k) out << "\t" << num(it.params[k], k == 4 || k == 5 ? 15 : 12);
    out << "\t" << (it.auto_continue ? 1 : 0) << "\n";
  }
  return out.str();
}

std::string xmlEscape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

std::string kmlCoord(const GeoPoint& p, double alt) {
  return num(p.longitude_deg, 15) + "," + num(p.latitude_deg, 15) + "," + num(alt, 10);
}

std::string kml(const Mission& m) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n"
    << "<name>plan3d mission</name>\n"
    << "<description>Altitudes relative to the ground at home (relativeToGround); headings compass "
       "degrees; tilt 0 = looking straight down.</description>\n"
    << "<Style id=\"path\"><LineStyle><color>ff00ffff</color><width>3</width></LineStyle></Style>\n"
    << "<Style id=\"roi\"><LineStyle><color>ff00ff00</color></LineStyle><PolyStyle><color>4000ff00</color></PolyStyle></Style>\n"
    << "<Style id=\"no_fly\"><LineStyle><color>ff0000ff</color></LineStyle><PolyStyle><color>600000ff</color></PolyStyle></Style>\n"
    << "<Style id=\"flight_area\"><LineStyle><color>ffff8000</color><width>2</width></LineStyle><PolyStyle><fill>0</fill></PolyStyle></Style>\n";
  // The origin, so that the file reads back as a site (role origin, ellipsoidal height).
  o << "<Placemark><name>origin</name><ExtendedData><Data name=\"role\"><value>origin</value></Data>"
    << "<Data name=\"height_m\"><value>" << num(m.origin.height_m) << "</value></Data></ExtendedData>"
    << "<Point><coordinates>" << num(m.origin.longitude_deg, 15) << "," << num(m.origin.latitude_deg, 15)
    << "</coordinates></Point></Placemark>\n";
  o << "<Placemark><name>path</name><styleUrl>#path</styleUrl><LineString><tessellate>0</tessellate>"
    << "<altitudeMode>relativeToGround</altitudeMode><coordinates>\n";
  for (const MissionWaypoint& w : m.waypoints) {
    const double alt = w.action == MissionWaypoint::Action::kTakeoff ? 0.0 : w.altitude_above_home_m;
    const GeoPoint& g = w.action == MissionWaypoint::Action::kTakeoff ? m.home : w.geo;
    o << kmlCoord(g, alt) << "\n";
    if (w.action == MissionWaypoint::Action::kTakeoff) o << kmlCoord(w.geo, w.altitude_above_home_m) << "\n";
  }
  o << "</coordinates></LineString></Placemark>\n";
  int n = 0;
  for (const MissionWaypoint& w : m.waypoints) {
    if (w.action != MissionWaypoint::Action::kCapture && w.action != MissionWaypoint::Action::kMatch) continue;
    const std::string type = w.action == MissionWaypoint::Action::kCapture ? "capture" : "matching";
    o << "<Placemark><name>" << type << " " << ++n << "</name>"
      << "<Camera><longitude>" << num(w.geo.longitude_deg, 15) << "</longitude><latitude>"
      << num(w.geo.latitude_deg, 15) << "</latitude><altitude>" << num(w.altitude_above_home_m, 10)
      << "</altitude><heading>" << num(w.heading_deg, 10) << "</heading><tilt>" << num(90.0 + w.gimbal_pitch_deg, 10)
      << "</tilt><roll>0</roll><altitudeMode>relativeToGround</altitudeMode></Camera>"
      << "<Style><IconStyle><heading>" << num(w.heading_deg, 10) << "</heading></IconStyle></Style>"
      << "<ExtendedData><Data name=\"type\"><value>" << type << "</value></Data>"
      << "<Data name=\"heading_deg\"><value>" << num(w.heading_deg) << "</value></Data>"
      << "<Data name=\"gimbal_pitch_deg\"><value>" << num(w.gimbal_pitch_deg) << "</value></Data>"
      << "<Data name=\"altitude_above_home_m\"><value>" << num(w.altitude_above_home_m) << "</value></Data>"
      << "<Data name=\"viewpoint\"><value>" << w.viewpoint << "</value></Data></ExtendedData>"
      << "<Point><altitudeMode>relativeToGround</altitudeMode><coordinates>"
      << kmlCoord(w.geo, w.altitude_above_home_m) << "</coordinates></Point></Placemark>\n";
  }
  for (const MissionZone& z : m.zones) {
    o << "<Placemark><name>" << xmlEscape(z.role) << "</name><styleUrl>#" << z.role << "</styleUrl>"
      << "<ExtendedData><Data name=\"role\"><value>" << z.role << "</value></Data>"
      << "<Data name=\"floor_m\"><value>" << num(z.floor_above_home_m) << "</value></Data>"
      << "<Data name=\"ceiling_m\"><value>" << num(z.ceiling_above_home_m) << "</value></Data>"
      << "<Data name=\"heights\"><value>ground</value></Data></ExtendedData>"
      << "<Polygon><extrude>" << (z.role == "flight_area" ? 0 : 1) << "</extrude>"
      << "<altitudeMode>relativeToGround</altitudeMode><outerBoundaryIs><LinearRing><coordinates>\n";
    for (size_t i = 0; i <= z.footprint.size(); ++i)
      o << kmlCoord(z.footprint[i % z.footprint.size()], z.ceiling_above_home_m) << "\n";
    o << "</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n";
  }
  o << "</Document>\n</kml>\n";
  return o.str();
}

std::string geojson(const Mission& m) {
  Json features = Json::array();
  auto pos = [](const GeoPoint& g) { return Json::array({g.longitude_deg, g.latitude_deg, g.height_m}); };
  features.push_back({{"type", "Feature"},
                      {"properties", {{"role", "origin"}, {"height_m", m.origin.height_m}}},
                      {"geometry", {{"type", "Point"}, {"coordinates", pos(m.origin)}}}});
  Json line = Json::array();
  line.push_back(pos(m.home));
  for (const MissionWaypoint& w : m.waypoints) {
    if (w.action == MissionWaypoint::Action::kTakeoff) continue;  // the climb: home, then the path's start
    line.push_back(pos(w.geo));
  }
  features.push_back({{"type", "Feature"},
                      {"properties", {{"role", "path"}, {"heights", "ellipsoidal (WGS84)"}}},
                      {"geometry", {{"type", "LineString"}, {"coordinates", line}}}});
  for (const MissionWaypoint& w : m.waypoints) {
    if (w.action != MissionWaypoint::Action::kCapture && w.action != MissionWaypoint::Action::kMatch) continue;
    features.push_back({{"type", "Feature"},
                        {"properties",
                         {{"role", "view"},
                          {"type", w.action == MissionWaypoint::Action::kCapture ? "capture" : "matching"},
                          {"heading_deg", w.heading_deg},
                          {"yaw_deg", w.heading_deg},
                          {"gimbal_pitch_deg", w.gimbal_pitch_deg},
                          {"pitch_deg", w.gimbal_pitch_deg},
                          {"altitude_above_home_m", w.altitude_above_home_m},
                          {"viewpoint", w.viewpoint}}},
                        {"geometry", {{"type", "Point"}, {"coordinates", pos(w.geo)}}}});
  }
  for (const MissionZone& z : m.zones) {
    Json ring = Json::array();
    for (size_t i = 0; i <= z.footprint.size(); ++i) {
      const GeoPoint& g = z.footprint[i % z.footprint.size()];
      ring.push_back({g.longitude_deg, g.latitude_deg});
    }
    features.push_back({{"type", "Feature"},
                        {"properties",
                         {{"role", z.role},
                          {"floor_m", z.floor_above_home_m},
                          {"ceiling_m", z.ceiling_above_home_m},
                          {"heights", "ground"},
                          {"in_geofence", z.in_geofence}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", Json::array({ring})}}}});
  }
  return Json({{"type", "FeatureCollection"}, {"features", features}}).dump(1) + "\n";
}

std::string csv(const Mission& m) {
  std::ostringstream o;
  o << "latitude_deg,longitude_deg,altitude_above_home_m,heading_deg,gimbal_pitch_deg,action\n";
  for (const MissionWaypoint& w : m.waypoints) {
    const GeoPoint& g = w.action == MissionWaypoint::Action::kTakeoff ? m.home : w.geo;
    const double alt = w.action == MissionWaypoint::Action::kTakeoff ? 0.0 : w.altitude_above_home_m;
    o << num(g.latitude_deg, 15) << "," << num(g.longitude_deg, 15) << "," << num(alt) << ","
      << num(w.heading_deg) << "," << (std::isnan(w.gimbal_pitch_deg) ? "" : num(w.gimbal_pitch_deg)) << ","
      << toString(w.action) << "\n";
  }
  return o.str();
}

}  // namespace

std::string missionText(const Mission& m, ExportFormat format) {
  switch (format) {
    case ExportFormat::kQgc: return qgcPlan(m);
    case ExportFormat::kWpl: return qgcWpl(m);
    case ExportFormat::kKml: return kml(m);
    case ExportFormat::kGeoJson: return geojson(m);
    case ExportFormat::kCsv: return csv(m);
  }
  return "";
}

void writeMission(const Mission& m, ExportFormat format, const std::string& path) {
  const std::string text = missionText(m, format);
  writeFileAtomic(path, [&](std::ostream& out) { out << text; }, "out");
}

}  // namespace plan3d
