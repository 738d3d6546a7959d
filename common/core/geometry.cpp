#include "core/geometry.hpp"

#include <cmath>

#include "core/error.hpp"

namespace plan3d {
namespace {

const char* kAxis[3] = {"x", "y", "z"};

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Proper or touching intersection of segments ab and cd.
bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto onSegment = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return std::abs(cross2(q - p, r - p)) < 1e-12 && r.x() >= std::min(p.x(), q.x()) &&
           r.x() <= std::max(p.x(), q.x()) && r.y() >= std::min(p.y(), q.y()) &&
           r.y() <= std::max(p.y(), q.y());
  };
  return onSegment(a, b, c) || onSegment(a, b, d) || onSegment(c, d, a) || onSegment(c, d, b);
}

bool pointInPolygon(const std::vector<Vec2>& poly, double x, double y) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > y) != (b.y() > y)) {
      const double x_cross = (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x();
      if (x < x_cross) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

void Box3::check(const std::string& field) const {
  for (int i = 0; i < 3; ++i) {
    requireFinite(min_m[i], field + ".min." + kAxis[i]);
    requireFinite(max_m[i], field + ".max." + kAxis[i]);
  }
  for (int i = 0; i < 3; ++i) {
    if (!(max_m[i] > min_m[i])) {
      throw InputError(field + ".max." + kAxis[i], toText(max_m[i]),
                       std::string("must be greater than ") + field + ".min." + kAxis[i] + " = " +
                           toText(min_m[i]) + " (empty or inverted box)");
    }
  }
}

bool PolygonPrism::contains(const Vec3& p) const {
  if (p.z() < z_min_m || p.z() > z_max_m) return false;
  return pointInPolygon(footprint_m, p.x(), p.y());
}

Box3 PolygonPrism::bounds() const {
  Box3 b(Vec3(INFINITY, INFINITY, z_min_m), Vec3(-INFINITY, -INFINITY, z_max_m));
  for (const Vec2& v : footprint_m) {
    b.min_m.x() = std::min(b.min_m.x(), v.x());
    b.min_m.y() = std::min(b.min_m.y(), v.y());
    b.max_m.x() = std::max(b.max_m.x(), v.x());
    b.max_m.y() = std::max(b.max_m.y(), v.y());
  }
  return b;
}

void PolygonPrism::check(const std::string& field) const {
  if (footprint_m.size() < 3) {
    throw InputError(field + ".footprint", toText(footprint_m.size()) + " vertices",
                     "a polygon needs at least 3 vertices");
  }
  for (size_t i = 0; i < footprint_m.size(); ++i) {
    requireFinite(footprint_m[i].x(), field + ".footprint[" + toText(i) + "].x");
    requireFinite(footprint_m[i].y(), field + ".footprint[" + toText(i) + "].y");
  }
  requireFinite(z_min_m, field + ".z_min");
  requireFinite(z_max_m, field + ".z_max");
  if (!(z_max_m > z_min_m)) {
    throw InputError(field + ".z_max", toText(z_max_m),
                     "must be greater than " + field + ".z_min = " + toText(z_min_m));
  }
  const size_t n = footprint_m.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (segmentsIntersect(footprint_m[i], footprint_m[(i + 1) % n], footprint_m[j],
                            footprint_m[(j + 1) % n])) {
        throw InputError(field + ".footprint", "edges " + toText(i) + " and " + toText(j),
                         "the polygon intersects itself");
      }
    }
  }
  double area2 = 0;
  for (size_t i = 0; i < n; ++i) area2 += cross2(footprint_m[i], footprint_m[(i + 1) % n]);
  if (std::abs(area2) < 1e-9) {
    throw InputError(field + ".footprint", "area 0", "the polygon encloses no area");
  }
}

bool Region::intersects(const Box3& b) const {
  if (kind == Kind::kBox) return box.intersects(b);
  if (!prism.bounds().intersects(b)) return false;
  // A footprint vertex inside the rectangle, a rectangle corner inside the footprint, or crossing
  // edges: any of them means the footprint and the rectangle overlap.
  const Vec2 lo = b.min_m.head<2>(), hi = b.max_m.head<2>();
  for (const Vec2& v : prism.footprint_m) {
    if (v.x() >= lo.x() && v.x() <= hi.x() && v.y() >= lo.y() && v.y() <= hi.y()) return true;
  }
  const Vec2 corners[4] = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
  for (const Vec2& c : corners) {
    if (pointInPolygon(prism.footprint_m, c.x(), c.y())) return true;
  }
  const size_t n = prism.footprint_m.size();
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) {
      if (segmentsIntersect(prism.footprint_m[i], prism.footprint_m[(i + 1) % n], corners[k],
                            corners[(k + 1) % 4]))
        return true;
    }
  }
  return false;
}

void Region::check(const std::string& field) const {
  if (kind == Kind::kBox) {
    box.check(field);
  } else {
    prism.check(field);
  }
}

bool FlightSpace::allows(const Vec3& p, const Vec3& half_extent_m) const {
  if (!bounds.contains(p)) return false;
  if (p.z() - ground_z_m < min_altitude_m) return false;
  const Box3 drone(p - half_extent_m, p + half_extent_m);
  for (const Region& zone : no_fly) {
    if (zone.intersects(drone)) return false;
  }
  return true;
}

void FlightSpace::check(const std::string& field) const {
  bounds.check(field + ".bounds");
  requireFinite(ground_z_m, field + ".ground_z");
  requireNonNegative(min_altitude_m, field + ".min_altitude");
  if (ground_z_m + min_altitude_m > bounds.max_m.z()) {
    throw InputError(field + ".min_altitude", toText(min_altitude_m),
                     "leaves no room: ground + min altitude is above " + field + ".bounds.max.z = " +
                         toText(bounds.max_m.z()));
  }
  for (size_t i = 0; i < no_fly.size(); ++i) no_fly[i].check(field + ".no_fly[" + toText(i) + "]");
}

}  // namespace plan3d
