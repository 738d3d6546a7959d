#pragma once
/// A simulated drone's flight, transport-free: the images a drone flying a plan (or the initial
/// pattern) takes, rendered from the true mesh at the true poses, with the noise a real camera
/// and pose estimate add. `plan3d fly` publishes them as a camera driver would.

#include <cstdint>
#include <vector>

#include "core/camera.hpp"
#include "core/fields.hpp"
#include "planning/plan.hpp"
#include "scene/raycaster.hpp"

namespace plan3d {

/// The noise of the simulated camera (depth) and of the drone's pose estimate (the pose it
/// reports with each image). 0: exact. Seeded: a seed gives the same noise on every run.
struct FlightNoise {
  /// Stereo-like depth noise, sigma = this * depth^2 (eval's model, stereoDepthSigma).
  double depth_per_m2 = 0;
  double pose_m = 0;    ///< sigma of each coordinate of the reported position (m)
  double pose_deg = 0;  ///< sigma of each component of the reported rotation's error (deg)
  uint64_t seed = 1;
  /// Throws InputError naming the field.
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"depth_noise_per_m2", "depth-noise", "depth noise: sigma = this * depth^2 (m per m^2; 0: exact)"},
      depth_per_m2);
    v(Field{"pose_noise_m", "pose-noise-m",
            "reported position noise: sigma per axis (m; the rendering pose is exact)"},
      pose_m);
    v(Field{"pose_noise_deg", "pose-noise-deg",
            "reported orientation noise: sigma per rotation axis (deg; the rendering pose is exact)"},
      pose_deg);
    v(Field{"noise_seed", "noise-seed", "seed of the depth and pose noise"}, seed);
  }
};

/// The images a drone flying the plan takes, in flight order: its capture and matching
/// viewpoints (a home position takes none).
std::vector<ViewPose> planImageViews(const Plan& plan);

/// The drone's camera over a scene: renders depth at the true pose and reports a noisy one.
/// Thread safe (capture is const and draws from per-image seeds).
class SimulatedCamera {
 public:
  /// Throws InputError for bad intrinsics or noise.
  SimulatedCamera(const TriangleMesh& scene, const CameraIntrinsics& camera, const FlightNoise& noise);
  /// The `index`-th image of the flight, taken at `view`: depth rendered from the mesh
  /// (simulateCapture), then depth noise; world_from_camera is the pose the drone reports (the
  /// true one with pose noise). The noise depends only on the seed and the index.
  PosedDepth capture(const ViewPose& view, size_t index) const;
  const CameraIntrinsics& camera() const { return camera_; }

 private:
  MeshRaycaster raycaster_;
  CameraIntrinsics camera_;
  FlightNoise noise_;
};

}  // namespace plan3d
