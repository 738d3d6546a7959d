#pragma once
/// Pinhole camera and the drone camera pose (position + yaw + pitch, roll 0).
///
/// Camera frame (as COLMAP and OpenCV): x right, y down, z forward (the optical axis).
/// World frame: z up. Yaw is the heading about world z, 0 = looking along +x, counter-clockwise
/// positive. Pitch is the elevation of the optical axis, 0 = horizontal, -pi/2 = straight down.

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "core/fields.hpp"
#include "core/geometry.hpp"

namespace plan3d {

constexpr double kPi = 3.14159265358979323846;
inline double degToRad(double deg) { return deg * kPi / 180.0; }
inline double radToDeg(double rad) { return rad * 180.0 / kPi; }

/// Pinhole intrinsics. Pixel (u, v) covers [u, u+1) x [v, v+1); its centre is (u + 0.5, v + 0.5).
struct CameraIntrinsics {
  // The paper's physical camera (Plan3D, Sec. 5): 600 x 450 pixels, focal length 345 px.
  static constexpr int kDefaultWidthPx = 600;
  static constexpr int kDefaultHeightPx = 450;
  static constexpr double kDefaultFocalPx = 345.0;

  int width_px = kDefaultWidthPx;
  int height_px = kDefaultHeightPx;
  double fx_px = kDefaultFocalPx;
  double fy_px = kDefaultFocalPx;
  double cx_px = kDefaultWidthPx / 2.0;   ///< principal point
  double cy_px = kDefaultHeightPx / 2.0;

  static CameraIntrinsics make(int width_px, int height_px, double focal_px) {
    return {width_px, height_px, focal_px, focal_px, width_px / 2.0, height_px / 2.0};
  }
  /// Unnormalised ray direction in the camera frame through the centre of pixel (u, v); z = 1.
  Eigen::Vector3d rayCamera(int u, int v) const {
    return {(u + 0.5 - cx_px) / fx_px, (v + 0.5 - cy_px) / fy_px, 1.0};
  }
  size_t pixelCount() const { return static_cast<size_t>(width_px) * height_px; }
  /// Throws InputError naming `field` unless sizes are positive (and sane) and focal lengths > 0.
  void check(const std::string& field) const;
};

/// The flight camera as a user sets it: its size and focal length, the principal point at the centre.
struct CameraSettings {
  int width_px = CameraIntrinsics::kDefaultWidthPx;
  int height_px = CameraIntrinsics::kDefaultHeightPx;
  double focal_px = CameraIntrinsics::kDefaultFocalPx;
  CameraIntrinsics intrinsics() const { return CameraIntrinsics::make(width_px, height_px, focal_px); }
  template <class V>
  void fields(V&& v) {
    v(Field{"width_px", "width", "camera width (px)"}, width_px);
    v(Field{"height_px", "height", "camera height (px)"}, height_px);
    v(Field{"focal_px", "focal", "camera focal length (px)"}, focal_px);
  }
};

/// The pose of the drone camera: position (world, m), yaw and pitch (rad); roll is always 0.
struct ViewPose {
  Vec3 position_m{0, 0, 0};
  double yaw_rad = 0;
  double pitch_rad = 0;  ///< within [-pi/2, 0]

  /// Unit optical axis in the world frame.
  Vec3 forward() const;
  /// Maps camera-frame points to world-frame points.
  Eigen::Isometry3d worldFromCamera() const;
  /// The pose at `position` whose optical axis points at `target` (pitch clamped to [-pi/2, 0]).
  static ViewPose lookingAt(const Vec3& position, const Vec3& target);
  void check(const std::string& field) const;
};

/// Depth image: z-depth along the optical axis in metres, row-major, 0 = no measurement.
struct DepthImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> depth_m;

  DepthImage() = default;
  DepthImage(int w, int h) : width_px(w), height_px(h), depth_m(static_cast<size_t>(w) * h, 0.f) {}
  float at(int u, int v) const { return depth_m[static_cast<size_t>(v) * width_px + u]; }
  float& at(int u, int v) { return depth_m[static_cast<size_t>(v) * width_px + u]; }
};

/// A depth image with the camera that took it.
struct PosedDepth {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  DepthImage depth;
};

}  // namespace plan3d
