#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.hpp"
#include "eval/evaluation.hpp"
#include "scene/capture.hpp"
#include "scene/scene.hpp"

using namespace plan3d;

namespace {

// A 10 x 10 x 6 m box on the ground, the ROI around it (above the ground).
struct BoxWorld {
  Scene scene;
  std::unique_ptr<MeshRaycaster> rc;
  Region roi;
  BoxWorld() {
    TriangleMesh m;
    mesh_builder::addBox(m, Vec3(-5, -5, 0), Vec3(5, 5, 6));
    scene = makeScene("box", m, MeshLoadOptions::Ground::kAlways);
    rc = std::make_unique<MeshRaycaster>(scene.mesh);
    roi = Region::fromBox(Box3(Vec3(-6, -6, 0.2), Vec3(6, 6, 7)));
  }
};
const BoxWorld& box() {
  static const BoxWorld w;
  return w;
}

std::vector<ViewPose> ring(int n, double radius, double z) {
  std::vector<ViewPose> v;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    v.push_back(ViewPose::lookingAt(Vec3(radius * std::cos(a), radius * std::sin(a), z), Vec3(0, 0, 3)));
  }
  return v;
}

EvalParams smallParams() {
  EvalParams p;
  p.camera = CameraIntrinsics::make(200, 150, 115);
  p.fusion.noise_per_m2 = 0;  // exact depth: fused points on the surface
  return p;
}

double distanceToBox(const Eigen::Vector3f& p) {
  // Distance to the box's surface (sides and top).
  const Vec3 q = p.cast<double>();
  const Vec3 lo(-5, -5, 0), hi(5, 5, 6);
  const Vec3 d = (lo - q).cwiseMax(q - hi).cwiseMax(Vec3::Zero());
  if (d.norm() > 0) return d.norm();
  return std::min({q.x() - lo.x(), hi.x() - q.x(), q.y() - lo.y(), hi.y() - q.y(), q.z() - lo.z(), hi.z() - q.z()});
}

}  // namespace

TEST_CASE("fused points lie on the surface the views saw", "[eval]") {
  const BoxWorld& w = box();
  size_t raw = 0;
  const PointCloud fused = crop(fuseViews(*w.rc, ring(12, 15, 8), smallParams(), &raw), w.roi);
  REQUIRE(fused.size() > 1000);
  CHECK(raw > fused.size());
  for (size_t i = 0; i < fused.size(); i += 7) CHECK(distanceToBox(fused[i]) < 0.05);
}

TEST_CASE("ground-truth samples are dense: spacing well under the grid", "[eval]") {
  const BoxWorld& w = box();
  const PointCloud gt = sampleSurface(w.scene.mesh, w.roi, 0.01);
  CHECK(meanNearestNeighbour(gt) < 0.011);
  for (size_t i = 0; i < gt.size(); i += 997) {
    CHECK(distanceToBox(gt[i]) < 1e-4);
    CHECK(w.roi.contains(gt[i].cast<double>()));
  }
  // Four sides from 0.2 m up and the top: 4 * 10 * 5.8 + 100 m^2, about 1 / spacing^2 per m^2.
  CHECK(static_cast<double>(gt.size()) > 0.8 * (4 * 10 * 5.8 + 100) / (0.01 * 0.01));
}

TEST_CASE("slivers get samples in proportion to their area, every point near a sample", "[eval]") {
  // A 10 m x 1 cm sliver and an obtuse one (10 m base, apex 1 cm above its middle), as LOD3
  // meshes have them: a grid over the longest edge alone would give ~500,000 samples each.
  TriangleMesh m;
  m.vertices_m = {{0, 0, 1}, {10, 0, 1}, {0, 0.01f, 1}, {0, 1, 2}, {10, 1, 2}, {5, 1.01f, 2}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  const Region all = Region::fromBox(Box3(Vec3(-1, -1, 0), Vec3(11, 3, 3)));
  const double s = 0.01;
  const PointCloud pts = sampleSurface(m, all, s);
  // Two rows of 1,001 samples each, per triangle: about perimeter / spacing, not length^2.
  CHECK(pts.size() < 5000);
  CHECK(pts.size() > 2 * 1000);
  // Every point of the triangles lies near a sample: at most s from the row below it (toward the
  // longest edge, which spans it) and s / 2 along that row, so within sqrt(1.25) s.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const auto& t = m.triangles[trial % 2];
    float a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3f q = m.vertices_m[t[0]] + a * (m.vertices_m[t[1]] - m.vertices_m[t[0]]) +
                              b * (m.vertices_m[t[2]] - m.vertices_m[t[0]]);
    float nearest = INFINITY;
    for (const auto& p : pts) nearest = std::min(nearest, (p - q).norm());
    CHECK(nearest <= 1.119 * s);
  }
}

TEST_CASE("the metric: ground truth scores 100, half of it recall 50, everything moved precision 0", "[eval]") {
  const BoxWorld& w = box();
  const PointCloud gt = voxelResample(sampleSurface(w.scene.mesh, w.roi, 0.01), 0.05);
  const Scores same = scoreClouds(voxelResample(sampleSurface(w.scene.mesh, w.roi, 0.007), 0.05), gt, 0.1);
  CHECK(same.precision > 99.5);
  CHECK(same.recall > 99.5);
  CHECK(same.fscore > 99.5);
  // Half the building: the points with x < 0 (the -x wall, half of +-y walls and top).
  PointCloud half;
  for (const auto& p : gt)
    if (p.x() < 0) half.push_back(p);
  const Scores h = scoreClouds(half, gt, 0.1);
  CHECK(h.precision > 99.5);
  CHECK(h.recall == Approx(50).margin(3));
  // Every point moved 0.3 m outwards along its wall's normal: nothing within 0.1 m.
  PointCloud moved;
  for (const auto& p : gt) {
    Eigen::Vector3f q = p;
    if (std::abs(q.z() - 6) < 0.06) q.z() += 0.3;
    else if (std::abs(std::abs(q.x()) - 5) < 0.06) q.x() += q.x() > 0 ? 0.3f : -0.3f;
    else q.y() += q.y() > 0 ? 0.3f : -0.3f;
    moved.push_back(q);
  }
  const Scores m = scoreClouds(moved, gt, 0.1);
  CHECK(m.precision < 1.0);
  CHECK(m.recall < 1.0);
  CHECK(m.fscore < 1.0);
  CHECK(scoreClouds({}, gt, 0.1).fscore == 0.0);
  // Precision against a wider reference (the whole surface, where recall's ground truth keeps only
  // the exposed part): points on the rest are precise, recall is unchanged.
  PointCloud other_half;
  for (const auto& p : gt)
    if (p.x() >= 0) other_half.push_back(p);
  const Scores wide = scoreClouds(gt, half, 0.1, &gt);
  CHECK(wide.precision > 99.5);
  CHECK(wide.recall > 99.5);
  CHECK(scoreClouds(gt, half, 0.1).precision < 60);
  CHECK(scoreClouds(other_half, half, 0.1, &gt).recall < 10);
}

TEST_CASE("a wall seen by fewer than 3 views contributes no fused points", "[eval]") {
  const BoxWorld& w = box();
  // Two views of the +x wall only.
  const std::vector<ViewPose> two = {ViewPose::lookingAt(Vec3(15, -2, 3), Vec3(5, 0, 3)),
                                     ViewPose::lookingAt(Vec3(15, 2, 3), Vec3(5, 0, 3))};
  EvalParams p = smallParams();
  CHECK(crop(fuseViews(*w.rc, two, p), w.roi).empty());
  std::vector<ViewPose> three = two;
  three.push_back(ViewPose::lookingAt(Vec3(15, 0, 4), Vec3(5, 0, 3)));
  const PointCloud fused = crop(fuseViews(*w.rc, three, p), w.roi);
  CHECK(fused.size() > 100);
  for (const auto& q : fused) CHECK(q.x() == Approx(5.0f).margin(0.03));  // the +x wall only
  p.fusion.min_views = 2;
  CHECK_FALSE(crop(fuseViews(*w.rc, two, p), w.roi).empty());
}

TEST_CASE("ground truth summed per block of triangles equals sampling everything, then resampling", "[eval]") {
  const BoxWorld& w = box();
  const PointCloud whole = voxelResample(sampleSurface(w.scene.mesh, w.roi, 0.01), 0.05);
  size_t samples = 0;
  double spacing = 0;
  // Blocks far smaller than the cloud: cells split across blocks must merge back.
  const PointCloud blocked = sampleSurfaceResampled(w.scene.mesh, w.roi, 0.01, 0.05, &samples, &spacing, 200000);
  CHECK(samples == sampleSurface(w.scene.mesh, w.roi, 0.01).size());
  CHECK(samples > 1000000);
  CHECK(spacing > 0);
  CHECK(spacing < 0.01);
  // The same cells with the same means, up to samples that lie on a cell boundary (this box is
  // aligned with the grid): the compiler may round a sample to float on one path and not on the
  // other, which moves it by 1e-7 m into the neighbouring cell.
  CHECK(std::abs(static_cast<double>(blocked.size()) - static_cast<double>(whole.size())) < 0.001 * whole.size());
  const Scores same = scoreClouds(blocked, whole, 1e-5);
  CHECK(same.precision > 99.0);
  CHECK(same.recall > 99.0);
  CHECK(scoreClouds(blocked, whole, 0.005).fscore > 99.99);  // a moved sample shifts a mean by ~1 mm
  CHECK(sampleSurfaceResampled(w.scene.mesh, w.roi, 0.01, 0.05, nullptr, nullptr, 200000) == blocked);
}

TEST_CASE("depth noise grows with distance and costs precision; far views lose more", "[eval]") {
  const BoxWorld& w = box();
  const PointCloud gt = voxelResample(sampleSurface(w.scene.mesh, w.roi, 0.01), 0.05);
  EvalParams p = smallParams();
  p.fusion.noise_per_m2 = 5e-4;
  p.fusion.precise_sigma_m = 0;  // every measurement in one tier: noise shows in full
  const Scores near = scoreClouds(voxelResample(crop(fuseViews(*w.rc, ring(12, 9, 7), p), w.roi), 0.05), gt, 0.1);
  const Scores far = scoreClouds(voxelResample(crop(fuseViews(*w.rc, ring(12, 25, 12), p), w.roi), 0.05), gt, 0.1);
  CHECK(near.precision > far.precision);
  CHECK(near.precision < 100.0);
  // Deterministic for its seed.
  CHECK(fuseViews(*w.rc, ring(4, 9, 7), p) == fuseViews(*w.rc, ring(4, 9, 7), p));
}

TEST_CASE("precise measurements take over from noisy ones where both see a surface", "[eval]") {
  const BoxWorld& w = box();
  const PointCloud gt = voxelResample(sampleSurface(w.scene.mesh, w.roi, 0.01), 0.05);
  EvalParams p = smallParams();
  p.fusion.noise_per_m2 = 5e-4;  // sigma 4 cm at 9 m (precise), 20 cm at 20 m (noisy)
  auto scores = [&](const std::vector<ViewPose>& views) {
    return scoreClouds(voxelResample(crop(fuseViews(*w.rc, views, p), w.roi), 0.05), gt, 0.1);
  };
  const std::vector<ViewPose> near = ring(12, 9, 7), far = ring(36, 20, 12);
  std::vector<ViewPose> both = near;
  both.insert(both.end(), far.begin(), far.end());
  const Scores s_near = scores(near), s_far = scores(far), s_both = scores(both);
  INFO("near P " << s_near.precision << " R " << s_near.recall << ", far P " << s_far.precision << " R "
                 << s_far.recall << ", both P " << s_both.precision << " R " << s_both.recall);
  // Far views alone still reconstruct (noisily): nothing better is there.
  CHECK(s_far.recall > 50);
  CHECK(s_far.precision < 80);
  // Together: the recall of both, and where the near views saw, their precision (the far
  // views' noise only shows where they alone saw the surface).
  CHECK(s_both.recall >= std::max(s_near.recall, s_far.recall));
  CHECK(s_both.precision > s_far.precision + 20.0);
  // One tier (the plain 3-image rule) charges the near views for the far views' noise.
  p.fusion.precise_sigma_m = 0;
  const Scores one_tier = scores(both);
  INFO("one tier P " << one_tier.precision);
  CHECK(one_tier.precision < s_both.precision - 5.0);
}

TEST_CASE("the fused cloud does not depend on how many images are summed before a merge", "[eval]") {
  const BoxWorld& w = box();
  EvalParams p = smallParams();
  p.fusion.noise_per_m2 = 2e-4;  // noisy depth: both tiers, the seeded draws per image
  const std::vector<ViewPose> views = ring(20, 12, 8);
  p.fusion.batch_images = 100;  // one batch
  const PointCloud whole = fuseViews(*w.rc, views, p);
  REQUIRE_FALSE(whole.empty());
  for (int batch : {1, 3, 7}) {  // batches that split the images unevenly
    p.fusion.batch_images = batch;
    CHECK(fuseViews(*w.rc, views, p) == whole);
  }
  p.fusion.batch_images = 0;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("fusion.batch_images"));
}

TEST_CASE("fusion limits: distance and incidence", "[eval]") {
  const BoxWorld& w = box();
  EvalParams p = smallParams();
  p.fusion.max_distance_m = 5;  // the views are 10 m and more from the walls
  CHECK(crop(fuseViews(*w.rc, ring(12, 15, 8), p), w.roi).empty());
  p = smallParams();
  p.fusion.max_incidence_deg = -1;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("fusion.max_incidence"));
  p = smallParams();
  p.delta_m = 0;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("eval.delta"));
}
