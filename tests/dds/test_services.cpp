// The services in one process, over real Cyclone DDS (each test case on its own domain, so ctest
// can run them side by side): latched topics, malformed plan requests, distributed scoring.
// Every wait is on a DDS condition (matching, data available), never a fixed sleep.
#include <catch2/catch.hpp>

#include "forge.hpp"
#include "running.hpp"
#include "statuses.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "core/files.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/service.hpp"
#include "services/dds/types.hpp"
#include "mapping/voxel_changes.hpp"
#include "io/options_json.hpp"
#include "pipeline/job.hpp"
#include "planning/methods.hpp"
#include "scoring/scorer.hpp"
#include "services/graph.hpp"
#include "services/mapping.hpp"
#include "services/planner.hpp"
#include "services/requests.hpp"
#include "small_request.hpp"
#include "services/scoring.hpp"

using namespace plan3d;
using namespace std::chrono_literals;

namespace {

using Request = plan3d_msgs_srv_dds__Plan_Request_;
using Response = plan3d_msgs_srv_dds__Plan_Response_;

/// Runs a service's run(stop) loop in a thread for the scope's lifetime.
using test::Running;

using test::smallRequest;

struct Reply {
  bool ok = false;
  std::string error;
  Plan plan;
  std::vector<std::string> check_errors;
  Json options;
};

Reply call(dds::ServiceClient<Request, Response>& client, dds::Owned<Request>& req, std::chrono::seconds timeout) {
  Reply out;
  const int64_t seq = client.send(*req);
  const bool got = client.waitForReply(seq, timeout, [&](const Response& r) {
    out.ok = r.ok_;
    out.error = dds::str(r.error_);
    if (r.ok_) {
      out.plan = dds::fromMsg(r.plan_, &out.check_errors);
      out.options = parseJson(dds::str(r.plan_.options_), "options");
    }
  });
  REQUIRE(got);
  return out;
}

/// A planner on a participant of its own; its run loop is the caller's (test::Running).
struct PlannerOn {
  explicit PlannerOn(dds_domainid_t domain, const services::PlannerOptions& o = services::PlannerOptions::localScoring())
      : participant(domain), status(participant, "planner"), planner(participant, status, o) {}
  const dds::Participant participant;
  services::StatusPublisher status;
  services::PlannerService planner;
};

/// A graph service for a live map (a site's ROI, no scene) on a participant of its own, running
/// for the scope's lifetime, with clients on another participant; `own` is its settings as a
/// request would give them.
struct GraphServiceOn {
  using GraphRequest = plan3d_msgs_srv_dds__Graph_Request_;
  using GraphResponse = plan3d_msgs_srv_dds__Graph_Response_;
  using Client = dds::ServiceClient<GraphRequest, GraphResponse>;
  static services::GraphServiceOptions liveMap() {
    services::GraphServiceOptions o;
    o.site.roi = Region::fromBox(Box3(Vec3(-7.5, -8, 0.2), Vec3(14, 5.5, 10.3)));
    o.graph.normals = "map";
    return o;
  }
  explicit GraphServiceOn(dds_domainid_t domain)
      : options(liveMap()), server_side(domain), status(server_side, "graph"), graph(server_side, status, options),
        running(graph), client_side(domain) {
    own.site = options.site;
    own.graph = options.graph;
    own.camera = options.camera;
  }
  const services::GraphServiceOptions options;
  const dds::Participant server_side;
  services::StatusPublisher status;
  services::GraphService graph;
  const Running running;
  const dds::Participant client_side;
  services::GraphSettings own;
};
using GraphRequest = GraphServiceOn::GraphRequest;
using GraphResponse = GraphServiceOn::GraphResponse;

}  // namespace

TEST_CASE("a plan request carries every setting: defaults and changed ones round-trip exactly", "[dds][services]") {
  // Defaults: what the request's fields and options say is what the option structs say.
  services::PlanRequestOptions defaults;
  dds::Owned<Request> req;
  services::toRequest(defaults, req);
  CHECK(optionsToJson(services::fromRequest(*req)) == optionsToJson(defaults));
  // Every setting changed: each arrives as set (doubles bit for bit through the JSON form).
  services::PlanRequestOptions changed = smallRequest();
  changed.prepare.graph.scoring.crease_factor = 0.125;
  changed.prepare.graph.scoring.incidence_threshold_deg = 1.0 / 3.0;
  changed.prepare.graph.graph.motion.rrt_iterations = 77;
  changed.prepare.resolution_m = 0.4;
  changed.prepare.site.roi = Region::fromBox(Box3(Vec3(-9, -7, 0), Vec3(9, 7, 8)));
  changed.prepare.site.min_altitude_m = 3.5;
  changed.plan.home_m = Vec3(0.1, -20.25, 12);
  changed.plan.method = "greedy-tour";
  changed.plan.budget = {Budget::Kind::kTime, 321.5};
  changed.plan.optimiser.lazy = false;
  changed.plan.assembly.trajectory.cruise_speed_m_s = 4.75;
  changed.plan.pattern.radius_m = 31;
  changed.deadline_s = 12;
  changed.plan.time_limit_s = 12;  // the deadline is the planner's time limit too
  dds::Owned<Request> req2;
  services::toRequest(changed, req2);
  const services::PlanRequestOptions back = services::fromRequest(*req2);
  CHECK(optionsToJson(back) == optionsToJson(changed));
  CHECK(back.deadline_s == 12);
}

TEST_CASE("a latched topic reaches a participant that joins after the write", "[dds][services]") {
  constexpr dds_domainid_t kDomain = 42;
  const dds::Participant early(kDomain);
  const dds::Topic<octomap_msgs_msg_dds__Octomap_> t1(early, dds::topics::kOctomap);
  const dds::Writer<octomap_msgs_msg_dds__Octomap_> w(early, t1, dds::Qos(dds::Profile::kLatched));
  OccupancyMap map{MapParams()};
  ScanPoints scan;
  scan.origins_m = {Eigen::Vector3f(0, 0, 3)};
  for (int i = 0; i < 20; ++i) scan.points_m.emplace_back(0.2f * i, 0.0f, 0.0f);
  map.integrate(scan);
  dds::Owned<octomap_msgs_msg_dds__Octomap_> m;
  dds::toMsg(map, &*m);
  w.write(*m);

  // Joins after the write; a volatile reader next to it gets nothing, the latched one the map.
  const dds::Participant late(kDomain);
  const dds::Topic<octomap_msgs_msg_dds__Octomap_> t2(late, dds::topics::kOctomap);
  const dds::Reader<octomap_msgs_msg_dds__Octomap_> latched(late, t2, dds::Qos(dds::Profile::kLatched));
  const dds::Reader<octomap_msgs_msg_dds__Octomap_> volatile_reader(late, t2, dds::Qos(dds::Profile::kDefault));
  REQUIRE(w.waitForMatch(2, 10s));
  REQUIRE(latched.waitForData(10s));
  size_t got = 0;
  latched.take([&](const octomap_msgs_msg_dds__Octomap_& s, const dds_sample_info_t&) {
    ++got;
    CHECK(s.resolution_ == map.resolution());
    CHECK(s.data_._length == m->data_._length);
    const OccupancyMap back = dds::fromMsg(s, MapParams());
    CHECK(back.tree().getNumLeafNodes() == map.tree().getNumLeafNodes());
  });
  CHECK(got == 1);
  CHECK(volatile_reader.take([](const auto&, const auto&) {}) == 0);
}

namespace {
// Replaces a string toRequest set (the sample owns its strings: the old one is freed).
void replaceString(char*& field, const std::string& value) {
  dds_string_free(field);
  field = dds::dupString(value);
}
}  // namespace

TEST_CASE("malformed plan requests get an error reply naming the field, and the service keeps serving",
          "[dds][services]") {
  constexpr dds_domainid_t kDomain = 43;
  const dds::Participant server_side(kDomain);
  services::StatusPublisher status(server_side, "planner");
  services::PlannerService planner(server_side, status, services::PlannerOptions::localScoring());
  const Running running(planner);

  const dds::Participant client_side(kDomain);
  dds::ServiceClient<Request, Response> client(client_side, dds::topics::kPlanService);
  REQUIRE(client.waitForService(10s));

  struct Bad {
    const char* what;
    std::function<void(services::PlanRequestOptions&)> change;
    std::function<void(Request&)> raw;  // for what the options cannot express
    const char* field;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Bad> bad = {
      {"NaN budget", [&](auto& a) { a.plan.budget.value = nan; }, {}, "request.budget"},
      {"negative budget", [](auto& a) { a.plan.budget.value = -5; }, {}, "request.budget"},
      {"zero budget", [](auto& a) { a.plan.budget.value = 0; }, {}, "request.budget"},
      {"huge budget", [](auto& a) { a.plan.budget.value = 1e300; }, {}, "request.budget"},
      {"infinite budget", [](auto& a) { a.plan.budget.value = std::numeric_limits<double>::infinity(); }, {},
       "request.budget"},
      {"empty ROI", [](auto& a) { a.prepare.site.roi = Region::fromBox(Box3(Vec3(1, 1, 1), Vec3(1, 1, 1))); }, {},
       "request.roi"},
      {"inverted ROI", [](auto& a) { a.prepare.site.roi = Region::fromBox(Box3(Vec3(5, 5, 5), Vec3(-5, -5, 0))); },
       {}, "request.roi"},
      {"NaN ROI", [&](auto& a) { a.prepare.site.roi = Region::fromBox(Box3(Vec3(nan, 0, 0), Vec3(5, 5, 5))); }, {},
       "request.roi"},
      {"unknown method", [](auto& a) { a.plan.method = "teleport"; }, {}, "request.method = teleport"},
      {"unknown budget kind", {}, [](Request& r) { replaceString(r.budget_kind_, "fuel"); }, "request.budget_kind"},
      {"huge candidate count", [](auto& a) { a.prepare.graph.candidates.max_count = 2000000000; }, {},
       "request.options.prepare.graph.candidates.max_count"},
      {"huge image", [](auto& a) { a.prepare.scan.camera.width_px = 100000; }, {}, "request.options.prepare.scan.camera"},
      {"huge view count", [](auto& a) { a.prepare.scan.views = 50000000; }, {}, "request.options.prepare.scan.views"},
      {"NaN focal length", [&](auto& a) { a.prepare.scan.camera.focal_px = nan; }, {},
       "request.options.prepare.scan.camera.focal_px"},
      {"NaN start", [&](auto& a) { a.plan.home_m = Vec3(nan, 0, 0); }, {}, "request.start"},
      {"negative deadline", [](auto& a) { a.deadline_s = -1; }, {}, "request.deadline_s"},
      {"NaN minimum altitude", [&](auto& a) { a.prepare.site.min_altitude_m = nan; }, {}, "request.min_altitude_m"},
      {"unknown scene", [](auto& a) { a.prepare.site.scene = "builtin:castle"; }, {}, "scene"},
      {"huge scene name", [](auto& a) { a.prepare.site.scene = std::string(100000, 'x'); }, {}, "request.scene"},
      {"a scene file of the service's", [](auto& a) { a.prepare.site.scene = "/etc/passwd"; }, {},
       "request.scene = /etc/passwd: is not a built-in scene"},
      {"options not JSON", {}, [](Request& r) { replaceString(r.options_, "{\"plan\": "); }, "request.options"},
      {"unknown setting", {}, [](Request& r) { replaceString(r.options_, R"({"plan": {"warp": 9}})"); },
       "request.options.plan.warp"},
      {"a setting of the wrong type", {},
       [](Request& r) { replaceString(r.options_, R"({"plan": {"optimiser": {"lazy": "yes"}}})"); },
       "request.options.plan.optimiser.lazy"},
      {"a map file of the service's", {},
       [](Request& r) { replaceString(r.options_, R"({"prepare": {"map_file": "/etc/passwd"}})"); },
       "request.options.prepare.map_file"},
      {"a normals mesh file", [](auto& a) { a.prepare.graph.normals = "/etc/passwd"; }, {},
       "request.options.prepare.graph.normals"},
      {"the budget twice", {}, [](Request& r) { replaceString(r.options_, R"({"plan": {"budget": {"value": 5}}})"); },
       "request.options.plan.budget"},
      {"a live plan before any image arrived",
       [](auto& a) {
         a.map_source = services::MapSource::kLive;
         a.prepare.site.roi = Region::fromBox(Box3(Vec3(-10, -8, 0), Vec3(10, 8, 9)));
       },
       {}, "request.map_source = live: no map from the mapping service yet"},
      {"a map file outside the data folder",
       [](auto& a) {
         a.map_source = services::MapSource::kFile;
         a.map_file = "../../etc/passwd";
       },
       {}, "request.map_file"},
      {"a map file with no data folder",
       [](auto& a) {
         a.map_source = services::MapSource::kFile;
         a.map_file = "site.ot";
       },
       {}, "request.map_file = site.ot: this planner has no data folder"},
      {"an unknown map source", {}, [](Request& r) { replaceString(r.map_source_, "dream"); }, "request.map_source"},
      {"a scene with a live map", [](auto& a) { a.map_source = services::MapSource::kLive; },
       [](Request& r) { replaceString(r.scene_, "builtin:house"); }, "request.scene"},
      {"a flown view that is not a pose", [&](auto& a) { a.plan.flown.push_back(ViewPose{Vec3(nan, 0, 0), 0, 0}); }, {},
       "request.flown[0].position.x"},
      {"a start in occupied space", [](auto& a) { a.plan.home_m = Vec3(0, 0, 1); }, {}, "home = 0,0,1: is not in known free space"},
      {"too many no-fly zones",
       [](auto& a) { a.prepare.site.no_fly.assign(5000, Region::fromBox(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)))); }, {},
       "request.no_fly"},
      {"NaN in a no-fly footprint", {},
       [&](Request& r) {
         dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__Region_, plan3d_msgs_msg_dds__Region_>(r.no_fly_, 1);
         auto& z = r.no_fly_._buffer[0];
         z.kind_ = 1;
         dds::allocSequence<dds_sequence_double, double>(z.footprint_xy_, 6);
         for (int i = 0; i < 6; ++i) z.footprint_xy_._buffer[i] = i == 3 ? nan : i;
         z.z_min_ = 0;
         z.z_max_ = 10;
       },
       "request.no_fly[0]"},
      {"unknown region kind", {}, [](Request& r) { r.roi_.kind_ = 9; r.has_roi_ = true; }, "request.roi"},
      // The site in WGS84 (request.site): checked and placed at the boundary.
      {"a site that is not JSON", {}, [](Request& r) { replaceString(r.site_, "{\"origin\": "); }, "request.site"},
      {"a site origin's latitude out of range", {},
       [](Request& r) { replaceString(r.site_, R"({"origin": {"latitude_deg": 123, "longitude_deg": 4.37}})"); },
       "request.site.origin.latitude_deg = 123"},
      {"a lon/lat polygon without an origin", {},
       [](Request& r) {
         replaceString(
             r.site_,
             R"({"roi": {"polygon_lonlat": [[4.37, 52], [4.3701, 52], [4.3701, 52.0001]], "floor_m": 0, "ceiling_m": 9}})");
       },
       "request.site.roi.polygon_lonlat = present: a geographic polygon needs the site's origin"},
      {"a zones file in the site", {},
       [](Request& r) {
         replaceString(r.site_, R"({"origin": {"latitude_deg": 52, "longitude_deg": 4.37}, "zones": {"file": "/etc/passwd"}})");
       },
       "request.site.zones"},
      {"a polygon of too many vertices", {},
       [](Request& r) {
         std::string ring = "[";
         for (int i = 0; i < 10001; ++i) ring += std::string(i ? "," : "") + "[4.37, 52]";
         replaceString(r.site_, R"({"origin": {"latitude_deg": 52, "longitude_deg": 4.37}, "roi": {"polygon_lonlat": )" +
                                    ring + R"(], "floor_m": 0, "ceiling_m": 9}})");
       },
       "request.site.roi.polygon_lonlat = 10001 vertices"},
      {"the site through options", {},
       [](Request& r) { replaceString(r.options_, R"({"prepare": {"site": {"inline_site": {}}}})"); },
       "request.options.prepare.site.inline_site"},
  };
  for (const Bad& b : bad) {
    INFO(b.what);
    services::PlanRequestOptions a = smallRequest();
    if (b.change) b.change(a);
    dds::Owned<Request> req;
    services::toRequest(a, req);
    if (b.raw) b.raw(*req);
    const Reply r = call(client, req, 600s);  // a liveness bound: some are refused only after the map (slow under TSan)
    CHECK_FALSE(r.ok);
    CHECK(r.error.find(b.field) != std::string::npos);
  }

  // A cancelled request is answered: with an error naming the stage it stopped in (before the
  // optimiser), or with the best plan found before the cancel, saying so (in the optimiser).
  {
    const dds::Topic<plan3d_msgs_msg_dds__Cancel_> cancel_topic(client_side, dds::topics::kCancel);
    const dds::Writer<plan3d_msgs_msg_dds__Cancel_> cancels(client_side, cancel_topic, dds::Qos());
    REQUIRE(cancels.waitForMatch(1, 10s));
    services::PlanRequestOptions a = smallRequest();
    dds::Owned<Request> req;
    services::toRequest(a, req);
    const int64_t seq = client.send(*req);
    plan3d_msgs_msg_dds__Cancel_ c{client.guid(), seq};
    cancels.write(c);
    Reply r;
    REQUIRE(client.waitForReply(seq, 300s, [&](const Response& m) {
      r.ok = m.ok_;
      r.error = dds::str(m.error_);
      if (m.ok_) r.plan = dds::fromMsg(m.plan_);
    }));
    INFO(r.error);
    if (r.ok) {
      CHECK(r.plan.status == PlanStatus::kCancelled);
      CHECK(r.plan.length_m <= a.plan.budget.value + 1e-6);
    } else {
      CHECK(r.error.rfind("cancelled ", 0) == 0);  // "cancelled before planning started", "... during scoring"
    }
  }

  // Still serving: a good request gets a plan within its budget that passed the recheck. Cancels
  // of it from another participant (its guid and seq are on the public progress topic) are ignored.
  services::PlanRequestOptions a = smallRequest();
  dds::Owned<Request> req;
  services::toRequest(a, req);
  const dds::Participant forger_side(kDomain);
  const dds::Topic<plan3d_msgs_msg_dds__Cancel_> forged_topic(forger_side, dds::topics::kCancel);
  const dds::Writer<plan3d_msgs_msg_dds__Cancel_> forged(forger_side, forged_topic, dds::Qos());
  REQUIRE(forged.waitForMatch(1, 10s));
  const size_t rejected_before = planner.rejectedCancels();
  const int64_t good_seq = client.send(*req);
  std::this_thread::sleep_for(300ms);  // the request is in (planning it takes seconds)
  forged.write(plan3d_msgs_msg_dds__Cancel_{client.guid(), good_seq});
  forged.write(plan3d_msgs_msg_dds__Cancel_{client.guid(), -1});  // "all of this client's"
  Reply good;
  REQUIRE(client.waitForReply(good_seq, 300s, [&](const Response& m) {
    good.ok = m.ok_;
    good.plan = dds::fromMsg(m.plan_, &good.check_errors);
    good.options = parseJson(dds::str(m.plan_.options_), "options");
  }));
  CHECK(planner.rejectedCancels() >= rejected_before + 2);
  CHECK(good.plan.status == PlanStatus::kComplete);
  REQUIRE(good.ok);
  CHECK(good.plan.captures() > 0);
  CHECK(good.plan.length_m <= a.plan.budget.value + 1e-6);
  // The reply carries what plan.json has: the seed path, the model, the counts and the options.
  const auto& seeds = portfolioSeeds();  // the default method is the portfolio
  CHECK(std::find(seeds.begin(), seeds.end(), good.plan.seed) != seeds.end());
  CHECK(good.plan.objective_model == ObjectiveParams{}.model);
  CHECK(good.plan.roi_voxels > 0);
  CHECK(good.plan.evaluations > 0);
  CHECK(good.check_errors.empty());
  CHECK(good.options["prepare"]["graph"]["candidates"]["max_count"] == 300);
}

TEST_CASE("a planner with a site of its own refuses a request's site of another origin, and places one without an origin in its frame",
          "[dds][services][geo]") {
  constexpr dds_domainid_t kDomain = 46;
  const dds::Participant server_side(kDomain);
  services::StatusPublisher status(server_side, "planner");
  services::PlannerOptions options = services::PlannerOptions::localScoring();
  options.site.site_file = std::string(PLAN3D_SOURCE_DIR) + "/deploy/sites/house_delft.json";  // 52.0 N, 4.37 E, 45 m
  options.live = false;
  services::PlannerService planner(server_side, status, options);
  const Running running(planner);
  const dds::Participant client_side(kDomain);
  dds::ServiceClient<Request, Response> client(client_side, dds::topics::kPlanService);
  REQUIRE(client.waitForService(10s));
  // A saved map's request (the planner's frame); the planner has no data folder, which it says
  // only once the site has been taken.
  auto request = [&](const std::string& site) {
    services::PlanRequestOptions a = smallRequest();
    a.map_source = services::MapSource::kFile;
    a.map_file = "site.ot";
    dds::Owned<Request> req;
    services::toRequest(a, req);
    dds_string_free(req->site_);
    req->site_ = dds::dupString(site);
    return call(client, req, 600s);
  };
  const std::string roi = R"("roi": {"polygon_lonlat": [[4.3699, 51.99993], [4.3702, 51.99993], [4.3702, 52.00005]], "floor_m": 0, "ceiling_m": 9})";
  const Reply other = request(R"({"origin": {"latitude_deg": 52.001, "longitude_deg": 4.37, "height_m": 45}, )" + roi + "}");
  CHECK_FALSE(other.ok);
  CHECK(other.error.find("request.site.origin = 52.0010000, 4.3700000, 45.000 m: differs from the planner's site origin "
                         "(52.0000000, 4.3700000, 45.000 m") != std::string::npos);
  const Reply same = request(R"({"origin": {"latitude_deg": 52.0, "longitude_deg": 4.37, "height_m": 45.0004}, )" + roi + "}");
  CHECK(same.error.find("request.map_file = site.ot: this planner has no data folder") != std::string::npos);
  const Reply none = request("{" + roi + "}");  // placed at the planner's origin
  CHECK(none.error.find("request.map_file = site.ot: this planner has no data folder") != std::string::npos);
  const Reply bad = request(R"({"no_fly": [{"polygon_lonlat": [[4.37, 52], [4.3701, 52.0001], [4.3701, 52], [4.37, 52.0001]], "floor_m": 0, "ceiling_m": 9}]})");
  CHECK(bad.error.find("request.site.no_fly[0].footprint") != std::string::npos);
  CHECK(bad.error.find("intersects itself") != std::string::npos);
}

TEST_CASE("two scoring workers give the same observations as the local scorer", "[dds][services]") {
  constexpr dds_domainid_t kDomain = 44;
  PrepareOptions o;
  o.scan.views = 10;
  o.scan.camera = {160, 120, 92};
  // Every information parameter away from its default: the workers must score as the planner does.
  InfoParams& ip = o.graph.scoring;
  ip.incidence_threshold_deg = 30;
  ip.incidence_falloff_per_deg = 1.0 / 20;
  ip.resolution_threshold_px = 5;
  ip.resolution_falloff_per_px = 0.25;
  ip.discount = 2;
  ip.crease_distance_m = 0.4;
  ip.crease_factor = 0.3;
  ip.max_range_m = 45;
  ip.coarse_factor = 2;
  Preparation job(o);

  std::vector<ViewPose> views;
  for (int i = 0; i < 150; ++i) {  // 5 tasks of 32 views
    const double a = 2 * M_PI * i / 150;
    ViewPose v;
    v.position_m = Vec3(22 * std::cos(a), 22 * std::sin(a), 6 + (i % 5));
    v.yaw_rad = a + M_PI;
    v.pitch_rad = -0.3;
    views.push_back(v);
  }
  const std::vector<ViewObservations> local = job.scoring().scorer->scoreAll(views);
  InfoParams default_params;
  default_params.camera = job.scoring().params.camera;
  const std::vector<ViewObservations> defaults =
      RaycastScorer(job.surface(), default_params, job.scoring().mesh.get()).scoreAll(views);

  const dds::Participant coordinator_side(kDomain);
  services::StatusMonitor monitor(coordinator_side);
  services::ScoringCoordinator coordinator(coordinator_side, monitor, /*wait_workers=*/2, 30s);
  const dds::Participant w1_side(kDomain), w2_side(kDomain);
  services::StatusPublisher s1(w1_side, "scoring"), s2(w2_side, "scoring");
  services::ScoringWorker w1(w1_side, s1), w2(w2_side, s2);
  const Running r1(w1), r2(w2);

  ScoringStats stats;
  const std::vector<ViewObservations> remote = coordinator.scorerFor(job)(views, &stats);
  REQUIRE(monitor.alive("scoring", 3s).size() == 2);
  REQUIRE(remote.size() == local.size());
  size_t observed = 0, differs = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    INFO("view " << i);
    REQUIRE(remote[i] == local[i]);
    observed += local[i].voxelCount();
    differs += !(local[i] == defaults[i]);
  }
  CHECK(differs > 100);  // the parameters matter: a worker that ignored them would be caught
  CHECK(observed > 1000);  // the views do see the house
  CHECK(stats.views == views.size());
}

TEST_CASE("forged scoring results and a spoofed worker status are rejected: the coordinator scores as the local scorer",
          "[dds][services][security]") {
  // Another participant on the domain answers every task first, in the real worker's name, with
  // plausible observations (only whose writer it is gives it away). A writer on the worker's own
  // participant (a broken or compromised worker) answers first too, with voxel ids past the
  // surface (which would index past the objective's arrays) or another discount. None of it is
  // taken. Then statuses in the worker's name from the other participant make it contested:
  // nothing goes to it (the views are scored locally), until the spoofing has stopped for 3 s.
  constexpr dds_domainid_t kDomain = 47;
  PrepareOptions o;
  o.scan.views = 10;
  o.scan.camera = {160, 120, 92};
  Preparation job(o);
  std::vector<ViewPose> views;
  for (int i = 0; i < 96; ++i) {  // 3 tasks of 32 views
    const double a = 2 * M_PI * i / 96;
    ViewPose v;
    v.position_m = Vec3(22 * std::cos(a), 22 * std::sin(a), 7);
    v.yaw_rad = a + M_PI;
    v.pitch_rad = -0.3;
    views.push_back(v);
  }
  const std::vector<ViewObservations> local = job.scoring().scorer->scoreAll(views);

  const dds::Participant coordinator_side(kDomain);
  services::StatusMonitor monitor(coordinator_side);
  services::ScoringCoordinator coordinator(coordinator_side, monitor, /*wait_workers=*/1, 30s);
  const dds::Participant worker_side(kDomain);
  services::StatusPublisher worker_status(worker_side, "scoring");
  services::ScoringWorker worker(worker_side, worker_status);
  const Running running(worker);
  REQUIRE(monitor.waitFor("scoring", 1, 30s));

  const dds::Participant forger(kDomain);
  const dds::Topic<plan3d_msgs_msg_dds__ScoringTask_> task_topic(forger, dds::topics::kScoringTasks);
  const dds::Topic<plan3d_msgs_msg_dds__ScoringResult_> result_topic(forger, dds::topics::kScoringResults);
  const dds::Reader<plan3d_msgs_msg_dds__ScoringTask_> tasks(forger, task_topic, dds::Qos(dds::Profile::kWorkQueue));
  const dds::Writer<plan3d_msgs_msg_dds__ScoringResult_> results(forger, result_topic,
                                                                 dds::Qos(dds::Profile::kWorkQueue));
  const dds::Topic<plan3d_msgs_msg_dds__ScoringResult_> worker_result_topic(worker_side, dds::topics::kScoringResults);
  const dds::Writer<plan3d_msgs_msg_dds__ScoringResult_> broken(worker_side, worker_result_topic,
                                                                dds::Qos(dds::Profile::kWorkQueue));
  REQUIRE(results.waitForMatch(1, 10s));
  REQUIRE(broken.waitForMatch(1, 10s));
  std::atomic<bool> stop{false};
  std::atomic<size_t> forged{0};
  const double discount = job.scoring().params.discount;
  std::thread answer([&] {
    while (!stop) {
      tasks.take([&](const plan3d_msgs_msg_dds__ScoringTask_& t, const dds_sample_info_t&) {
        for (int kind = 0; kind < 3; ++kind) {
          const ViewObservations bad = kind == 0   ? ViewObservations({{1, 0.5f}}, {1}, discount)
                                       : kind == 1 ? ViewObservations({{4000000000u, 0.5f}}, {1}, discount)
                                                   : ViewObservations({{1, 0.5f}}, {1}, discount + 1);
          test::writeResultFor(kind == 0 ? results : broken, t, bad);
          ++forged;
        }
      });
      tasks.waitForData(20ms);
    }
  });
  ScoringStats stats;
  const std::vector<ViewObservations> remote = coordinator.scorerFor(job)(views, &stats);
  stop = true;
  answer.join();
  REQUIRE(remote.size() == local.size());
  for (size_t i = 0; i < views.size(); ++i) {
    INFO("view " << i);
    REQUIRE(remote[i] == local[i]);
  }
  CHECK(forged >= 9);  // each task was answered three times
  CHECK(coordinator.rejected() > 0);  // (one that came after the real answer is just late)
  CHECK(stats.views == views.size());

  {
    services::StatusPublisher spoofed(forger, "scoring", worker_status.instance());  // its name, not its participant
    spoofed.publish();
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (monitor.rejected() == 0 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
    CHECK(monitor.rejected() > 0);
    CHECK(monitor.alive("scoring", 3s).empty());  // contested
    CHECK_FALSE(monitor.participantOf(worker_status.instance()).has_value());
    const std::vector<ViewObservations> contested = coordinator.scorerFor(job)(views, nullptr);
    for (size_t i = 0; i < views.size(); ++i) REQUIRE(contested[i] == local[i]);  // scored here
  }
  // The spoofer gone: after 3 s of its silence the name is the worker's again.
  std::this_thread::sleep_for(3500ms);
  CHECK(monitor.alive("scoring", 3s).size() == 1);
  CHECK(monitor.participantOf(worker_status.instance()).has_value());
}

TEST_CASE("bounded work: a full queue and a client with too many requests get busy at once, a costly request is refused",
          "[dds][services][security]") {
  constexpr dds_domainid_t kDomain = 48;
  const dds::Participant server_side(kDomain);
  services::StatusPublisher status(server_side, "planner");
  services::PlannerOptions po = services::PlannerOptions::localScoring();
  po.max_queued = 1;
  po.max_per_client = 2;
  po.max_cost = 1e9;  // smallRequest costs 300 x 120 x 90 x 150 m = 4.9e8
  services::PlannerService planner(server_side, status, po);
  const Running running(planner);
  const dds::Participant a_side(kDomain), b_side(kDomain);
  dds::ServiceClient<Request, Response> a(a_side, dds::topics::kPlanService), b(b_side, dds::topics::kPlanService);
  REQUIRE(a.waitForService(10s));
  REQUIRE(b.waitForService(10s));
  dds::Owned<Request> req;
  services::toRequest(smallRequest(), req);
  auto error = [](dds::ServiceClient<Request, Response>& c, int64_t seq) {
    std::string e = "no reply";
    c.waitForReply(seq, 300s, [&](const Response& r) { e = r.ok_ ? "" : dds::str(r.error_); });
    return e;
  };
  const int64_t a1 = a.send(*req);
  std::this_thread::sleep_for(500ms);  // planned now (it takes seconds)
  const int64_t a2 = a.send(*req);     // waits: the queue holds one
  std::this_thread::sleep_for(200ms);
  const int64_t a3 = a.send(*req);  // a's third at once: busy
  CHECK(error(a, a3).find("busy: this client has 2 requests waiting or planned (--max-per-client 2)") == 0);
  const int64_t b1 = b.send(*req);  // another client, but the queue is full: busy
  CHECK(error(b, b1).find("busy: 1 requests are waiting (--max-queued 1)") == 0);
  services::PlanRequestOptions costly = smallRequest();
  costly.prepare.graph.candidates.max_count = 3000;
  dds::Owned<Request> costly_req;
  services::toRequest(costly, costly_req);
  CHECK(error(b, b.send(*costly_req)).find("request.cost = 4860000000: candidates x pixels x budget") == 0);
  CHECK(error(a, a1).empty());
  CHECK(error(a, a2).empty());
  CHECK(error(b, b.send(*req)).empty());  // served again once the queue has room
}

TEST_CASE("a burst of requests from several clients is answered in full (none is lost to a keep-last history), each refused before the queue",
          "[dds][services]") {
  // The request and reply topics have no key: with ROS 2's keep-last 10, the planner's reader
  // held the last 10 requests of all clients together and each client's reader the last 10
  // replies to anyone, so a burst lost requests and replies (bench/load.sh found it).
  constexpr dds_domainid_t kDomain = 72;
  services::PlannerOptions po = services::PlannerOptions::localScoring();
  po.max_queued = 0;  // a request that reaches the queue is "busy": each refusal below comes before it
  const TempFolder data("plan3d-data");
  po.data_dir = data.path();
  PlannerOn server(kDomain, po);
  // Two clients on one participant (each filters its own replies), one on another.
  const dds::Participant one(kDomain), other(kDomain);
  std::vector<std::unique_ptr<dds::ServiceClient<Request, Response>>> clients;
  for (const dds::Participant* p : {&one, &one, &other})
    clients.push_back(std::make_unique<dds::ServiceClient<Request, Response>>(*p, dds::topics::kPlanService));
  for (auto& c : clients) REQUIRE(c->waitForService(10s));
  constexpr size_t kEach = 12;  // 36 in all: over 10, under dds::kRequestsHeld
  static_assert(3 * kEach <= size_t(dds::kRequestsHeld), "a burst the server holds whole");
  services::PlanRequestOptions bad = smallRequest();
  bad.plan.budget.value = -1;  // refused at once: the burst is only DDS and validation
  dds::Owned<Request> req;
  services::toRequest(bad, req);
  std::vector<std::set<int64_t>> waiting(clients.size());
  for (size_t i = 0; i < clients.size(); ++i)
    for (size_t k = 0; k < kEach; ++k) waiting[i].insert(clients[i]->send(*req));
  // The whole burst is in the planner's reader before it takes any (the margin only makes a
  // lossy history lose for sure; a sound one holds the burst whenever it arrives) ...
  std::this_thread::sleep_for(1s);
  const Running running(server.planner);
  // ... and all its replies are in each client's reader before that client takes any.
  std::this_thread::sleep_for(2s);
  for (size_t i = 0; i < clients.size(); ++i) {
    INFO("client " << i);
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (!waiting[i].empty() && std::chrono::steady_clock::now() < deadline)
      clients[i]->takeReplies(200ms, [&](const Response& r) {
        CHECK(r.guid_ == clients[i]->guid());
        CHECK_FALSE(r.ok_);
        CHECK(dds::str(r.error_).find("request.budget") != std::string::npos);
        waiting[i].erase(r.seq_);
      });
    CHECK(waiting[i].empty());
  }
  // A scene the planner cannot load is refused before the queue too: at once, and taking no
  // place a real request could have.
  for (const std::string scene : {"builtin:castle", "../outside.obj"}) {
    INFO(scene);
    services::PlanRequestOptions a = smallRequest();
    a.prepare.site.scene = scene;
    dds::Owned<Request> named;
    services::toRequest(a, named);
    const Reply r = call(*clients[0], named, 60s);
    CHECK_FALSE(r.ok);
    CHECK(r.error.find("request.scene = " + scene + ": ") == 0);
  }
}

TEST_CASE("a reader taken in batches of different sizes gives every sample once and in order", "[dds][services]") {
  // Cyclone lends each take a pointer per sample of the largest take so far: a small take after
  // a large one wrote past the end of the pointer buffer (found as a crash by the burst case).
  constexpr dds_domainid_t kDomain = 73;  // a topic of its own, beside that domain's planner case
  const dds::Participant p(kDomain);
  const dds::Topic<plan3d_msgs_msg_dds__Cancel_> topic(p, "rt/plan3d_test/batches");
  const dds::Writer<plan3d_msgs_msg_dds__Cancel_> w(p, topic, dds::Qos());
  const dds::Reader<plan3d_msgs_msg_dds__Cancel_> r(p, topic, dds::Qos().keepAll(0));
  REQUIRE(w.waitForMatch(1, 10s));
  constexpr int64_t kSamples = 300;
  for (int64_t i = 0; i < kSamples; ++i) w.write(plan3d_msgs_msg_dds__Cancel_{7, i});
  int64_t next = 0;
  const size_t sizes[] = {64, 1, 16, 2, 64, 3};
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  for (size_t k = 0; next < kSamples && std::chrono::steady_clock::now() < deadline; ++k) {
    r.waitForData(100ms);
    r.take([&](const plan3d_msgs_msg_dds__Cancel_& c, const dds_sample_info_t&) { CHECK(c.seq_ == next++); },
           sizes[k % std::size(sizes)]);
  }
  CHECK(next == kSamples);
}

TEST_CASE("a queued request whose client has left is not planned", "[dds][services]") {
  constexpr dds_domainid_t kDomain = 73;
  PlannerOn server(kDomain);
  services::PlannerService& planner = server.planner;
  const Running running(planner);
  const dds::Participant stays(kDomain);
  dds::ServiceClient<Request, Response> a(stays, dds::topics::kPlanService);
  REQUIRE(a.waitForService(10s));
  dds::Owned<Request> req;
  services::toRequest(smallRequest(), req);
  const int64_t first = a.send(*req);  // planned while the other client comes and goes (seconds)
  {
    const dds::Participant leaves(kDomain);
    dds::ServiceClient<Request, Response> b(leaves, dds::topics::kPlanService);
    REQUIRE(b.waitForService(10s));
    b.send(*req);
    std::this_thread::sleep_for(1s);  // taken into the queue (validation takes milliseconds)
  }  // its participant deleted: discovery tells the planner at once
  bool ok = false;
  REQUIRE(a.waitForReply(first, 300s, [&](const Response& r) { ok = r.ok_; }));
  CHECK(ok);
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (planner.abandonedRequests() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  CHECK(planner.abandonedRequests() == 1);
  // The planner serves on.
  const int64_t second = a.send(*req);
  REQUIRE(a.waitForReply(second, 300s, [&](const Response& r) { ok = r.ok_; }));
  CHECK(ok);
  CHECK(planner.abandonedRequests() == 1);
}

TEST_CASE("the mapping service's incremental updates rebuild its map exactly", "[dds][services]") {
  constexpr dds_domainid_t kDomain = 45;
  const Job job = loadJob(SiteOptions());
  ScanOptions so;
  so.views = 6;
  so.camera = {80, 60, 46};
  const InitialScan scan = runInitialScan(job, so);

  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  services::MappingOptions mo;
  mo.publish_period_s = 0;  // an update after every image
  services::MappingService mapping(service_side, status, mo);
  const Running running(mapping);

  const dds::Participant p(kDomain);
  const dds::Topic<sensor_msgs_msg_dds__Image_> image_topic(p, dds::topics::kDepthImage);
  const dds::Topic<sensor_msgs_msg_dds__CameraInfo_> info_topic(p, dds::topics::kDepthCameraInfo);
  const dds::Topic<geometry_msgs_msg_dds__PoseStamped_> pose_topic(p, dds::topics::kDepthPose);
  const dds::Topic<plan3d_msgs_msg_dds__OccupancyUpdate_> update_topic(p, dds::topics::kOccupancyUpdates);
  const dds::Writer<sensor_msgs_msg_dds__Image_> images(p, image_topic, dds::Qos());
  const dds::Writer<sensor_msgs_msg_dds__CameraInfo_> infos(p, info_topic, dds::Qos());
  const dds::Writer<geometry_msgs_msg_dds__PoseStamped_> poses(p, pose_topic, dds::Qos());
  const dds::Reader<plan3d_msgs_msg_dds__OccupancyUpdate_> updates(p, update_topic, dds::Qos().history(1000));
  REQUIRE(images.waitForMatch(1, 10s));
  REQUIRE(infos.waitForMatch(1, 10s));
  REQUIRE(poses.waitForMatch(1, 10s));
  REQUIRE(updates.waitForMatch(1, 10s));

  std::map<uint64_t, VoxelState> rebuilt;
  uint32_t scans = 0, last_sequence = 0;
  auto drain = [&] {
    updates.take([&](const plan3d_msgs_msg_dds__OccupancyUpdate_& u, const dds_sample_info_t&) {
      if (last_sequence) CHECK(u.sequence_ == last_sequence + 1);  // none lost once matched
      last_sequence = u.sequence_;
      scans = u.scans_;
      const size_t n = VoxelChangeSet::decode(u.runs_._buffer, u.runs_._length, "runs",
                                              [&](const octomap::OcTreeKey& k, VoxelState s) {
                                                rebuilt[VoxelChangeSet::index(k)] = s;
                                              });
      CHECK(n == u.voxels_);
    });
  };
  for (size_t i = 0; i < scan.images.size(); ++i) {
    dds::Owned<sensor_msgs_msg_dds__Image_> im;
    dds::Owned<sensor_msgs_msg_dds__CameraInfo_> info;
    dds::Owned<geometry_msgs_msg_dds__PoseStamped_> pose;
    dds::toMsgs(scan.images[i], &*im, &*info, &*pose);
    for (auto* h : {&im->header_, &info->header_, &pose->header_}) h->stamp_ = {static_cast<int32_t>(i + 1), 0};
    images.write(*im);
    infos.write(*info);
    poses.write(*pose);
  }
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (scans < scan.images.size() && std::chrono::steady_clock::now() < deadline) {
    updates.waitForData(1s);
    drain();
  }
  REQUIRE(scans == scan.images.size());

  // The same images integrated here, in the same order: every known voxel, with its state.
  OccupancyMap local{MapParams()};
  for (const PosedDepth& im : scan.images) local.integrate(im);
  uint64_t known = 0;
  const int depth = static_cast<int>(local.tree().getTreeDepth());
  for (auto it = local.tree().begin_leafs(), end = local.tree().end_leafs(); it != end; ++it)
    known += uint64_t(1) << (3 * (depth - static_cast<int>(it.getDepth())));
  CHECK(rebuilt.size() == known);
  size_t wrong = 0, occupied = 0;
  for (const auto& [index, state] : rebuilt) {
    wrong += local.state(VoxelChangeSet::key(index)) != state;
    occupied += state == VoxelState::kOccupied;
  }
  CHECK(wrong == 0);
  CHECK(occupied > 100);
}

TEST_CASE("a graph request may name no file of the graph service's machine but its own: refused, naming the field, "
          "and the service keeps serving",
          "[dds][services]") {
  GraphServiceOn service(74);  // a domain distinct from the other DDS tests'
  GraphServiceOn::Client client(service.client_side, dds::topics::kGraphService);
  REQUIRE(client.waitForService(10s));
  auto ask = [&](const services::GraphSettings& s) {
    dds::Owned<GraphRequest> req;
    req->params_ = dds::dupString(s.key());
    req->map_sequence_ = 0;
    const int64_t seq = client.send(*req);
    std::string error = "(no reply)";
    bool ok = true;
    REQUIRE(client.waitForReply(seq, 60s, [&](const GraphResponse& r) {
      ok = r.ok_;
      error = dds::str(r.error_);
    }));
    CHECK_FALSE(ok);
    return error;
  };
  const services::GraphSettings& own = service.own;
  struct Forged {
    const char* what;
    std::function<void(services::GraphSettings&)> change;
    const char* field;
  };
  const std::vector<Forged> forged = {
      {"a scene mesh", [](auto& s) { s.site.scene = "/etc/passwd"; }, "request.params.site.scene = /etc/passwd"},
      {"a site file", [](auto& s) { s.site.site_file = "/etc/hostname"; },
       "request.params.site.site_file = /etc/hostname"},
      {"an OGR source over the network", [](auto& s) { s.site.site_file = "/vsicurl/http://127.0.0.1:9/site.geojson"; },
       "request.params.site.site_file = /vsicurl/"},
      {"a CRS definition file", [](auto& s) { s.site.scene_crs = "/etc/passwd"; },
       "request.params.site.scene_crs = /etc/passwd"},
      {"a normals mesh", [](auto& s) { s.graph.normals = "/etc/passwd"; }, "request.params.graph.normals = /etc/passwd"},
  };
  for (const Forged& f : forged) {
    INFO(f.what);
    services::GraphSettings s = own;
    f.change(s);
    const std::string error = ask(s);
    CHECK_THAT(error, Catch::Contains(f.field));
    CHECK_THAT(error, Catch::Contains("other than its own"));
  }
  // Work beyond what a planner may ask for is refused before any is done.
  const std::vector<Forged> costly = {
      {"huge candidate count", [](auto& s) { s.graph.candidates.max_count = 500000; },
       "request.params.graph.candidates.max_count = 500000: at most 100000"},
      {"beyond any graph's", [](auto& s) { s.graph.candidates.max_count = 2000000; },
       "request.params.graph.candidates.max_count = 2000000: must be within"},
      {"huge camera", [](auto& s) { s.camera = CameraSettings{5000, 5000, 2500}; },
       "request.params.camera = 5000x5000"},
      {"NaN focal length", [](auto& s) { s.camera.focal_px = std::numeric_limits<double>::quiet_NaN(); },
       "request.params.camera.focal"},
      {"a site of many vertices", [](auto& s) {
         Json ring = Json::array();
         for (int i = 0; i < 20000; ++i) ring.push_back({4.37 + 1e-6 * i, 52.0 + 1e-6 * (i % 7)});
         s.site.inline_site = {{"roi", {{"polygon_lonlat", ring}, {"floor_m", 0}, {"ceiling_m", 10}}}};
       },
       "request.params.site.inline_site.roi.polygon_lonlat = 20000 vertices"},
  };
  for (const Forged& f : costly) {
    INFO(f.what);
    services::GraphSettings s = own;
    f.change(s);
    CHECK_THAT(ask(s), Catch::Contains(f.field));
  }
  {
    dds::Owned<GraphRequest> req;
    req->params_ = dds::dupString(std::string(2 << 20, ' '));
    const int64_t seq = client.send(*req);
    std::string error;
    REQUIRE(client.waitForReply(seq, 60s, [&](const GraphResponse& r) { error = dds::str(r.error_); }));
    CHECK_THAT(error, Catch::Contains("request.params = 2097152 bytes: at most 1 MiB"));
  }
  // What names no file passes that check; here it then waits for a map that never comes, and
  // the reply says so (the service is still serving after the forged requests).
  services::GraphSettings builtin = own;
  builtin.site.scene = "builtin:street";
  builtin.graph.normals = "initial-scan";
  services::GraphSettings epsg = own;
  epsg.site.scene_crs = "EPSG:28992";
  CHECK_NOTHROW(epsg.checkFilesAgainst(own, "request.params"));
  epsg.site.scene_crs = "EPSG:28992/../../etc/passwd";
  CHECK_THROWS_WITH(epsg.checkFilesAgainst(own, "request.params"), Catch::Contains("request.params.site.scene_crs"));
  const std::string error = ask(builtin);
  CHECK_THAT(error, !Catch::Contains("other than its own"));
  CHECK_THAT(error, Catch::Contains("request.map_sequence"));
}

TEST_CASE("a graph request waiting for its map update does not stall the graph service: others are answered "
          "meanwhile, and the waiting ones are bounded",
          "[dds][services]") {
  GraphServiceOn service(75);  // a domain distinct from the other DDS tests'
  GraphServiceOn::Client waiter(service.client_side, dds::topics::kGraphService);
  GraphServiceOn::Client other(service.client_side, dds::topics::kGraphService);
  REQUIRE(waiter.waitForService(10s));
  REQUIRE(other.waitForService(10s));
  const services::GraphSettings& own = service.own;
  auto send = [](GraphServiceOn::Client& c, const std::string& params, uint32_t sequence) {
    dds::Owned<GraphRequest> req;
    req->params_ = dds::dupString(params);
    req->map_sequence_ = sequence;
    return c.send(*req);
  };
  // Valid, for a map update that never comes (no mapping service here): it waits.
  const int64_t waiting = send(waiter, own.key(), 5);
  // Sent after it, answered before it: a bad request is refused while the first still waits.
  services::GraphSettings bad = own;
  bad.site.scene = "/etc/passwd";
  std::string bad_error;
  const int64_t refused = send(other, bad.key(), 0);
  REQUIRE(other.waitForReply(refused, 60s, [&](const GraphResponse& r) { bad_error = dds::str(r.error_); }));
  CHECK_THAT(bad_error, Catch::Contains("request.params.site.scene = /etc/passwd"));
  bool answered_early = false;
  waiter.waitForReply(waiting, 0ms, [&](const GraphResponse&) { answered_early = true; });
  CHECK_FALSE(answered_early);
  // At most 16 wait: with the first, 15 more fit, the next is refused at once, naming the count.
  for (int i = 0; i < 15; ++i) send(other, own.key(), 5);
  std::string full_error;
  const int64_t one_too_many = send(other, own.key(), 5);
  REQUIRE(other.waitForReply(one_too_many, 60s, [&](const GraphResponse& r) { full_error = dds::str(r.error_); }));
  CHECK_THAT(full_error, Catch::Contains("request.map_sequence = 5") && Catch::Contains("16 requests already wait"));
  // The first is refused when its wait is over, naming the field.
  std::string late_error;
  bool ok = true;
  REQUIRE(waiter.waitForReply(waiting, 60s, [&](const GraphResponse& r) {
    ok = r.ok_;
    late_error = dds::str(r.error_);
  }));
  CHECK_FALSE(ok);
  CHECK_THAT(late_error, Catch::Contains("request.map_sequence = 5: the graph service's map has not reached this update"));
}

TEST_CASE("a scoring worker refuses a task of more views than a planner sends, naming the field and the count",
          "[dds][services][security]") {
  // A planner sends at most ScoringCoordinator::kTaskViews views per task; a bigger task in a
  // worker's name (from anyone on the domain) is refused before any view is read or scored.
  constexpr dds_domainid_t kDomain = 68;
  const dds::Participant worker_side(kDomain);
  services::StatusPublisher worker_status(worker_side, "scoring");
  services::ScoringWorker worker(worker_side, worker_status);
  const Running running(worker);

  const dds::Participant sender(kDomain);
  const dds::Topic<plan3d_msgs_msg_dds__ScoringTask_> task_topic(sender, dds::topics::kScoringTasks);
  const dds::Writer<plan3d_msgs_msg_dds__ScoringTask_> tasks(sender, task_topic, dds::Qos(dds::Profile::kWorkQueue));
  const dds::Topic<test::StatusMsg> status_topic(sender, dds::topics::kStatus);
  const dds::Reader<test::StatusMsg> statuses(sender, status_topic, dds::Qos());
  REQUIRE(tasks.waitForMatch(1, 10s));
  REQUIRE(statuses.waitForMatch(1, 10s));
  const auto too_many = static_cast<uint32_t>(services::ScoringCoordinator::kTaskViews + 1);
  dds::Owned<plan3d_msgs_msg_dds__ScoringTask_> t;
  t->job_ = 7;
  t->task_ = 0;
  t->first_ = 0;
  t->worker_ = dds::dupString(worker_status.instance());
  dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__ViewPose_, plan3d_msgs_msg_dds__ViewPose_>(t->views_, too_many);
  for (uint32_t i = 0; i < too_many; ++i) dds::toMsg(ViewPose{{1.0 * i, 0, 10}, 0, -0.5}, &t->views_._buffer[i]);
  tasks.write(*t);
  const std::string error = test::statusError(statuses, "scoring_task.views");
  INFO(error);
  CHECK(error.find("scoring_task.views") != std::string::npos);
  CHECK(error.find(toText(too_many) + " views") != std::string::npos);
  CHECK(error.find("at most " + toText(services::ScoringCoordinator::kTaskViews)) != std::string::npos);
}

TEST_CASE("the wait for scoring workers ends when its request is cancelled, and the job stops", "[dds][services]") {
  // A planner told to wait for workers that never come: the request's cancel must end the wait
  // (before, only the 10-minute timeout did), and the job must stop, not score locally.
  constexpr dds_domainid_t kDomain = 186;
  const dds::Participant p(kDomain);
  services::StatusMonitor monitor(p);
  std::atomic<bool> cancel{false};
  StopToken stop;
  stop.cancel = &cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(300ms);
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_FALSE(monitor.waitFor("scoring", 1, 600s, stop));
  canceller.join();
  // Generous: a wait that ignored the cancel would take the whole 600 s.
  CHECK(std::chrono::steady_clock::now() - t0 < 60s);

  PrepareOptions o;
  o.scan.views = 4;
  o.scan.camera = {80, 60, 46};
  o.graph.candidates.max_count = 50;
  Preparation job(o);
  job.setStop(stop);  // already cancelled
  services::ScoringCoordinator coordinator(p, monitor, /*wait_workers=*/1, 600s);
  std::vector<ViewPose> views(3);
  for (size_t i = 0; i < views.size(); ++i) views[i].position_m = Vec3(20, 0, 5 + double(i));
  CHECK_THROWS_AS(coordinator.scorerFor(job)(views, nullptr), Stopped);
}
