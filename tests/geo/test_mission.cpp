// Exports of a real plan (builtin:house, planned by the pipeline) read back by independent
// readers: OGR (GDAL) for KML and GeoJSON, the documented QGC .plan and WPL formats.
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/camera.hpp"
#include "core/files.hpp"
#include "geo/geo_site.hpp"
#include "geo/mission.hpp"
#include "geo_files.hpp"
#include "house_fixture.hpp"
#include "pipeline/plan_job.hpp"

using namespace plan3d;
using plan3d::test::writeTemp;
using Json = nlohmann::json;

namespace {

const GeoOrigin kOrigin{52.0, 4.37, 43.0};

struct Planned {
  Plan plan;
  Job job;
};

const Planned& housePlan() {
  static const Planned p = [] {
    const test::House& h = test::house(400);
    PlanJobOptions o;
    o.budget = {Budget::Kind::kDistance, 150};
    // Home beside a graph view (known free, as a pilot would pick a spot the scan saw).
    o.home_m = h.graph().views[3].position_m + Vec3(0.05, 0.05, 0.0);
    const PlanJobResult r = planJob(h.prep, o);
    REQUIRE(r.check_errors.empty());
    return Planned{r.plan, h.job()};
  }();
  return p;
}

Mission houseMission() {
  const Planned& p = housePlan();
  return buildMission(p.plan, p.job.missionSite(), kOrigin, TrajectoryParams{});
}

// The checked path: every vertex of every segment, the shared ends once.
std::vector<Vec3> checkedPath(const Plan& plan) {
  std::vector<Vec3> path{plan.segments.front().front()};
  for (const auto& s : plan.segments) path.insert(path.end(), s.begin() + 1, s.end());
  return path;
}

// The compass heading of a view, computed here from its optical axis (east, north components).
double headingOfAxis(const ViewPose& v) {
  const Vec3 f = v.forward();
  double h = radToDeg(std::atan2(f.x(), f.y()));
  return h < 0 ? h + 360 : h;
}

GDALDatasetUniquePtr openOgr(const std::string& path) {
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  REQUIRE(ds);
  return ds;
}

}  // namespace

TEST_CASE("mission: QGC .plan follows the checked segments, with the documented items", "[geo][export]") {
  const Planned& p = housePlan();
  const Mission m = houseMission();
  const Json j = Json::parse(missionText(m, ExportFormat::kQgc));
  CHECK(j.at("fileType") == "Plan");
  CHECK(j.at("version") == 1);
  const Json& mission = j.at("mission");
  CHECK(mission.at("cruiseSpeed").get<double>() == TrajectoryParams{}.cruise_speed_m_s);
  CHECK(mission.at("hoverSpeed").get<double>() == TrajectoryParams{}.slow_speed_m_s);
  const Json& home = mission.at("plannedHomePosition");
  REQUIRE(home.size() == 3);
  const EnuFrame frame(kOrigin);
  const Vec3 home_local = frame.toLocal(GeoPoint{home[0], home[1], home[2]});
  CHECK(home_local.z() == Approx(p.job.space.ground_z_m).margin(1e-3));  // home is on the ground
  const Json& items = mission.at("items");
  REQUIRE(items.size() > 3);
  int id = 1;
  for (const Json& it : items) {
    CHECK(it.at("type") == "SimpleItem");
    CHECK(it.at("params").size() == 7);
    CHECK(it.at("autoContinue") == true);
    CHECK(it.at("doJumpId") == id++);
  }
  CHECK(items.front().at("command") == 22);  // NAV_TAKEOFF
  CHECK(items.front().at("frame") == 3);     // GLOBAL_RELATIVE_ALT
  CHECK(items.back().at("command") == 21);   // NAV_LAND: the tour is closed at home
  // The NAV_WAYPOINTs, back in the local frame, are the checked path's vertices.
  const std::vector<Vec3> path = checkedPath(p.plan);
  std::vector<Vec3> flown;
  const double min_alt = p.job.space.min_altitude_m;
  for (const Json& it : items) {
    if (it.at("command") != 16) continue;
    CHECK(it.at("frame") == 3);
    const Json& q = it.at("params");
    const Vec3 local = frame.toLocal(GeoPoint{q[4], q[5], home[2].get<double>() + q[6].get<double>()});
    flown.push_back(local);
    CHECK(q[6].get<double>() >= min_alt);  // never below the minimum altitude above home
  }
  REQUIRE(flown.size() == path.size());
  double worst = 0;
  for (size_t i = 0; i < path.size(); ++i) worst = std::max(worst, (flown[i] - path[i]).norm());
  CHECK(worst < 1e-3);
  // Every capture and matching view: gimbal pitch, then the waypoint with the view's heading and
  // hold, then one image.
  size_t views = 0, images = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].at("command") != 205) continue;  // DO_MOUNT_CONTROL
    REQUIRE(i + 2 < items.size());
    const Json& mount = items[i].at("params");
    const Json& wp = items[i + 1];
    const Json& shot = items[i + 2];
    REQUIRE(wp.at("command") == 16);
    REQUIRE(shot.at("command") == 2000);  // IMAGE_START_CAPTURE
    CHECK(shot.at("params")[2] == 1);     // one image
    CHECK(shot.at("params")[3] == ++images);
    CHECK(mount[6] == 2);    // MAV_MOUNT_MODE_MAVLINK_TARGETING
    CHECK(wp.at("params")[0].get<double>() == TrajectoryParams{}.view_time_s);
    // Which viewpoint: the one at this waypoint.
    const Vec3 at = frame.toLocal(GeoPoint{wp["params"][4], wp["params"][5], home[2].get<double>() + wp["params"][6].get<double>()});
    const PlanViewpoint* v = nullptr;
    for (const PlanViewpoint& c : p.plan.viewpoints)
      if (c.type != PlanViewpoint::Type::kHome && (c.pose.position_m - at).norm() < 1e-3) v = &c;
    REQUIRE(v);
    ++views;
    // MAVLink's gimbal pitch: negative looks down; the views look down at the house.
    CHECK(mount[0].get<double>() == Approx(radToDeg(v->pose.pitch_rad)));
    CHECK(mount[0].get<double>() <= 0);
    CHECK(wp.at("params")[3].get<double>() == Approx(headingOfAxis(v->pose)).margin(1e-6));
  }
  size_t expected = 0;
  for (const PlanViewpoint& v : p.plan.viewpoints) expected += v.type != PlanViewpoint::Type::kHome;
  CHECK(views == expected);
  // Geofence: the flight box as inclusion, the zones the path keeps off as exclusions.
  const Json& fence = j.at("geoFence");
  CHECK(fence.at("version") == 2);
  size_t inclusions = 0;
  for (const Json& poly : fence.at("polygons")) {
    inclusions += poly.at("inclusion").get<bool>();
    CHECK(poly.at("version") == 1);
    CHECK(poly.at("polygon").size() >= 3);
    for (const Json& ll : poly.at("polygon")) CHECK(std::abs(ll[0].get<double>() - 52.0) < 0.01);
  }
  CHECK(inclusions == 1);
}

TEST_CASE("mission: the WPL text has the same items after the home line", "[geo][export]") {
  const Mission m = houseMission();
  std::istringstream in(missionText(m, ExportFormat::kWpl));
  std::string line;
  std::getline(in, line);
  CHECK(line == "QGC WPL 110");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, '\t')) cols.push_back(c);
    REQUIRE(cols.size() == 12);
    rows.push_back(cols);
  }
  REQUIRE(rows.size() == m.items.size() + 1);
  CHECK(rows[0][1] == "1");  // home is the current item 0, absolute
  CHECK(std::stod(rows[0][8]) == Approx(m.home.latitude_deg).epsilon(1e-12));
  for (size_t i = 0; i < m.items.size(); ++i) {
    CHECK(std::stoi(rows[i + 1][0]) == int(i + 1));
    CHECK(std::stoi(rows[i + 1][3]) == m.items[i].command);
    CHECK(std::stoi(rows[i + 1][2]) == m.items[i].frame);
    if (m.items[i].command == 16) {
      CHECK(std::stod(rows[i + 1][8]) == Approx(m.items[i].params[4]).margin(1e-10));
      CHECK(std::stod(rows[i + 1][10]) == Approx(m.items[i].params[6]).margin(1e-6));
    }
  }
}

TEST_CASE("mission: KML read back by OGR: path, captures with heading and tilt, zones", "[geo][export]") {
  const Planned& p = housePlan();
  const Mission m = houseMission();
  const std::string path = writeTemp("mission.kml", missionText(m, ExportFormat::kKml));
  GDALDatasetUniquePtr ds = openOgr(path);
  size_t lines = 0, captures = 0, polygons = 0;
  const EnuFrame frame(kOrigin);
  for (OGRLayer* layer : ds->GetLayers()) {
    for (auto& f : *layer) {
      const OGRGeometry* g = f->GetGeometryRef();
      if (!g) continue;
      const auto type = wkbFlatten(g->getGeometryType());
      if (type == wkbLineString) {
        ++lines;
        const OGRLineString& ls = *g->toLineString();
        REQUIRE(size_t(ls.getNumPoints()) == m.waypoints.size() + 1);  // home, climb top, path, land
        // relativeToGround altitudes: height above home.
        for (int k = 1; k < ls.getNumPoints(); ++k) {
          const Vec3 local = frame.toLocal(GeoPoint{ls.getY(k), ls.getX(k), m.home.height_m + ls.getZ(k)});
          CHECK((local - m.waypoints[k - 1].local_m).norm() < 1e-3);
        }
      } else if (type == wkbPoint && std::string(f->GetFieldAsString("type")) == "capture") {
        ++captures;
        const double heading = f->GetFieldAsDouble("heading_deg");
        CHECK(heading >= 0);
        CHECK(heading < 360);
      } else if (type == wkbPolygon) {
        ++polygons;
      }
    }
  }
  CHECK(lines == 1);
  CHECK(captures == p.plan.captures());
  CHECK(polygons == 2 + p.job.space.no_fly.size());  // ROI, flight area, no-fly zones
  // The KML is also a site: its zones read back where they were.
  const Site s = loadGeoSite(path);
  REQUIRE(s.origin);
  CHECK((s.roi.bounds().min_m - p.job.roi.bounds().min_m).norm() < 5e-3);
  CHECK((s.roi.bounds().max_m - p.job.roi.bounds().max_m).norm() < 5e-3);
}

TEST_CASE("mission: GeoJSON read back by OGR: a 3D path, views with yaw/pitch/type, zones with heights", "[geo][export]") {
  const Planned& p = housePlan();
  const Mission m = houseMission();
  const std::string path = writeTemp("mission.geojson", missionText(m, ExportFormat::kGeoJson));
  GDALDatasetUniquePtr ds = openOgr(path);
  OGRLayer* layer = ds->GetLayer(0);
  REQUIRE(layer);
  const EnuFrame frame(kOrigin);
  size_t views = 0, zones = 0, lines = 0;
  const std::vector<Vec3> checked = checkedPath(p.plan);
  for (auto& f : *layer) {
    const OGRGeometry* g = f->GetGeometryRef();
    const auto type = wkbFlatten(g->getGeometryType());
    const std::string role = f->GetFieldAsString("role");
    if (type == wkbLineString) {
      ++lines;
      CHECK(g->Is3D());
      const OGRLineString& ls = *g->toLineString();
      REQUIRE(size_t(ls.getNumPoints()) == checked.size() + 2);  // home, the path, the landing
      for (size_t k = 0; k < checked.size(); ++k) {
        const Vec3 local = frame.toLocal(GeoPoint{ls.getY(int(k) + 1), ls.getX(int(k) + 1), ls.getZ(int(k) + 1)});
        CHECK((local - checked[k]).norm() < 1e-3);  // ellipsoidal heights: local -> WGS84 -> local
      }
    } else if (role == "view") {
      ++views;
      const std::string t = f->GetFieldAsString("type");
      CHECK((t == "capture" || t == "matching"));
      CHECK(f->GetFieldAsDouble("pitch_deg") <= 0);
      CHECK(f->GetFieldAsDouble("yaw_deg") >= 0);
    } else if (type == wkbPolygon) {
      ++zones;
      CHECK(f->GetFieldAsDouble("ceiling_m") > f->GetFieldAsDouble("floor_m"));
    }
  }
  CHECK(lines == 1);
  CHECK(zones == 2 + p.job.space.no_fly.size());
  size_t expected = 0;
  for (const PlanViewpoint& v : p.plan.viewpoints) expected += v.type != PlanViewpoint::Type::kHome;
  CHECK(views == expected);
}

TEST_CASE("mission: CSV rows are the waypoints", "[geo][export]") {
  const Mission m = houseMission();
  std::istringstream in(missionText(m, ExportFormat::kCsv));
  std::string line;
  std::getline(in, line);
  CHECK(line == "latitude_deg,longitude_deg,altitude_above_home_m,heading_deg,gimbal_pitch_deg,action");
  size_t rows = 0;
  std::string first_action, last_action;
  while (std::getline(in, line)) {
    const std::string action = line.substr(line.rfind(',') + 1);
    if (rows == 0) first_action = action;
    last_action = action;
    ++rows;
  }
  CHECK(rows == m.waypoints.size());
  CHECK(first_action == "takeoff");
  CHECK(last_action == "land");
}

TEST_CASE("mission: segments that do not join their viewpoints are refused", "[geo][export]") {
  Plan plan = housePlan().plan;
  plan.segments.front().front() += Vec3(0, 0, 1);
  const Planned& p = housePlan();
  CHECK_THROWS_WITH(buildMission(plan, p.job.missionSite(), kOrigin, TrajectoryParams{}),
                    Catch::Contains("plan.segments[0]"));
  CHECK_THROWS_AS(exportFormatFromName("gpx"), InputError);
}

TEST_CASE("mission: writing is atomic: a file that cannot be written leaves nothing", "[geo][export]") {
  const Mission m = houseMission();
  CHECK_THROWS_AS(writeMission(m, ExportFormat::kQgc, "/proc/plan3d_cannot/x.plan"), InputError);
  const std::string out = writeTemp("w.plan", "old");
  writeMission(m, ExportFormat::kQgc, out);
  CHECK(Json::parse(readFile(out)).at("fileType") == "Plan");
}

TEST_CASE("mission: the geofence is the drawn flight area and the zones the path keeps clear of", "[geo][export]") {
  // A hand-made closed tour over a low no-fly zone (a shed), beside a tall one (a crane).
  Plan plan;
  const std::vector<Vec3> pts = {{0, 0, 10}, {20, 0, 10}, {20, 20, 12}, {0, 0, 10}};
  for (size_t i = 0; i < pts.size(); ++i) {
    PlanViewpoint v;
    v.pose.position_m = pts[i];
    v.pose.yaw_rad = kPi / 2;  // looking north
    v.pose.pitch_rad = -kPi / 4;
    v.type = i + 1 == pts.size() ? PlanViewpoint::Type::kHome : PlanViewpoint::Type::kCapture;
    plan.viewpoints.push_back(v);
    if (i > 0) plan.segments.push_back({pts[i - 1], pts[i]});
  }
  MissionSite site;
  site.roi = Region::fromBox(Box3(Vec3(5, 5, 0), Vec3(15, 15, 8)));
  site.space.bounds = Box3(Vec3(-30, -30, 0), Vec3(30, 30, 40));
  site.flight_area_m = {{-30, -30}, {30, -30}, {30, 30}, {-10, 30}};
  site.space.no_fly = {Region::fromBox(Box3(Vec3(8, -2, 0), Vec3(12, 2, 4))),     // the path passes over it
                       Region::fromBox(Box3(Vec3(25, 25, 0), Vec3(28, 28, 40)))};  // clear of the path
  const Mission m = buildMission(plan, site, kOrigin, TrajectoryParams{});
  const Json j = Json::parse(missionText(m, ExportFormat::kQgc));
  const EnuFrame frame(kOrigin);
  std::vector<Json> inclusions, exclusions;
  for (const Json& p : j["geoFence"]["polygons"]) (p["inclusion"].get<bool>() ? inclusions : exclusions).push_back(p);
  REQUIRE(inclusions.size() == 1);
  REQUIRE(inclusions[0]["polygon"].size() == site.flight_area_m.size());
  for (size_t i = 0; i < site.flight_area_m.size(); ++i) {
    const Json& ll = inclusions[0]["polygon"][i];
    const Vec3 local = frame.toLocal(GeoPoint{ll[0], ll[1], kOrigin.height_m});
    CHECK((local.head<2>() - site.flight_area_m[i]).norm() < 1e-3);
  }
  REQUIRE(exclusions.size() == 1);  // the crane; the shed would stop a flight that passes over it
  const Json& c = exclusions[0]["polygon"][0];
  CHECK(frame.toLocal(GeoPoint{c[0], c[1], kOrigin.height_m}).head<2>().x() == Approx(25).margin(1e-3));
  REQUIRE(m.warnings.size() == 1);
  CHECK(m.warnings[0].find("no-fly zone 0") != std::string::npos);
  // Looking north is heading 0; 45 degrees down is gimbal pitch -45.
  for (const MissionWaypoint& w : m.waypoints) {
    if (w.action != MissionWaypoint::Action::kCapture) continue;
    CHECK(w.heading_deg == Approx(0).margin(1e-9));
    CHECK(w.gimbal_pitch_deg == Approx(-45));
  }
  CHECK(j["mission"]["items"].back()["command"] == 21);  // lands where it took off
}
