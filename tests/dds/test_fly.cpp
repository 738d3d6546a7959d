// plan3d fly, the simulated drone, against the real mapping service: separate processes on
// loopback (CYCLONEDDS_URI = deploy/cyclonedds/loopback.xml, set by CTest), each test case on
// its own ROS_DOMAIN_ID. fly waits for the service's readers (DDS matching) and for its reports.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mapping/occupancy_map.hpp"
#include "pipeline/job.hpp"
#include "process.hpp"
#include "scene/scene.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/types.hpp"
#include "services/mapping.hpp"

using namespace plan3d;
using namespace plan3d::test;

namespace {

std::vector<std::string> circle(int views) {
  return {"--scene", "builtin:house", "--pattern", "circle", "--views", std::to_string(views)};
}
const std::vector<std::string> kPattern = circle(8);
const std::vector<std::string> kCamera = {"--width", "160", "--height", "120", "--focal", "92"};

/// Known voxels (of any state) under the leaves of a tree.
size_t knownVoxels(const ObservedOcTree& t) {
  size_t n = 0;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    const size_t side = size_t(1) << (t.getTreeDepth() - it.getDepth());
    n += side * side * side;
  }
  return n;
}

/// Every voxel below `node` (at `depth`) is known and in `state`.
bool allIn(const OccupancyMap& m, const ObservedNode* node, unsigned depth, VoxelState state) {
  const ObservedOcTree& t = m.tree();
  if (!t.nodeHasChildren(node)) return m.classify(*node) == state;
  if (depth >= t.getTreeDepth()) return false;
  for (unsigned c = 0; c < 8; ++c) {
    if (!t.nodeChildExists(node, c) || !allIn(m, t.getNodeChild(node, c), depth + 1, state)) return false;
  }
  return true;
}

struct VoxelDiff {
  size_t leaves = 0;      ///< leaves of the first map compared
  size_t differ = 0;      ///< of those, leaves whose voxels are not all in the same state in the second
  size_t off_ground = 0;  ///< of those, leaves away from the ground layer (|z| >= one voxel)
  size_t known_first = 0, known_second = 0;
};

/// Looks up every leaf of `a` in `b`: all its voxels known in `b` and in the same state, whatever
/// either tree pruned. With equal known-voxel counts and no difference, the maps are equal.
VoxelDiff compareVoxels(const OccupancyMap& a, const OccupancyMap& b) {
  REQUIRE(a.resolution() == b.resolution());
  VoxelDiff d;
  for (auto it = a.tree().begin_leafs(); it != a.tree().end_leafs(); ++it, ++d.leaves) {
    const VoxelState sa = a.classify(*it);
    const unsigned depth = it.getDepth();
    const ObservedNode* nb = b.tree().search(it.getKey(), depth);
    bool same = nb != nullptr;
    if (same) {
      // search() stops at a leaf above `depth` (b pruned more) or gives b's node at `depth`.
      same = b.tree().nodeHasChildren(nb) ? allIn(b, nb, depth, sa) : b.classify(*nb) == sa;
    }
    if (same) continue;
    const octomap::point3d c = it.getCoordinate();
    const bool ground = std::abs(c.z()) < a.resolution() && depth == a.tree().getTreeDepth();
    d.off_ground += !ground;
    if (d.differ++ < 5)
      UNSCOPED_INFO("voxel at " << c.x() << "," << c.y() << "," << c.z() << " (depth " << depth
                                << "): " << toString(sa) << " in one map, " << (nb ? "not so" : "unknown")
                                << " in the other");
  }
  d.known_first = knownVoxels(a.tree());
  d.known_second = knownVoxels(b.tree());
  return d;
}

/// Every voxel known in `a` is in `b` in the same state, and `b` knows no more: equal maps.
void requireEqual(const OccupancyMap& a, const OccupancyMap& b) {
  const VoxelDiff d = compareVoxels(a, b);
  CHECK(d.leaves > 1000);
  REQUIRE(d.differ == 0);
  REQUIRE(d.known_first == d.known_second);
}

/// What the mapping service integrates of an image: the image after its trip through the three
/// messages (the pose as a quaternion, as geometry_msgs/PoseStamped carries it).
PosedDepth throughTheWire(const PosedDepth& image) {
  dds::Owned<sensor_msgs_msg_dds__Image_> im;
  dds::Owned<sensor_msgs_msg_dds__CameraInfo_> info;
  dds::Owned<geometry_msgs_msg_dds__PoseStamped_> pose;
  dds::toMsgs(image, &*im, &*info, &*pose);
  return dds::fromMsgs(*im, *info, *pose, services::MappingOptions{}.max_image_pixels);
}

}  // namespace

TEST_CASE(
    "fly publishes what plan3d map integrates: the mapping service's map equals the offline one voxel by "
    "voxel",
    "[dds][processes][fly]") {
  const fs::path d = workDir("fly_pattern", 61);
  // --publish-period 0: an update after every image, before any map that holds it, so the map
  // stamped at or after the update that reported the last image holds the whole flight.
  Process mapping({"serve", "mapping", "--max-range", "120", "--publish-period", "0"}, d / "mapping.log");
  const std::string out =
      run(with(with({"fly"}, kPattern), with(kCamera, {"--rate-hz", "0", "--wait-integrated", "120", "--json",
                                                       (d / "fly.json").string()})),
          d / "fly.log", 300);
  const Json fly = readJson(d / "fly.json");
  CHECK(fly.at("images") == 8);
  CHECK(fly.at("integrated") == 8);
  CHECK(fly.at("scans_before") == 0);  // a fresh service
  CHECK(fly.at("scans_after") == 8);
  CHECK(out.find("image 8/8") != std::string::npos);
  // The latched map may still be one from before the last image: wait for the one after it.
  char since[64];
  std::snprintf(since, sizeof(since), "%.17g", fly.at("integrated_stamp_s").get<double>());
  run({"echo", "octomap", "--timeout", "60", "--since", since, "--save", (d / "live.ot").string()},
      d / "echo.log");
  CHECK(mapping.running());

  run(with(with({"map"}, kPattern), with(kCamera, {"--unbounded-map", "--max-range", "120", "--resolution",
                                                   "0.2", "--out", (d / "offline.ot").string()})),
      d / "map.log");
  const OccupancyMap live = OccupancyMap::load((d / "live.ot").string());
  const OccupancyMap offline = OccupancyMap::load((d / "offline.ot").string());

  // Exactly the map of plan3d map's images, each through the wire as the service received it.
  ScanOptions scan;
  scan.pattern = "circle";
  scan.views = 8;
  scan.camera = {160, 120, 92};
  const InitialScan flown = runInitialScan(loadJob(SiteOptions{}), scan);
  REQUIRE(flown.images.size() == 8);
  OccupancyMap wire(MapParams{});  // 0.2 m, 120 m range, unbounded: the service's defaults
  for (const PosedDepth& im : flown.images) wire.integrate(throughTheWire(im));
  {
    INFO("the mapping service's map vs plan3d map's images through the wire");
    requireEqual(live, wire);
  }
  {
    // The pose's quaternion rounds the camera's rotation by ~1e-16: the depth images are the
    // same bits, but where a ray ends within ~1e-15 m of a voxel boundary, its last step can
    // differ. The ground plane lies on the z = 0 boundary: a few voxels of the ground layer.
    INFO("the mapping service's map vs plan3d map's");
    const VoxelDiff diff = compareVoxels(live, offline);
    CHECK(diff.leaves > 1000);
    CHECK(diff.off_ground == 0);
    CHECK(diff.differ <= 20);
    CHECK(std::abs(double(diff.known_first) - double(diff.known_second)) <= 20);
    WARN("live vs plan3d map: " << diff.differ << " of " << diff.leaves << " leaves differ ("
                                << diff.off_ground << " off the ground layer); " << diff.known_first << " vs "
                                << diff.known_second << " known voxels");
  }

  const Region roi = loadScene("builtin:house").roi;  // above the ground layer
  const VoxelCounts a = live.counts(roi), b = offline.counts(roi), c = wire.counts(roi);
  CHECK(a.free == b.free);
  CHECK(a.occupied == b.occupied);
  CHECK(a.unknown == b.unknown);
  CHECK(a.free == c.free);
  CHECK(a.occupied == c.occupied);
  CHECK(b.occupied > 100);
  CHECK(b.free > 1000);
}

TEST_CASE(
    "fly of a plan: the mapping service integrates one image per capture and matching view, noise and all",
    "[dds][processes][fly]") {
  const fs::path d = workDir("fly_plan", 62);
  const std::vector<std::string> camera = {"--width", "120", "--height", "90", "--focal", "69"};
  run(with({"plan", "--views", "6", "--candidates", "300", "--budget-m", "120", "--out",
            (d / "p.json").string()},
           camera),
      d / "plan.log");
  const Json plan = readJson(d / "p.json");
  size_t images = 0;
  for (const Json& v : plan.at("viewpoints")) images += v.at("type") != "home";
  REQUIRE(images > 1);

  Process mapping({"serve", "mapping"}, d / "mapping.log");
  run(with(with({"fly", "--scene", "builtin:house", "--plan", (d / "p.json").string()}, camera),
           {"--rate-hz", "0", "--wait-integrated", "120", "--depth-noise", "1e-3", "--pose-noise-m", "0.05",
            "--pose-noise-deg", "0.5", "--noise-seed", "7", "--json", (d / "fly.json").string()}),
      d / "fly.log", 300);
  const Json fly = readJson(d / "fly.json");
  CHECK(fly.at("images") == images);
  CHECK(fly.at("integrated") == images);
  CHECK(fly.at("scans_before") == 0);
  CHECK(fly.at("scans_after") == images);
  // The service's own count: one integration per image, none dropped (its status, 1 Hz).
  run({"echo", "status", "--timeout", "30", "--json", (d / "status.json").string()}, d / "status.log");
  const Json status = readJson(d / "status.json");
  CHECK(status.at("service") == "mapping");
  CHECK(status.at("handled") == images);
  CHECK(status.at("last_error") == "");
  CHECK(mapping.running());
}

TEST_CASE("fly keeps its rate and flight clock, and without a mapping service (its tagged readers, in one participant) fails within its match timeout",
          "[dds][processes][fly]") {
  const fs::path d = workDir("fly_rate", 63);
  {
    INFO("no mapping service");
    Process fly(with(with({"fly"}, circle(2)), {"--match-timeout", "2"}), d / "alone.log");
    REQUIRE(fly.waitExit(std::chrono::seconds(60)));
    CHECK(fly.exitCode() != 0);
    CHECK(fly.output().find("no mapping service reading rt/plan3d/depth/image, rt/plan3d/depth/camera_info, rt/plan3d/depth/pose within 2 s") != std::string::npos);
  }
  {
    // Readers of all three topics that are not a mapping service's (no USER_DATA plan3d=mapping),
    // then a mapping service's split over two participants: neither is one to send to.
    const std::string tag = std::string(dds::topics::kUserDataRoleKey) + "=" + dds::topics::kMappingRole + ";";
    const dds::Participant a, b;
    const dds::Topic<sensor_msgs_msg_dds__Image_> image_topic(a, dds::topics::kDepthImage);
    const dds::Topic<sensor_msgs_msg_dds__CameraInfo_> info_topic(a, dds::topics::kDepthCameraInfo);
    const dds::Topic<geometry_msgs_msg_dds__PoseStamped_> pose_topic(a, dds::topics::kDepthPose);
    const dds::Topic<geometry_msgs_msg_dds__PoseStamped_> pose_topic_b(b, dds::topics::kDepthPose);
    {
      INFO("untagged readers");
      const dds::Reader<sensor_msgs_msg_dds__Image_> images(a, image_topic, dds::Qos());
      const dds::Reader<sensor_msgs_msg_dds__CameraInfo_> infos(a, info_topic, dds::Qos());
      const dds::Reader<geometry_msgs_msg_dds__PoseStamped_> poses(a, pose_topic, dds::Qos());
      Process fly(with(with({"fly"}, circle(2)), {"--match-timeout", "2"}), d / "untagged.log");
      REQUIRE(fly.waitExit(std::chrono::seconds(60)));
      CHECK(fly.exitCode() != 0);
      CHECK(fly.output().find("no mapping service reading rt/plan3d/depth/image, rt/plan3d/depth/camera_info, "
                              "rt/plan3d/depth/pose within 2 s") != std::string::npos);
    }
    {
      INFO("a mapping service's readers in two participants");
      const dds::Reader<sensor_msgs_msg_dds__Image_> images(a, image_topic, dds::Qos().userData(tag));
      const dds::Reader<sensor_msgs_msg_dds__CameraInfo_> infos(a, info_topic, dds::Qos().userData(tag));
      const dds::Reader<geometry_msgs_msg_dds__PoseStamped_> poses(b, pose_topic_b, dds::Qos().userData(tag));
      Process fly(with(with({"fly"}, circle(2)), {"--match-timeout", "2"}), d / "split.log");
      REQUIRE(fly.waitExit(std::chrono::seconds(60)));
      CHECK(fly.exitCode() != 0);
      CHECK(fly.output().find("no mapping service reading all of its topics in one participant within 2 s") !=
            std::string::npos);
    }
  }
  Process mapping({"serve", "mapping"}, d / "mapping.log");
  run(with(with({"fly"}, circle(4)),
           with(kCamera, {"--rate-hz", "4", "--wait-integrated", "60", "--json", (d / "fly.json").string()})),
      d / "fly.log", 300);
  const Json fly = readJson(d / "fly.json");
  CHECK(fly.at("images") == 4);
  CHECK(fly.at("integrated") == 4);
  CHECK(fly.at("period_s").get<double>() == Approx(0.25));
  // Four images at 4 Hz: the last 0.75 s after the first (and not much later on an idle machine).
  CHECK(fly.at("publish_s").get<double>() >= 0.74);
  CHECK(fly.at("publish_s").get<double>() < 30);
}

namespace {

// The whole loop over DDS, as a ground station runs it, with no service given the mesh: `plan3d up
// --site`, the simulated drone's initial flight, a live plan, its flight, a re-plan from the
// drone's position with the remaining budget and the flown views, and its flight.
void liveLoop(const std::string& scene, int domain) {
  const fs::path d = workDir("loop_" + scene, domain);
  // Small images keep the test fast, but each ray must still clear the space it crosses: at
  // 120 x 90 px the rays of the courtyard's wider circle are ~0.5 m apart at the far wall, more than
  // a 0.2 m voxel, and leave no drone-sized box known free (no candidate). 240 x 180 clears it.
  const std::vector<std::string> camera =
      scene == "house" ? std::vector<std::string>{"--width", "120", "--height", "90", "--focal", "69"}
                       : std::vector<std::string>{"--width", "240", "--height", "180", "--focal", "138"};
  // The graph settings of `up`'s graph service: a request with them can plan on its graphs.
  const std::vector<std::string> graph = {"--candidates", "200", "--min-candidates", "100"};
  const std::vector<std::string> request = with(graph, {"--wait-service", "60", "--timeout", "600"});
  Process up(with(with({"up", "--site", std::string(PLAN3D_SOURCE_DIR) + "/deploy/sites/builtin_" + scene + ".json",
              // Its graphs are built on request only: on two cores a build on every map change
              // mid-flight takes the cores the mapping service needs (tests/dds/test_processes.cpp
              // covers the graph built on change and reused).
              "--publish-period", "0.2", "--map-period", "1", "--live-quiet", "0.6", "--rebuild-quiet", "3000"},
                       graph),
                  camera),
             d / "up.log");
  const std::string s = "builtin:" + scene;
  // Each step's failure message holds up's log too.
  auto step = [&](const std::vector<std::string>& args, const fs::path& log, int timeout_s) {
    return run(args, log, timeout_s, {}, {&up});
  };
  step(with(with({"fly", "--scene", s, "--pattern", "circle", "--views", "10", "--rate-hz", "0", "--wait-integrated",
                 "300"},
                camera),
           {"--json", (d / "fly0.json").string()}),
      d / "fly0.log", 400);
  // The courtyard's images are 4x larger: shorter flights keep the test's time near the house's.
  const std::string budget1 = scene == "house" ? "150" : "100", budget2 = scene == "house" ? "100" : "60";
  step(with(with(with({"call", "plan", "--map", "live", "--budget", budget1}, request), camera),
           {"--out", (d / "p1.json").string()}),
      d / "call1.log", 700);
  const Json p1 = readJson(d / "p1.json");
  CHECK(p1.at("check").at("ok") == true);
  CHECK(p1.at("map").at("source") == "live");
  // The planner waits until the map is quiet: every image the drone sent is in it.
  CHECK(p1.at("map").at("scans").get<size_t>() == 10);
  // Planned on the graph service's graph of that map update, not built again.
  CHECK(p1.at("map").at("graph_source").get<std::string>().rfind("graph service (map update " +
                                                                  std::to_string(p1.at("map").at("sequence").get<size_t>()), 0) == 0);
  REQUIRE(p1.at("captures").get<size_t>() > 0);
  CHECK(p1.at("map").at("roi_voxels").at("occupied").get<size_t>() > 0);
  step(with(with({"fly", "--scene", s, "--plan", (d / "p1.json").string(), "--rate-hz", "0", "--wait-integrated", "800"},
                camera),
           {"--json", (d / "fly1.json").string()}),
      d / "fly1.log", 900);
  const size_t flown1 = readJson(d / "fly1.json").at("images").get<size_t>();
  step(with(with(with({"call", "plan", "--map", "live", "--flown", (d / "p1.json").string(), "--budget", budget2}, request),
                camera),
           {"--out", (d / "p2.json").string()}),
      d / "call2.log", 700);
  const Json p2 = readJson(d / "p2.json");
  CHECK(p2.at("check").at("ok") == true);
  // The first plan's images are in the map.
  CHECK(p2.at("map").at("scans").get<size_t>() == 10 + flown1);
  CHECK(p2.at("map").at("graph_source").get<std::string>().rfind("graph service", 0) == 0);
  CHECK(p2.at("length_m").get<double>() <= std::stod(budget2) + 1e-6);
  // It starts where the first flight ended.
  const Json& end1 = p1.at("viewpoints").back().at("position");
  const Json& start2 = p2.at("viewpoints").front();
  CHECK(start2.at("type") == "home");
  for (int k = 0; k < 3; ++k) CHECK(start2.at("position")[k].get<double>() == Approx(end1[k].get<double>()).margin(1e-9));
  step(with(with({"fly", "--scene", s, "--plan", (d / "p2.json").string(), "--rate-hz", "0", "--wait-integrated", "800"},
                camera),
           {"--json", (d / "fly2.json").string()}),
      d / "fly2.log", 900);
  CHECK(up.running());
}

}  // namespace

TEST_CASE("the live loop over DDS on builtin:house: fly, plan live, fly, re-plan with the flown views, fly",
          "[dds][processes][loop]") {
  liveLoop("house", 64);
}

TEST_CASE("the live loop over DDS on builtin:courtyard: fly, plan live, fly, re-plan with the flown views, fly",
          "[dds][processes][loop]") {
  liveLoop("courtyard", 65);
}
