#pragma once
/// The drone as the collision checks see it: an axis-aligned box plus a safety margin.

#include <string>

#include "core/error.hpp"
#include "core/fields.hpp"
#include "core/geometry.hpp"

namespace plan3d {

struct DroneModel {
  // A mid-size quadcopter (about 0.8 x 0.8 x 0.4 m with its propellers) ...
  double width_m = 0.8;   ///< square footprint, propellers included
  double height_m = 0.4;
  // ... kept this far from anything that is not known free space.
  double margin_m = 0.3;

  Vec3 halfExtent() const { return Vec3(width_m / 2, width_m / 2, height_m / 2); }
  /// Half extents of the box that must stay in known free space.
  Vec3 collisionHalfExtent() const { return halfExtent() + Vec3::Constant(margin_m); }
  void check(const std::string& field) const {
    requirePositive(width_m, field + ".width_m");
    requirePositive(height_m, field + ".height_m");
    requireNonNegative(margin_m, field + ".margin_m");
  }
  template <class V>
  void fields(V&& v) {
    v(Field{"width_m", "drone-width", "drone width incl. propellers (m)"}, width_m);
    v(Field{"height_m", "drone-height", "drone height (m)"}, height_m);
    v(Field{"margin_m", "margin", "safety margin around the drone (m)"}, margin_m);
  }
};

}  // namespace plan3d
