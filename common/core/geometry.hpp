#pragma once
/// Geometric primitives in the world frame (metres, z up).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace plan3d {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

/// Axis-aligned box, world frame, metres. Closed: a point on a face is inside.
struct Box3 {
  Vec3 min_m{0, 0, 0};
  Vec3 max_m{0, 0, 0};

  Box3() = default;
  Box3(const Vec3& lo, const Vec3& hi) : min_m(lo), max_m(hi) {}

  Vec3 center() const { return 0.5 * (min_m + max_m); }
  Vec3 size() const { return max_m - min_m; }
  bool contains(const Vec3& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
  bool containsBox(const Box3& b) const { return contains(b.min_m) && contains(b.max_m); }
  bool intersects(const Box3& b) const {
    return (b.min_m.array() <= max_m.array()).all() && (b.max_m.array() >= min_m.array()).all();
  }
  Box3 expanded(double margin_m) const {
    return {min_m - Vec3::Constant(margin_m), max_m + Vec3::Constant(margin_m)};
  }
  Box3 united(const Box3& b) const { return {min_m.cwiseMin(b.min_m), max_m.cwiseMax(b.max_m)}; }
  Box3 intersection(const Box3& b) const {
    return {min_m.cwiseMax(b.min_m), max_m.cwiseMin(b.max_m)};
  }
  bool empty() const { return !((max_m.array() > min_m.array()).all()); }
  /// Throws InputError naming `field` (e.g. "roi") unless all values are finite and max > min.
  void check(const std::string& field) const;
};

/// A vertical prism: a simple polygon footprint (x, y, counter-clockwise or clockwise) extruded
/// from z_min_m to z_max_m.
struct PolygonPrism {
  std::vector<Vec2> footprint_m;
  double z_min_m = 0;
  double z_max_m = 0;

  bool contains(const Vec3& p) const;
  Box3 bounds() const;
  /// Throws InputError naming `field` unless the polygon has >= 3 finite, distinct vertices,
  /// a non-zero area, no self-intersection, and z_max > z_min.
  void check(const std::string& field) const;
};

/// A region of space: a box, or a polygon prism.
struct Region {
  enum class Kind { kBox, kPrism };
  Kind kind = Kind::kBox;
  Box3 box;            ///< used when kind == kBox
  PolygonPrism prism;  ///< used when kind == kPrism

  static Region fromBox(const Box3& b) {
    Region r;
    r.box = b;
    return r;
  }
  static Region fromPrism(const PolygonPrism& p) {
    Region r;
    r.kind = Kind::kPrism;
    r.prism = p;
    return r;
  }
  bool contains(const Vec3& p) const {
    return kind == Kind::kBox ? box.contains(p) : prism.contains(p);
  }
  Box3 bounds() const { return kind == Kind::kBox ? box : prism.bounds(); }
  /// True if the region and the box share any point (conservative for prisms: exact for the
  /// z range, and the footprint tested against the box's rectangle).
  bool intersects(const Box3& b) const;
  void check(const std::string& field) const;
};

/// Where the drone may fly: a box, above a minimum altitude over the ground, outside no-fly zones.
struct FlightSpace {
  Box3 bounds;                    ///< allowed positions of the drone's centre (world, m)
  double ground_z_m = 0;          ///< ground height (m); altitude is measured above it
  double min_altitude_m = 2.0;    ///< lowest allowed altitude of the drone's centre above ground
  std::vector<Region> no_fly;     ///< zones the drone's box must never touch

  /// True if a drone box centred at p with the given half extents is inside bounds, above the
  /// minimum altitude, and touches no no-fly zone.
  bool allows(const Vec3& p, const Vec3& half_extent_m) const;
  void check(const std::string& field) const;
};

}  // namespace plan3d
