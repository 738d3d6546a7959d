// One CTest entry per file in ../shared/scenes (PLAN3D_SCENE_FILE names it).
#include <catch2/catch.hpp>
#include <cstdlib>

#include "scene/capture.hpp"
#include "scene/raycaster.hpp"
#include "scene/scene.hpp"

using namespace plan3d;

TEST_CASE("a shared scene loads, gets a ground plane and renders from its initial circle", "[shared]") {
  const char* path = std::getenv("PLAN3D_SCENE_FILE");
  REQUIRE(path != nullptr);
  const Scene s = loadScene(path);
  CHECK(s.mesh.triangleCount() > 100);
  CHECK(s.ground_added);  // these meshes come without ground (scenes/README.md)
  const Box3 roi = s.roi.bounds();
  CHECK(roi.size().x() > 10);
  CHECK(roi.size().z() > 5);
  const MeshRaycaster rc(s.mesh);
  CirclePattern p = CirclePattern::defaultFor(roi, s.ground_z_m);
  p.views = 4;
  const auto images = simulateCapture(rc, CameraIntrinsics(), circleViews(roi, s.ground_z_m, p));
  for (const PosedDepth& im : images) {
    size_t hits = 0, near_roi = 0;
    const Eigen::Matrix3d r = im.world_from_camera.linear();
    for (int v = 0; v < im.depth.height_px; v += 3) {
      for (int u = 0; u < im.depth.width_px; u += 3) {
        const float d = im.depth.at(u, v);
        if (d <= 0) continue;
        ++hits;
        const Vec3 p3 = r * (im.intrinsics.rayCamera(u, v) * d) + im.world_from_camera.translation();
        near_roi += roi.expanded(1.0).contains(p3);
      }
    }
    CHECK(hits > 0);
    CHECK(near_roi > hits / 10);  // the camera sees the buildings, not only ground
  }
}
