#include "pipeline/flight.hpp"

#include <random>

#include "core/error.hpp"
#include "eval/evaluation.hpp"
#include "scene/capture.hpp"

namespace plan3d {

void FlightNoise::check() const {
  requireInRange(depth_per_m2, 0.0, 1.0, "depth_noise_per_m2");
  requireInRange(pose_m, 0.0, 100.0, "pose_noise_m");
  requireInRange(pose_deg, 0.0, 90.0, "pose_noise_deg");
}

std::vector<ViewPose> planImageViews(const Plan& plan) {
  std::vector<ViewPose> views;
  for (const PlanViewpoint& v : plan.viewpoints)
    if (v.type != PlanViewpoint::Type::kHome) views.push_back(v.pose);
  return views;
}

SimulatedCamera::SimulatedCamera(const TriangleMesh& scene, const CameraIntrinsics& camera,
                                 const FlightNoise& noise)
    : raycaster_(scene), camera_(camera), noise_(noise) {
  camera_.check("camera");
  noise_.check();
}

namespace {
// Independent streams per image and per kind of noise (0: depth, 1: pose).
uint64_t streamSeed(uint64_t seed, size_t index, int stream) { return (seed * 1000003 + index) * 2 + stream; }
}  // namespace

PosedDepth SimulatedCamera::capture(const ViewPose& view, size_t index) const {
  PosedDepth image = std::move(simulateCapture(raycaster_, camera_, {view}).front());
  addStereoNoise(image.depth, noise_.depth_per_m2, streamSeed(noise_.seed, index, 0));
  if (noise_.pose_m > 0 || noise_.pose_deg > 0) {
    std::mt19937_64 rng(streamSeed(noise_.seed, index, 1));
    std::normal_distribution<double> unit(0.0, 1.0);
    Vec3 dp, w;
    for (int k = 0; k < 3; ++k) dp[k] = noise_.pose_m * unit(rng);
    for (int k = 0; k < 3; ++k) w[k] = degToRad(noise_.pose_deg) * unit(rng);
    image.world_from_camera.translation() += dp;
    if (w.norm() > 0)
      image.world_from_camera.linear() =
          Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * image.world_from_camera.linear();
  }
  return image;
}

}  // namespace plan3d
