#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "scene/raycaster.hpp"
#include "scene/scene.hpp"

using namespace plan3d;
namespace fs = std::filesystem;

namespace {
std::string tempFile(const std::string& name, const std::string& content) {
  const fs::path dir = fs::temp_directory_path() / "plan3d_test_scene";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << content;
  return p.string();
}
const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 4 1 5 8\n";
}  // namespace

TEST_CASE("every built-in scene loads with a ground plane and an ROI above it", "[scene]") {
  for (const std::string& name : builtinSceneNames()) {
    INFO(name);
    const Scene s = loadScene("builtin:" + name);
    CHECK(s.mesh.triangleCount() > 20);
    CHECK(s.ground_added);
    CHECK(s.ground_z_m == 0.0);
    const Box3 roi = s.roi.bounds();
    CHECK_NOTHROW(roi.check("roi"));
    CHECK(roi.min_m.z() > s.ground_z_m);
    CHECK(roi.containsBox(Box3(s.building_bounds.min_m + Vec3(0, 0, 0.3), s.building_bounds.max_m)));
    const FlightSpace space = defaultFlightSpace(s);
    CHECK_NOTHROW(space.check("flight_space"));
    CHECK(space.bounds.containsBox(roi));
  }
}

TEST_CASE("builtin:house hides its porch and garage door from overhead", "[scene]") {
  const Scene s = loadScene("builtin:house");
  const MeshRaycaster rc(s.mesh);
  // Straight down over the porch: the porch roof (top at 3.3 m), not the ground under it.
  CHECK(rc.castRay(Vec3(0, -5.5, 30), Vec3(0, 0, -1)) == Approx(30 - 3.3));
  // Horizontally under the porch roof: the door frame at y = -4.15.
  CHECK(rc.castRay(Vec3(0, -20, 1.5), Vec3(0, 1, 0)) == Approx(20 - 4.15));
  // Down in front of the garage door: the 2 m overhang (top at 3.8 m).
  CHECK(rc.castRay(Vec3(12, 0, 30), Vec3(0, 0, -1)) == Approx(30 - 3.8));
  // Under the overhang, looking west: the garage door wall at x = 11.
  CHECK(rc.castRay(Vec3(20, 0, 1.5), Vec3(-1, 0, 0)) == Approx(20 - 11));
}

TEST_CASE("builtin:courtyard is closed around its yard; builtin:street has two facing rows", "[scene]") {
  const Scene c = loadScene("builtin:courtyard");
  const MeshRaycaster rc(c.mesh);
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)}) {
    INFO(dir.transpose());
    // From the yard's centre at 5 m, every horizontal direction meets a wall 10 m away.
    CHECK(rc.castRay(Vec3(0, 0, 5), dir) <= 10.0 + 1e-4);
  }
  CHECK(rc.castRay(Vec3(0, 0, 40), Vec3(0, 0, -1)) == Approx(40));  // the yard floor is ground
  const Scene st = loadScene("builtin:street");
  const MeshRaycaster rs(st.mesh);
  CHECK(rs.castRay(Vec3(-20, 0, 1.5), Vec3(0, 1, 0)) < 6.0 + 1e-4);   // porch pillars/door side
  CHECK(rs.castRay(Vec3(-20, 0, 1.5), Vec3(0, -1, 0)) < 6.0 + 1e-4);
  CHECK(std::isinf(rs.castRay(Vec3(-100, 0, 1.5), Vec3(1, 0, 0), 30)));  // the street itself is open
}

TEST_CASE("unknown builtin scene names the field and lists the known ones", "[scene]") {
  CHECK_THROWS_WITH(loadScene("builtin:castle"), Catch::Contains("scene = builtin:castle") &&
                                                    Catch::Contains("builtin:house"));
}

TEST_CASE("mesh files load with assimp, with up axis, scale and ground options", "[scene]") {
  const std::string path = tempFile("cube.obj", kCubeObj);
  const TriangleMesh z = loadMesh(path);
  CHECK(z.triangleCount() == 12);
  CHECK(z.bounds().max_m.isApprox(Vec3(1, 1, 1)));
  MeshLoadOptions y_up;
  y_up.up_axis = MeshLoadOptions::UpAxis::kY;
  y_up.scale = 2.0;
  const TriangleMesh y = loadMesh(path, y_up);
  // (x, y, z) -> (x, -z, y), doubled.
  CHECK(y.bounds().min_m.isApprox(Vec3(0, -2, 0)));
  CHECK(y.bounds().max_m.isApprox(Vec3(2, 0, 2)));

  const Scene with_ground = loadScene(path);
  CHECK(with_ground.ground_added);
  CHECK(with_ground.mesh.triangleCount() == 14);
  MeshLoadOptions never;
  never.ground = MeshLoadOptions::Ground::kNever;
  CHECK_FALSE(loadScene(path, never).ground_added);
  // A mesh that brings its own ground (a big floor at its lowest z) gets none added.
  std::string floored = std::string(kCubeObj) + "v -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nf 9 10 11 12\n";
  const Scene own = loadScene(tempFile("floored.obj", floored));
  CHECK_FALSE(own.ground_added);
  CHECK(own.building_bounds.max_m.x() == Approx(1.0));  // the floor is not part of the building
  const std::string ply = tempFile("tri.ply",
                                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  CHECK(loadMesh(ply).triangleCount() == 1);
}

TEST_CASE("missing and malformed mesh files are clear errors", "[scene]") {
  CHECK_THROWS_WITH(loadMesh("/nonexistent/house.obj"), Catch::Contains("/nonexistent/house.obj") &&
                                                          Catch::Contains("no such file"));
  const std::string garbage = tempFile("garbage.ply", "ply\nformat ascii 1.0\nelement vertex 3\nthis is not ply\n");
  CHECK_THROWS_AS(loadMesh(garbage), InputError);
  const std::string no_faces = tempFile("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  CHECK_THROWS_WITH(loadMesh(no_faces), Catch::Contains("no triangles") || Catch::Contains("cannot read"));
  MeshLoadOptions bad;
  bad.scale = -1;
  CHECK_THROWS_WITH(loadMesh(tempFile("cube2.obj", kCubeObj), bad), Catch::Contains("scale"));
}

TEST_CASE("builtin:canopy hides the ground and pumps under its canopy; builtin:porch its front wall", "[scene]") {
  const Scene c = loadScene("builtin:canopy");
  const MeshRaycaster cr(c.mesh);
  // From above: the canopy's top at 5.8 m over the open ground under it.
  CHECK(cr.castRay(Vec3(-2, -2, 30), Vec3(0, 0, -1)) == Approx(30 - 5.8));
  // Horizontally under it, 1 m up, along a pump island: the first pump's side at x = -6.4.
  CHECK(cr.castRay(Vec3(-30, 0, 1), Vec3(1, 0, 0)) == Approx(30 - 6.4));
  // From the side, low, between the pillars: open up to a pump (its face at y = -0.3).
  CHECK(cr.castRay(Vec3(-3, -30, 0.5), Vec3(0, 1, 0)) == Approx(30 - 0.3));

  const Scene p = loadScene("builtin:porch");
  const MeshRaycaster pr(p.mesh);
  CHECK(pr.castRay(Vec3(0, -6, 30), Vec3(0, 0, -1)) == Approx(30 - 2.9));  // the porch roof
  // Low, from the south between two pillars: the door frame at y = -4.2.
  CHECK(pr.castRay(Vec3(-0.3, -30, 1.0), Vec3(0, 1, 0)) == Approx(30 - 4.2));
  // From the side the porch is closed: its west wall at x = -5.
  CHECK(pr.castRay(Vec3(-30, -6, 1.0), Vec3(1, 0, 0)) == Approx(30 - 5));
}
