#include <catch2/catch.hpp>
#include <cmath>

#include "core/camera.hpp"
#include "core/error.hpp"

using namespace plan3d;

TEST_CASE("camera defaults are the paper's: 600x450 px, f = 345 px", "[core]") {
  const CameraIntrinsics k;
  CHECK(k.width_px == 600);
  CHECK(k.height_px == 450);
  CHECK(k.fx_px == 345.0);
  CHECK(k.cx_px == 300.0);
  CHECK(k.cy_px == 225.0);
  // The centre pixel's ray is (nearly) the optical axis.
  const Eigen::Vector3d c = k.rayCamera(299, 224);
  CHECK(c.z() == 1.0);
  CHECK(std::abs(c.x()) < 0.002);
}

TEST_CASE("view pose: yaw 0 pitch 0 looks along +x with image right = -y and down = -z", "[core]") {
  ViewPose p;
  const Eigen::Isometry3d t = p.worldFromCamera();
  CHECK(t.linear().col(2).isApprox(Vec3(1, 0, 0)));
  CHECK(t.linear().col(0).isApprox(Vec3(0, -1, 0)));
  CHECK(t.linear().col(1).isApprox(Vec3(0, 0, -1)));
  CHECK(std::abs(t.linear().determinant() - 1.0) < 1e-12);
}

TEST_CASE("lookingAt points the optical axis at the target, pitch within [-90, 0] deg", "[core]") {
  const Vec3 pos(10, -5, 20), target(0, 0, 2);
  const ViewPose p = ViewPose::lookingAt(pos, target);
  CHECK(p.forward().isApprox((target - pos).normalized(), 1e-9));
  CHECK(p.pitch_rad <= 0);
  CHECK(p.pitch_rad >= -kPi / 2);
  // Straight down.
  const ViewPose down = ViewPose::lookingAt(Vec3(0, 0, 10), Vec3(0, 0, 0));
  CHECK(down.pitch_rad == Approx(-kPi / 2));
  // A target above the camera clamps to horizontal (the gimbal cannot look up).
  const ViewPose up = ViewPose::lookingAt(Vec3(0, 0, 0), Vec3(10, 0, 10));
  CHECK(up.pitch_rad == 0.0);
  const Eigen::Isometry3d t = p.worldFromCamera();
  CHECK((t.linear().transpose() * t.linear()).isIdentity(1e-12));
  CHECK(std::abs(t.linear().col(0).z()) < 1e-12);  // roll 0: image x stays horizontal
}

TEST_CASE("bad intrinsics and poses are clear errors", "[core]") {
  CameraIntrinsics k;
  k.width_px = 0;
  CHECK_THROWS_WITH(k.check("camera"), Catch::Contains("camera.width"));
  k = CameraIntrinsics();
  k.fx_px = -3;
  CHECK_THROWS_WITH(k.check("camera"), Catch::Contains("camera.fx"));
  ViewPose p;
  p.pitch_rad = 0.5;
  CHECK_THROWS_WITH(p.check("view"), Catch::Contains("view.pitch"));
  p.pitch_rad = 0;
  p.position_m.z() = std::nan("");
  CHECK_THROWS_WITH(p.check("view"), Catch::Contains("view.position.z"));
}
