// The plan in WGS84 over DDS, as a ground station gets it: `plan3d serve planner` and
// `plan3d call plan --site` as processes on loopback (CYCLONEDDS_URI = deploy/cyclonedds/
// loopback.xml, set by CTest; ROS_DOMAIN_ID 55, used by no other test), and this test as the
// ground station: it reads rt/plan3d/geo_path and rt/plan3d/plan as a late joiner and sends raw
// requests, with plan3d's own types (their bytes are checked against the ROS 2 layout in
// test_wire.cpp). The expected WGS84 points come from common/geo's EnuFrame applied to the
// reply's plan (plan.json), not from the planner's conversion code.
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "geo/enu.hpp"
#include "io/plan_json.hpp"
#include "process.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/service.hpp"
#include "services/dds/types.hpp"
#include "services/requests.hpp"
#include "small_request.hpp"

using namespace plan3d;
using namespace plan3d::test;
using namespace std::chrono_literals;

namespace {

constexpr int kDomain = 55;
const GeoOrigin kOrigin{52.0, 4.37, 45.0};  // deploy/sites/house_delft.json's

// builtin:house with few candidates and a small camera: a real plan in seconds.
const std::vector<std::string> kJob = {"--scene", "builtin:house", "--budget", "150", "--candidates", "300",
                                       "--views", "10", "--width", "120", "--height", "90", "--focal", "69",
                                       "--seed", "3", "--wait-service", "60", "--timeout", "300"};

using test::smallRequest;

// "[[lon, lat], ...]" of local (x, y) points through the frame.
std::string lonLat(const EnuFrame& f, const std::vector<Vec2>& pts) {
  std::string s = "[";
  char buf[96];
  for (size_t i = 0; i < pts.size(); ++i) {
    const GeoPoint g = f.toGeo(Vec3(pts[i].x(), pts[i].y(), 0));
    std::snprintf(buf, sizeof(buf), "%s[%.12f, %.12f]", i ? ", " : "", g.longitude_deg, g.latitude_deg);
    s += buf;
  }
  return s + "]";
}

std::string originJson(const GeoOrigin& o) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), R"("origin": {"latitude_deg": %.12g, "longitude_deg": %.12g, "height_m": %.12g})",
                o.latitude_deg, o.longitude_deg, o.height_m);
  return buf;
}

// The no-fly triangle the site draws (local metres, inside the house's flight box).
const std::vector<Vec2> kNoFly = {Vec2(18, 10), Vec2(28, 10), Vec2(28, 20)};

bool inTriangle(const Vec2& p, const std::vector<Vec2>& t) {
  auto side = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  };
  const double d0 = side(t[0], t[1], p), d1 = side(t[1], t[2], p), d2 = side(t[2], t[0], p);
  return (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
}

struct GeoPose {
  std::string kind;
  GeoPoint at;
  Eigen::Quaterniond orientation;
};
struct GeoPathSeen {
  builtin_interfaces_msg_dds__Time_ stamp{};
  std::string frame;
  std::vector<GeoPose> poses;
};

// What a participant joining now gets of the latched topic (its writer keeps the last sample).
GeoPathSeen lateGeoPath(const dds::Participant& p) {
  const dds::Topic<geographic_msgs_msg_dds__GeoPath_> topic(p, dds::topics::kGeoPath);
  const dds::Reader<geographic_msgs_msg_dds__GeoPath_> reader(p, topic, dds::Qos(dds::Profile::kLatched));
  GeoPathSeen seen;
  size_t samples = 0;
  REQUIRE(reader.waitForData(30s));
  reader.take([&](const geographic_msgs_msg_dds__GeoPath_& m, const dds_sample_info_t&) {
    ++samples;
    seen.stamp = m.header_.stamp_;
    seen.frame = dds::str(m.header_.frame_id_);
    seen.poses.clear();
    for (uint32_t i = 0; i < m.poses_._length; ++i) {
      const auto& ps = m.poses_._buffer[i];
      const auto& q = ps.pose_.orientation_;
      seen.poses.push_back({dds::str(ps.header_.frame_id_),
                            {ps.pose_.position_.latitude_, ps.pose_.position_.longitude_, ps.pose_.position_.altitude_},
                            Eigen::Quaterniond(q.w_, q.x_, q.y_, q.z_)});
    }
  });
  CHECK(samples == 1);  // latched: the last one only
  return seen;
}

struct PlanSeen {
  builtin_interfaces_msg_dds__Time_ stamp{};
  Plan plan;
};
PlanSeen latePlan(const dds::Participant& p) {
  const dds::Topic<plan3d_msgs_msg_dds__Plan_> topic(p, dds::topics::kPlan);
  const dds::Reader<plan3d_msgs_msg_dds__Plan_> reader(p, topic, dds::Qos(dds::Profile::kLatched));
  PlanSeen seen;
  REQUIRE(reader.waitForData(30s));
  reader.take([&](const plan3d_msgs_msg_dds__Plan_& m, const dds_sample_info_t&) {
    seen.stamp = m.header_.stamp_;
    seen.plan = dds::fromMsg(m);
  });
  return seen;
}

bool sameStamp(const builtin_interfaces_msg_dds__Time_& a, const builtin_interfaces_msg_dds__Time_& b) {
  return a.sec_ == b.sec_ && a.nanosec_ == b.nanosec_;
}

struct Reply {
  bool ok = false;
  std::string error;
  bool geo_path_published = false;
  std::string geo_path_note;
  std::optional<GeoOrigin> origin;
};
using Client = dds::ServiceClient<plan3d_msgs_srv_dds__Plan_Request_, plan3d_msgs_srv_dds__Plan_Response_>;
Reply call(Client& client, plan3d_msgs_srv_dds__Plan_Request_& req) {
  Reply out;
  const int64_t seq = client.send(req);
  REQUIRE(client.waitForReply(seq, 300s, [&](const plan3d_msgs_srv_dds__Plan_Response_& r) {
    out.ok = r.ok_;
    out.error = dds::str(r.error_);
    out.geo_path_published = r.geo_path_published_;
    out.geo_path_note = dds::str(r.geo_path_note_);
    if (r.ok_) out.origin = dds::fromMsg(r.plan_).origin;
  }));
  return out;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("a plan requested with a WGS84 site goes out on rt/plan3d/geo_path as common/geo places it, and refused requests publish nothing",
          "[dds][processes][geo]") {
  const fs::path d = workDir("geo_path", kDomain);
  const EnuFrame frame(kOrigin);
  // The house's ROI and a no-fly triangle, drawn in WGS84 as an operator draws them.
  const std::string site = "{" + originJson(kOrigin) + R"(, "roi": {"polygon_lonlat": )" +
                           lonLat(frame, {Vec2(-7.5, -8), Vec2(14, -8), Vec2(14, 5.5), Vec2(-7.5, 5.5)}) +
                           R"(, "floor_m": 0.2, "ceiling_m": 10.3}, "no_fly": [{"polygon_lonlat": )" + lonLat(frame, kNoFly) +
                           R"(, "floor_m": 0, "ceiling_m": 40}]})";
  std::ofstream(d / "site.json") << site;
  Process planner({"serve", "planner", "--local-scoring"}, d / "planner.log");
  const std::string out = run(with({"call", "plan", "--site", (d / "site.json").string()},
                                   with(kJob, {"--out", (d / "called.json").string()})),
                              d / "call.log");
  CHECK(out.find("the plan is also on rt/plan3d/geo_path") != std::string::npos);
  const Json called = readJson(d / "called.json");
  CHECK(called.at("check").at("ok") == true);
  CHECK(called.at("geo_path").at("published") == true);
  const Plan plan = planFromJson(called, "called.json");
  REQUIRE(plan.origin);
  CHECK(*plan.origin == kOrigin);  // the reply's origin, written into plan.json
  REQUIRE(plan.segments.size() + 1 == plan.viewpoints.size());

  // The reply's plan, vertex by vertex in flight order: each viewpoint, then the inner vertices of
  // its segment to the next one.
  struct Vertex {
    std::string kind;
    Vec3 local_m;
    int viewpoint;
  };
  std::vector<Vertex> flown;
  for (size_t i = 0; i < plan.viewpoints.size(); ++i) {
    const PlanViewpoint& v = plan.viewpoints[i];
    flown.push_back({v.type == PlanViewpoint::Type::kCapture    ? "capture"
                     : v.type == PlanViewpoint::Type::kMatching ? "matching"
                                                                : "home",
                     v.pose.position_m, static_cast<int>(i)});
    if (i < plan.segments.size())
      for (size_t k = 1; k + 1 < plan.segments[i].size(); ++k) flown.push_back({"path", plan.segments[i][k], -1});
  }

  const dds::Participant station;  // ROS_DOMAIN_ID from workDir
  const GeoPathSeen first = lateGeoPath(station);
  CHECK(first.frame == "wgs84");
  REQUIRE(first.poses.size() == flown.size());
  size_t captures = 0;
  for (size_t i = 0; i < flown.size(); ++i) {
    INFO("pose " << i << " (" << flown[i].kind << ")");
    const GeoPose& g = first.poses[i];
    CHECK(g.kind == flown[i].kind);
    // Latitude, longitude and ellipsoidal altitude as common/geo converts the plan's point.
    const GeoPoint expected = frame.toGeo(flown[i].local_m);
    const Vec3 error_m = frame.toLocal(g.at) - frame.toLocal(expected);
    CHECK(error_m.norm() < 1e-3);
    CHECK(std::abs(g.at.height_m - expected.height_m) < 1e-3);
    CHECK_FALSE(inTriangle(frame.toLocal(g.at).head<2>(), kNoFly));  // the zone drawn in WGS84 was kept clear
    if (flown[i].kind == "capture" || flown[i].kind == "matching") {
      // x along the camera's optical axis, in East-North-Up.
      const ViewPose& v = plan.viewpoints[static_cast<size_t>(flown[i].viewpoint)].pose;
      const Vec3 look(std::cos(v.pitch_rad) * std::cos(v.yaw_rad), std::cos(v.pitch_rad) * std::sin(v.yaw_rad),
                      std::sin(v.pitch_rad));
      CHECK((g.orientation * Vec3::UnitX() - look).norm() < 1e-9);
      captures += flown[i].kind == "capture";
    }
  }
  CHECK(captures == plan.captures());
  CHECK(captures > 0);

  // rt/plan3d/plan carries the same plan with its origin, stamped as the GeoPath.
  const PlanSeen plan_topic = latePlan(station);
  REQUIRE(plan_topic.plan.origin);
  CHECK(*plan_topic.plan.origin == kOrigin);
  CHECK(sameStamp(plan_topic.stamp, first.stamp));

  // The ground station's raw requests: bad WGS84 sites, and a take-off where no plan can start, are
  // error replies naming the field, and publish nothing.
  Client client(station, dds::topics::kPlanService);
  REQUIRE(client.waitForService(30s));
  struct Bad {
    const char* what;
    std::string site;
    std::optional<Vec3> home_m;
    const char* error;
  };
  const std::string origin = originJson(kOrigin);
  const std::vector<Bad> bad = {
      {"a latitude out of range", R"({"origin": {"latitude_deg": 123, "longitude_deg": 4.37, "height_m": 45}})", {},
       "request.site.origin.latitude_deg = 123"},
      {"a self-intersecting polygon",
       "{" + origin + R"(, "no_fly": [{"polygon_lonlat": )" +
           lonLat(frame, {Vec2(-10, -10), Vec2(10, 10), Vec2(10, -10), Vec2(-10, 10)}) + R"(, "floor_m": 0, "ceiling_m": 9}]})",
       {}, "request.site.no_fly[0].footprint"},
      {"zones kilometres from the origin",
       "{" + origin + R"(, "roi": {"polygon_lonlat": )" + lonLat(frame, {Vec2(3000, 0), Vec2(3010, 0), Vec2(3010, 10)}) +
           R"(, "floor_m": 0, "ceiling_m": 9}})",
       {}, "km from the site's origin"},
      {"a zone without its heights", "{" + origin + R"(, "no_fly": [{"polygon_lonlat": )" + lonLat(frame, kNoFly) + "}]}",
       {}, "request.site.no_fly[0].floor_m = missing"},
      {"a site that is not JSON", "{\"origin\": ", {}, "request.site"},
      // A good site, refused once the map and graph are built: the take-off is inside the house.
      {"a take-off position in the house", site, Vec3(0, 0, 1), "is not in known free space"},
  };
  for (const Bad& b : bad) {
    INFO(b.what);
    services::PlanRequestOptions a = smallRequest();
    a.plan.home_m = b.home_m;
    dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> req;
    services::toRequest(a, req);
    dds_string_free(req->site_);
    req->site_ = dds::dupString(b.site);
    const Reply r = call(client, *req);
    CHECK_FALSE(r.ok);
    CHECK(r.error.find(b.error) != std::string::npos);
    CHECK_FALSE(r.geo_path_published);
  }

  // A site without an origin: a plan, on rt/plan3d/plan, but no GeoPath, and the reply says why.
  // The planner writes a plan's samples before its reply, so a reader joining after the reply
  // gets that plan (or a later one) from each latched writer.
  for (int k = 0; k < 2; ++k) {
    dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> req;
    services::toRequest(smallRequest(), req);
    const Reply r = call(client, *req);
    REQUIRE(r.ok);
    CHECK_FALSE(r.origin.has_value());
    CHECK_FALSE(r.geo_path_published);
    CHECK(r.geo_path_note.find("no WGS84 origin") != std::string::npos);
  }
  const PlanSeen later = latePlan(station);
  CHECK_FALSE(later.plan.origin.has_value());
  CHECK_FALSE(sameStamp(later.stamp, first.stamp));
  const GeoPathSeen still = lateGeoPath(station);  // nothing went out since the first plan
  CHECK(sameStamp(still.stamp, first.stamp));
  CHECK(still.poses.size() == first.poses.size());
  CHECK(planner.running());
  planner.stop();
  CHECK(count(planner.output(), "do not go out on rt/plan3d/geo_path") == 1);  // said once

  // The plan from the service exports without its site file (its origin and site are in plan.json),
  // and not with a site of another origin.
  run({"export", "--plan", (d / "called.json").string(), "--out", (d / "plan.plan").string()}, d / "export.log");
  const Json mission = readJson(d / "plan.plan");
  CHECK(mission.at("mission").at("plannedHomePosition").at(0).get<double>() == Approx(kOrigin.latitude_deg).margin(1e-3));
  std::ofstream(d / "other_site.json") << "{" + originJson(frame.toGeo(Vec3(0, 50, 0))) + "}";
  Process refused({"export", "--plan", (d / "called.json").string(), "--site", (d / "other_site.json").string(), "--out",
                   (d / "other.plan").string()},
                  d / "export_other.log");
  REQUIRE(refused.waitExit(60s));
  CHECK(refused.exitCode() != 0);
  CHECK(refused.output().find("differs from the site's origin") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "other.plan"));
}
