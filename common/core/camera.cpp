#include "core/camera.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace plan3d {

void CameraIntrinsics::check(const std::string& field) const {
  // 16k x 16k is far beyond any drone camera; larger sizes are almost certainly a typo.
  constexpr int kMaxSidePx = 16384;
  if (width_px <= 0 || width_px > kMaxSidePx)
    throw InputError(field + ".width", toText(width_px), "must be within [1, 16384] pixels");
  if (height_px <= 0 || height_px > kMaxSidePx)
    throw InputError(field + ".height", toText(height_px), "must be within [1, 16384] pixels");
  requirePositive(fx_px, field + ".fx");
  requirePositive(fy_px, field + ".fy");
  requireFinite(cx_px, field + ".cx");
  requireFinite(cy_px, field + ".cy");
}

Vec3 ViewPose::forward() const {
  return {std::cos(pitch_rad) * std::cos(yaw_rad), std::cos(pitch_rad) * std::sin(yaw_rad),
          std::sin(pitch_rad)};
}

Eigen::Isometry3d ViewPose::worldFromCamera() const {
  const Vec3 z = forward();
  const Vec3 x(std::sin(yaw_rad), -std::cos(yaw_rad), 0.0);  // right: horizontal since roll = 0
  const Vec3 y = z.cross(x);                                 // down in the image
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = position_m;
  return t;
}

ViewPose ViewPose::lookingAt(const Vec3& position, const Vec3& target) {
  const Vec3 d = target - position;
  ViewPose p;
  p.position_m = position;
  const double horizontal = d.head<2>().norm();
  p.yaw_rad = horizontal > 1e-12 ? std::atan2(d.y(), d.x()) : 0.0;
  p.pitch_rad = std::clamp(std::atan2(d.z(), horizontal), -kPi / 2, 0.0);
  return p;
}

void ViewPose::check(const std::string& field) const {
  requireFinite(position_m.x(), field + ".position.x");
  requireFinite(position_m.y(), field + ".position.y");
  requireFinite(position_m.z(), field + ".position.z");
  requireFinite(yaw_rad, field + ".yaw");
  requireInRange(pitch_rad, -kPi / 2 - 1e-9, 1e-9, field + ".pitch");
}

}  // namespace plan3d
