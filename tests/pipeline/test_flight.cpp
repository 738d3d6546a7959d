// The simulated drone's flight, transport-free (pipeline/flight.hpp): which images a plan's
// flight takes, the initial pattern's poses, and the camera's noise.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "eval/evaluation.hpp"
#include "pipeline/flight.hpp"
#include "pipeline/job.hpp"
#include "scene/capture.hpp"

using namespace plan3d;

namespace {

ViewPose at(double x, double y, double z) { return ViewPose::lookingAt(Vec3(x, y, z), Vec3(0, 0, 3)); }

bool samePose(const ViewPose& a, const ViewPose& b) {
  return a.position_m == b.position_m && a.yaw_rad == b.yaw_rad && a.pitch_rad == b.pitch_rad;
}

const Job& house() {
  static const Job job = loadJob(SiteOptions{});
  return job;
}

}  // namespace

TEST_CASE("a plan's flight takes an image at every capture and matching view, in order, none at home",
          "[pipeline][flight]") {
  Plan plan;
  const std::vector<std::pair<ViewPose, PlanViewpoint::Type>> vps = {
      {at(20, 0, 2), PlanViewpoint::Type::kHome},
      {at(20, 5, 10), PlanViewpoint::Type::kCapture},
      {at(15, 12, 10), PlanViewpoint::Type::kMatching},
      {at(5, 20, 12), PlanViewpoint::Type::kCapture},
      {at(20, 0, 2), PlanViewpoint::Type::kHome}};
  for (const auto& [pose, type] : vps) plan.viewpoints.push_back({pose, type, 0, 0});
  const std::vector<ViewPose> views = planImageViews(plan);
  REQUIRE(views.size() == 3);
  CHECK(samePose(views[0], vps[1].first));
  CHECK(samePose(views[1], vps[2].first));
  CHECK(samePose(views[2], vps[3].first));
  CHECK(planImageViews(Plan{}).empty());
}

TEST_CASE("the initial pattern's views are the ones the map command's scan renders", "[pipeline][flight]") {
  for (const char* pattern : {"circle", "meander", "auto"}) {
    INFO(pattern);
    ScanOptions o;
    o.pattern = pattern;
    o.views = 5;
    o.camera = {40, 30, 23};
    std::string flown;
    const std::vector<ViewPose> views = initialPatternViews(house(), o, &flown);
    const InitialScan scan = runInitialScan(house(), o);
    REQUIRE(views.size() == 5);
    REQUIRE(scan.views.size() == views.size());
    for (size_t i = 0; i < views.size(); ++i) CHECK(samePose(views[i], scan.views[i]));
    CHECK(scan.source == "simulated " + flown);
    CHECK(flown != "auto");
  }
  ScanOptions bad;
  bad.pattern = "spiral";
  CHECK_THROWS_WITH(initialPatternViews(house(), bad), Catch::Contains("pattern = spiral"));
}

TEST_CASE("the simulated camera renders at the true pose; depth and pose noise are seeded and apart",
          "[pipeline][flight]") {
  const CameraIntrinsics cam = CameraIntrinsics::make(64, 48, 37);
  const ViewPose view = at(18, -6, 9);
  const MeshRaycaster rc(house().scene.mesh);
  const PosedDepth truth = simulateCapture(rc, cam, {view}).front();
  size_t measured = 0;
  for (float z : truth.depth.depth_m) measured += z > 0;
  REQUIRE(measured > 1000);

  SECTION("no noise: exactly simulateCapture's image") {
    const PosedDepth im = SimulatedCamera(house().scene.mesh, cam, FlightNoise{}).capture(view, 3);
    CHECK(im.depth.depth_m == truth.depth.depth_m);
    CHECK(im.world_from_camera.matrix() == truth.world_from_camera.matrix());
  }
  SECTION("depth noise: sigma = k z^2 around the true depth, the same for a seed and index") {
    FlightNoise n;
    n.depth_per_m2 = 1e-3;
    const SimulatedCamera camera(house().scene.mesh, cam, n);
    const PosedDepth a = camera.capture(view, 0), again = camera.capture(view, 0),
                     other = camera.capture(view, 1);
    CHECK(a.depth.depth_m == again.depth.depth_m);
    CHECK(a.depth.depth_m != other.depth.depth_m);
    CHECK(a.world_from_camera.matrix() == truth.world_from_camera.matrix());  // the pose is exact
    double sum = 0, sum2 = 0;
    size_t n_px = 0;
    for (size_t i = 0; i < a.depth.depth_m.size(); ++i) {
      const double z = truth.depth.depth_m[i];
      if (!(z > 0)) {
        CHECK(a.depth.depth_m[i] == 0);  // no measurement stays none
        continue;
      }
      const double e = (a.depth.depth_m[i] - z) / stereoDepthSigma(n.depth_per_m2, z);
      sum += e;
      sum2 += e * e;
      ++n_px;
    }
    const double mean = sum / n_px, sd = std::sqrt(sum2 / n_px - mean * mean);
    CHECK(std::abs(mean) < 0.1);
    CHECK(sd == Approx(1.0).margin(0.1));
    n.seed = 2;
    CHECK(SimulatedCamera(house().scene.mesh, cam, n).capture(view, 0).depth.depth_m != a.depth.depth_m);
  }
  SECTION("pose noise: the reported pose moves, the rendering does not") {
    FlightNoise n;
    n.pose_m = 0.5;
    n.pose_deg = 2;
    const SimulatedCamera camera(house().scene.mesh, cam, n);
    double d2 = 0, max_angle = 0;
    const int images = 200;
    for (int i = 0; i < images; ++i) {
      const PosedDepth im = camera.capture(view, i);
      if (i == 0) CHECK(im.depth.depth_m == truth.depth.depth_m);
      d2 += (im.world_from_camera.translation() - truth.world_from_camera.translation()).squaredNorm();
      const Eigen::Matrix3d r = im.world_from_camera.linear();
      CHECK((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9);  // still a rotation
      const Eigen::AngleAxisd e(r * truth.world_from_camera.linear().transpose());
      max_angle = std::max(max_angle, radToDeg(e.angle()));
    }
    CHECK(std::sqrt(d2 / (3 * images)) == Approx(0.5).margin(0.05));  // sigma per axis
    CHECK(max_angle > 2);
    CHECK(max_angle < 20);
    CHECK(camera.capture(view, 5).world_from_camera.matrix() ==
          camera.capture(view, 5).world_from_camera.matrix());
  }
}

TEST_CASE("bad flight noise is refused, naming the setting", "[pipeline][flight]") {
  FlightNoise n;
  n.depth_per_m2 = -1;
  CHECK_THROWS_WITH(n.check(), Catch::Contains("depth_noise_per_m2 = -1"));
  n = FlightNoise{};
  n.pose_m = std::nan("");
  CHECK_THROWS_WITH(n.check(), Catch::Contains("pose_noise_m = nan"));
  n = FlightNoise{};
  n.pose_deg = 180;
  CHECK_THROWS_WITH(n.check(), Catch::Contains("pose_noise_deg = 180"));
  CHECK_THROWS_AS(SimulatedCamera(house().scene.mesh, CameraIntrinsics::make(0, 10, 5), FlightNoise{}),
                  InputError);
}
