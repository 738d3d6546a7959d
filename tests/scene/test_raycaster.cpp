#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/parallel.hpp"
#include "scene/raycaster.hpp"

using namespace plan3d;

TEST_CASE("depth of a plane seen straight down equals the height at every pixel", "[scene]") {
  TriangleMesh plane;
  mesh_builder::addGround(plane, 0, 0, 1000, 0);
  const MeshRaycaster rc(plane);
  const CameraIntrinsics k;
  const ViewPose down = ViewPose::lookingAt(Vec3(3, 4, 25), Vec3(3, 4, 0));
  const DepthNormalImage img = rc.renderDepthNormal(k, down.worldFromCamera());
  REQUIRE(img.depth.width_px == 600);
  for (int v = 0; v < k.height_px; v += 7) {
    for (int u = 0; u < k.width_px; u += 7) {
      CHECK(img.depth.at(u, v) == Approx(25.0f).epsilon(1e-5));
      CHECK(img.normal[v * k.width_px + u].isApprox(Eigen::Vector3f(0, 0, 1), 1e-5f));
    }
  }
}

TEST_CASE("depth of a box face matches the analytic projection", "[scene]") {
  TriangleMesh box;
  mesh_builder::addBox(box, Vec3(5, -1, -1), Vec3(7, 1, 1));
  const MeshRaycaster rc(box);
  const CameraIntrinsics k;
  ViewPose p;  // at the origin, looking along +x
  const DepthNormalImage img = rc.renderDepthNormal(k, p.worldFromCamera());
  // The face x = 5 spans |y|, |z| <= 1: pixels within 345 / 5 = 69 px of the centre see it.
  size_t inside = 0;
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const double du = std::abs(u + 0.5 - k.cx_px), dv = std::abs(v + 0.5 - k.cy_px);
      const float d = img.depth.at(u, v);
      // The face edge lies 69 px from the centre; pixel centres sit at half-pixel offsets.
      if (du < 69 && dv < 69) {
        CHECK(d == Approx(5.0f).epsilon(1e-5));
        CHECK(img.normal[v * k.width_px + u].isApprox(Eigen::Vector3f(-1, 0, 0), 1e-5f));
        ++inside;
      } else {
        CHECK(d == 0.0f);
      }
    }
  }
  CHECK(inside == 138u * 138u);
  // A max range short of the face drops it.
  const DepthImage cut = rc.renderDepth(k, p.worldFromCamera(), 4.9);
  CHECK(cut.at(300, 225) == 0.0f);
}

TEST_CASE("parallel packet rendering equals single rays, whatever the thread count", "[scene]") {
  TriangleMesh scene;
  mesh_builder::addGround(scene, 0, 0, 200, 0);
  mesh_builder::addBox(scene, Vec3(-3, -3, 0), Vec3(3, 3, 6));
  mesh_builder::addGableRoof(scene, Vec3(-3.5, -3.5, 6), Vec3(3.5, 3.5, 9), true);
  const MeshRaycaster rc(scene);
  const CameraIntrinsics k = CameraIntrinsics::make(160, 120, 90);
  const ViewPose p = ViewPose::lookingAt(Vec3(15, 10, 12), Vec3(0, 0, 3));
  const Eigen::Isometry3d t = p.worldFromCamera();
  DepthImage one, two;
  {
    ThreadLimit limit(1);
    one = rc.renderDepth(k, t);
  }
  two = rc.renderDepth(k, t);
  CHECK(one.depth_m == two.depth_m);
  for (int v = 0; v < k.height_px; v += 5) {
    for (int u = 0; u < k.width_px; u += 5) {
      const Vec3 d = t.linear() * k.rayCamera(u, v);
      const double range = rc.castRay(t.translation(), d.normalized());
      const double z = std::isinf(range) ? 0.0 : range / d.norm();
      CHECK(one.at(u, v) == Approx(z).epsilon(1e-4));
    }
  }
}

TEST_CASE("occlusion packets of rays from scattered origins agree with single rays", "[scene]") {
  // A city block's worth of obstacles and rays from many origins in one direction: the case where
  // Embree's COHERENT hint gave wrong answers.
  TriangleMesh scene;
  mesh_builder::addGround(scene, 0, 0, 200, 0);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      mesh_builder::addBox(scene, Vec3(-30 + 10 * i, -30 + 10 * j, 0), Vec3(-24 + 10 * i, -25 + 10 * j, 3 + i + j));
  const MeshRaycaster rc(scene);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> xy(-32.f, 32.f), z(0.1f, 12.f), range(0.5f, 40.f);
  size_t hits = 0, misses = 0, mismatches = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int count = 1 + trial % 16;
    // The 26 grid directions and origins within a few metres of each other, as the
    // ground-truth exposure test casts them.
    const int dir = trial % 26 + (trial % 26 >= 13);
    const Eigen::Vector3f d = Eigen::Vector3f(dir % 3 - 1, dir / 3 % 3 - 1, dir / 9 - 1).normalized();
    const Eigen::Vector3f centre(xy(rng), xy(rng), z(rng));
    Eigen::Vector3f origin[16];
    float tnear[16], tfar[16];
    for (int k = 0; k < count; ++k) {
      origin[k] = centre + 3.f * Eigen::Vector3f::Random();
      tnear[k] = 0.f;
      tfar[k] = range(rng);
    }
    const uint32_t occluded = rc.occluded16(count, origin, d, tnear, tfar);
    CHECK(occluded >> count == 0u);
    for (int k = 0; k < count; ++k) {
      const bool single = !std::isinf(rc.castRay(origin[k].cast<double>(), d.cast<double>(), tfar[k]));
      (single ? hits : misses)++;
      mismatches += single != ((occluded >> k & 1u) != 0);
    }
  }
  CHECK(hits > 1000);
  CHECK(misses > 1000);
  CHECK(mismatches <= (hits + misses) / 1000);  // rays grazing an edge may differ between kernels
}
