#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "scene/capture.hpp"
#include "scene/scene.hpp"

using namespace plan3d;

TEST_CASE("circle pattern: N views on the circle at the altitude, each looking at the ROI centre", "[scene]") {
  const Box3 roi(Vec3(-10, -6, 0.2), Vec3(14, 5, 10));
  CirclePattern p = CirclePattern::defaultFor(roi, 0.0);
  CHECK(p.views == 20);
  CHECK(p.altitude_m > roi.max_m.z());                    // clears the roof
  CHECK(p.radius_m > 0.5 * roi.size().head<2>().norm());  // outside the ROI
  const auto views = circleViews(roi, 0.0, p);
  REQUIRE(views.size() == 20);
  const Vec3 c = roi.center();
  for (size_t i = 0; i < views.size(); ++i) {
    const ViewPose& v = views[i];
    CHECK((v.position_m.head<2>() - c.head<2>()).norm() == Approx(p.radius_m));
    CHECK(v.position_m.z() == Approx(p.altitude_m));
    CHECK(v.forward().isApprox((c - v.position_m).normalized(), 1e-9));
    CHECK(v.pitch_rad < 0);
    // Evenly spaced: 18 degrees apart.
    const ViewPose& next = views[(i + 1) % views.size()];
    const double chord = (next.position_m - v.position_m).norm();
    CHECK(chord == Approx(2 * p.radius_m * std::sin(kPi / 20)));
  }
}

TEST_CASE("meander pattern: N views in a snake over the extent, looking at the centre", "[scene]") {
  const Box3 roi(Vec3(-10, -10, 0.2), Vec3(10, 10, 8));
  MeanderPattern p = MeanderPattern::defaultFor(roi, 0.0);
  p.views = 16;
  const auto views = meanderViews(roi, 0.0, p);
  REQUIRE(views.size() == 16);
  double max_step = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    const Vec3& pos = views[i].position_m;
    CHECK(std::abs(pos.x()) <= p.extent_x_m / 2 + 1e-9);
    CHECK(std::abs(pos.y()) <= p.extent_y_m / 2 + 1e-9);
    CHECK(pos.z() == Approx(p.altitude_m));
    CHECK(views[i].forward().isApprox((roi.center() - pos).normalized(), 1e-9));
    if (i > 0) max_step = std::max(max_step, (pos - views[i - 1].position_m).norm());
  }
  // Snake order: consecutive views are neighbours on the 4 x 4 grid (no jumps back across).
  CHECK(max_step == Approx(p.extent_x_m / 3));
}

TEST_CASE("bad pattern parameters are clear errors", "[scene]") {
  const Box3 roi(Vec3(0, 0, 0), Vec3(1, 1, 1));
  CirclePattern c;
  c.radius_m = -5;
  c.altitude_m = 10;
  CHECK_THROWS_WITH(circleViews(roi, 0, c), Catch::Contains("circle.radius"));
  MeanderPattern m = MeanderPattern::defaultFor(roi, 0);
  m.views = 0;
  CHECK_THROWS_WITH(meanderViews(roi, 0, m), Catch::Contains("meander.views"));
}

TEST_CASE("simulated capture renders a depth image per view", "[scene]") {
  const Scene s = loadScene("builtin:house");
  const MeshRaycaster rc(s.mesh);
  const Box3 roi = s.roi.bounds();
  CirclePattern p = CirclePattern::defaultFor(roi, s.ground_z_m);
  p.views = 4;
  const auto images = simulateCapture(rc, CameraIntrinsics::make(120, 90, 69), circleViews(roi, 0, p));
  REQUIRE(images.size() == 4);
  for (const PosedDepth& im : images) {
    size_t hits = 0;
    for (float d : im.depth.depth_m) hits += d > 0;
    CHECK(hits > im.depth.depth_m.size() / 2);  // looking down at the house: mostly ground and walls
  }
}
