#pragma once
/// Triangle meshes in the world frame (metres, z up).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace plan3d {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices_m;
  std::vector<std::array<uint32_t, 3>> triangles;

  size_t triangleCount() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
  /// Bounds of the vertices actually used by triangles. Empty mesh: an empty box at the origin.
  Box3 bounds() const;
  void append(const TriangleMesh& other);
  /// Total surface area (m^2).
  double area() const;
  Eigen::Vector3f triangleNormal(size_t i) const;  ///< unit normal, (v1-v0) x (v2-v0)
  double triangleArea(size_t i) const;
};

/// Builders for the procedural scenes. Faces are oriented outwards (counter-clockwise seen from
/// outside), although nothing in plan3d relies on the orientation.
namespace mesh_builder {
void addQuad(TriangleMesh& mesh, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Closed axis-aligned box.
void addBox(TriangleMesh& mesh, const Vec3& min_m, const Vec3& max_m);
/// Gable roof over the rectangle [min.x, max.x] x [min.y, max.y] at eave height min.z, ridge at
/// max.z, ridge along x if ridge_along_x (else along y). Closed (with its bottom face).
void addGableRoof(TriangleMesh& mesh, const Vec3& min_m, const Vec3& max_m, bool ridge_along_x);
/// Horizontal ground square centred at (cx, cy), side length `side_m`, at height z_m, facing up.
void addGround(TriangleMesh& mesh, double cx, double cy, double side_m, double z_m);
}  // namespace mesh_builder

}  // namespace plan3d
