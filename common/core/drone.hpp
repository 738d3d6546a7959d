#pragma once
/// The drone as the collision checks see it: an axis-aligned box plus a safety margin.

#include <string>

#include "core/error.hpp"
#include "core/geometry.hpp"

namespace plan3d {

struct DroneModel {
  // A mid-size quadcopter (about 0.8 x 0.8 x 0.4 m with its propellers) ...
  static constexpr double kDefaultHalfWidth_m = 0.4;
  static constexpr double kDefaultHalfHeight_m = 0.2;
  // ... kept this far from anything that is not known free space.
  static constexpr double kDefaultMargin_m = 0.3;

  Vec3 half_extent_m{kDefaultHalfWidth_m, kDefaultHalfWidth_m, kDefaultHalfHeight_m};
  double margin_m = kDefaultMargin_m;

  /// Half extents of the box that must stay in known free space.
  Vec3 collisionHalfExtent() const { return half_extent_m + Vec3::Constant(margin_m); }
  void check(const std::string& field) const {
    requirePositive(half_extent_m.x(), field + ".half_extent.x");
    requirePositive(half_extent_m.y(), field + ".half_extent.y");
    requirePositive(half_extent_m.z(), field + ".half_extent.z");
    requireNonNegative(margin_m, field + ".margin");
  }
};

}  // namespace plan3d
