#include <catch2/catch.hpp>
#include <random>

#include "mapping/occupancy_map.hpp"
#include "mapping/voxel_grid.hpp"
#include "scene/capture.hpp"
#include "scene/scene.hpp"

using namespace plan3d;

namespace {

octomap::Pointcloud toCloud(const ScanPoints& s) {
  octomap::Pointcloud c;
  for (const auto& p : s.points_m) c.push_back(p.x(), p.y(), p.z());
  return c;
}

// Every voxel of every leaf of `reference` (and of `ours`) has the same log-odds in the other.
size_t countMismatches(const OccupancyMap& ours, const octomap::OcTree& reference) {
  size_t bad = 0;
  auto visit = [&](const auto& tree, auto lookup) {
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const int span = 1 << (16 - it.getDepth());
      const octomap::OcTreeKey k = it.getKey();
      const int b[3] = {span > 1 ? k[0] - span / 2 : k[0], span > 1 ? k[1] - span / 2 : k[1],
                        span > 1 ? k[2] - span / 2 : k[2]};
      for (int dz = 0; dz < span; ++dz)
        for (int dy = 0; dy < span; ++dy)
          for (int dx = 0; dx < span; ++dx) {
            const octomap::OcTreeKey key(b[0] + dx, b[1] + dy, b[2] + dz);
            const float expected = it->getLogOdds();
            const auto* other = lookup(key);
            if (!other || other->getLogOdds() != expected) ++bad;
          }
    }
  };
  visit(reference, [&](const octomap::OcTreeKey& key) { return ours.tree().search(key); });
  visit(ours.tree(), [&](const octomap::OcTreeKey& key) { return reference.search(key); });
  return bad;
}

// Depth images of builtin:house from `views` views on the default circle around its ROI.
std::vector<PosedDepth> captureHouse(const Scene& scene, int views, const CameraIntrinsics& camera) {
  const MeshRaycaster rc(scene.mesh);
  const Box3 roi = scene.roi.bounds();
  CirclePattern p = CirclePattern::defaultFor(roi, 0);
  p.views = views;
  return simulateCapture(rc, camera, circleViews(roi, 0, p));
}

}  // namespace

TEST_CASE("parallel integration ends in the same voxel states as OctoMap's insertPointCloud", "[mapping]") {
  MapParams params;
  params.max_range_m = 6.0;
  OccupancyMap ours(params);
  octomap::OcTree reference(params.resolution_m);
  configureTree(reference, params);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int scan = 0; scan < 6; ++scan) {
    ScanPoints s;
    s.origins_m.push_back(Eigen::Vector3f(u(rng), u(rng), 1.0f + u(rng)));
    for (int i = 0; i < 3000; ++i) {
      // A noisy wall at x ~ 4, some points beyond the max range, some repeated.
      const float y = 4 * u(rng), z = 2 * u(rng) + 1;
      const float x = (i % 10 == 0) ? 9.0f : 4.0f + 0.1f * u(rng);
      s.points_m.push_back(Eigen::Vector3f(x, y, z));
    }
    ours.integrate(s);
    const auto& o = s.origins_m[0];
    reference.insertPointCloud(toCloud(s), octomap::point3d(o.x(), o.y(), o.z()), params.max_range_m, false, false);
  }
  REQUIRE(reference.size() > 1000);
  CHECK(countMismatches(ours, reference) == 0);
  // Siblings with equal occupancy but different counts stay apart: never fewer nodes.
  CHECK(ours.tree().size() >= reference.size());
}

TEST_CASE("integrating a simulated capture of builtin:house matches insertPointCloud", "[mapping]") {
  const Scene scene = loadScene("builtin:house");
  MapParams params;
  params.max_range_m = 40;
  const auto images = captureHouse(scene, 3, CameraIntrinsics::make(150, 112, 86));
  OccupancyMap ours(params);
  octomap::OcTree reference(params.resolution_m);
  configureTree(reference, params);
  for (const PosedDepth& im : images) {
    const ScanPoints s = pointsFromDepth(im);
    ours.integrate(s);
    const auto& o = s.origins_m[0];
    reference.insertPointCloud(toCloud(s), octomap::point3d(o.x(), o.y(), o.z()), params.max_range_m, false, false);
  }
  CHECK(countMismatches(ours, reference) == 0);
}

TEST_CASE("ROI counts and the dense grid agree with per-voxel queries", "[mapping]") {
  const Scene scene = loadScene("builtin:house");
  const Box3 roi = scene.roi.bounds();
  MapParams params;
  params.max_range_m = 50;
  OccupancyMap map(params);
  for (const PosedDepth& im : captureHouse(scene, 4, CameraIntrinsics::make(200, 150, 115)))
    map.integrate(im);
  const VoxelCounts c = map.counts(scene.roi);
  CHECK(c.free > 0);
  CHECK(c.occupied > 0);
  CHECK(c.unknown > 0);
  const VoxelGrid grid = VoxelGrid::fromMap(map, roi);
  CHECK(grid.voxelCount() == c.total());
  VoxelCounts direct;
  const Eigen::Vector3i n = grid.dims();
  for (int z = 0; z < n.z(); ++z)
    for (int y = 0; y < n.y(); ++y)
      for (int x = 0; x < n.x(); ++x) {
        const VoxelState s = map.state(grid.center(x, y, z));
        CHECK(grid.at(x, y, z) == s);
        (s == VoxelState::kFree ? direct.free : s == VoxelState::kOccupied ? direct.occupied : direct.unknown)++;
        if (x % 17 == 0) CHECK(roi.contains(grid.center(x, y, z)));
      }
  CHECK(direct.free == c.free);
  CHECK(direct.occupied == c.occupied);
  // A polygon ROI covering the box's footprint as a triangle counts about half the voxels.
  PolygonPrism tri;
  tri.footprint_m = {{roi.min_m.x(), roi.min_m.y()}, {roi.max_m.x(), roi.min_m.y()}, {roi.min_m.x(), roi.max_m.y()}};
  tri.z_min_m = roi.min_m.z();
  tri.z_max_m = roi.max_m.z();
  const VoxelCounts half = map.counts(Region::fromPrism(tri));
  CHECK(static_cast<double>(half.total()) == Approx(0.5 * c.total()).epsilon(0.05));
}

TEST_CASE("boxFree is true only when every touched voxel is known free", "[mapping]") {
  VoxelGrid g(Eigen::Vector3i(10, 10, 10), Eigen::Vector3i::Constant(VoxelGrid::kKeyOffset), 0.2, VoxelState::kFree);
  CHECK(g.boxFree(Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.5, 1.5)));
  g.set(7, 7, 7, VoxelState::kUnknown);  // voxel [1.4, 1.6)^3
  CHECK_FALSE(g.boxFree(Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.5, 1.5)));
  CHECK(g.boxFree(Vec3(0.5, 0.5, 0.5), Vec3(1.39, 1.39, 1.39)));
  CHECK_FALSE(g.boxFree(Vec3(-0.1, 0.5, 0.5), Vec3(1, 1, 1)));  // leaves the grid
}
