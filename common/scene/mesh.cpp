#include "scene/mesh.hpp"

#include <cmath>
#include <limits>

namespace plan3d {

Box3 TriangleMesh::bounds() const {
  if (triangles.empty()) return Box3();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const auto& t : triangles) {
    for (uint32_t i : t) {
      lo = lo.cwiseMin(vertices_m[i]);
      hi = hi.cwiseMax(vertices_m[i]);
    }
  }
  return Box3(lo.cast<double>(), hi.cast<double>());
}

void TriangleMesh::append(const TriangleMesh& other) {
  const auto offset = static_cast<uint32_t>(vertices_m.size());
  vertices_m.insert(vertices_m.end(), other.vertices_m.begin(), other.vertices_m.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) {
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
}

Eigen::Vector3f TriangleMesh::triangleNormal(size_t i) const {
  const auto& t = triangles[i];
  const Eigen::Vector3f n =
      (vertices_m[t[1]] - vertices_m[t[0]]).cross(vertices_m[t[2]] - vertices_m[t[0]]);
  const float len = n.norm();
  return len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0, 0, 1);
}

double TriangleMesh::triangleArea(size_t i) const {
  const auto& t = triangles[i];
  const Eigen::Vector3d a = vertices_m[t[0]].cast<double>();
  return 0.5 * (vertices_m[t[1]].cast<double>() - a)
                   .cross(vertices_m[t[2]].cast<double>() - a)
                   .norm();
}

double TriangleMesh::area() const {
  double sum = 0;
  for (size_t i = 0; i < triangles.size(); ++i) sum += triangleArea(i);
  return sum;
}

namespace mesh_builder {

void addQuad(TriangleMesh& mesh, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const auto base = static_cast<uint32_t>(mesh.vertices_m.size());
  for (const Vec3* p : {&a, &b, &c, &d}) mesh.vertices_m.push_back(p->cast<float>());
  mesh.triangles.push_back({base, base + 1, base + 2});
  mesh.triangles.push_back({base, base + 2, base + 3});
}

void addBox(TriangleMesh& mesh, const Vec3& lo, const Vec3& hi) {
  const Vec3 p[8] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
                     {lo.x(), hi.y(), lo.z()}, {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()},
                     {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  addQuad(mesh, p[0], p[3], p[2], p[1]);  // bottom (-z)
  addQuad(mesh, p[4], p[5], p[6], p[7]);  // top (+z)
  addQuad(mesh, p[0], p[1], p[5], p[4]);  // -y
  addQuad(mesh, p[2], p[3], p[7], p[6]);  // +y
  addQuad(mesh, p[1], p[2], p[6], p[5]);  // +x
  addQuad(mesh, p[3], p[0], p[4], p[7]);  // -x
}

void addGableRoof(TriangleMesh& mesh, const Vec3& lo, const Vec3& hi, bool ridge_along_x) {
  const double zr = hi.z(), ze = lo.z();
  if (ridge_along_x) {
    const double ym = 0.5 * (lo.y() + hi.y());
    const Vec3 a(lo.x(), lo.y(), ze), b(hi.x(), lo.y(), ze), c(hi.x(), hi.y(), ze),
        d(lo.x(), hi.y(), ze), r0(lo.x(), ym, zr), r1(hi.x(), ym, zr);
    addQuad(mesh, a, d, c, b);     // bottom
    addQuad(mesh, a, b, r1, r0);   // slope facing -y
    addQuad(mesh, c, d, r0, r1);   // slope facing +y
    const auto base = static_cast<uint32_t>(mesh.vertices_m.size());
    for (const Vec3* p : {&a, &d, &r0, &b, &c, &r1}) mesh.vertices_m.push_back(p->cast<float>());
    mesh.triangles.push_back({base, base + 2, base + 1});      // gable at -x
    mesh.triangles.push_back({base + 3, base + 4, base + 5});  // gable at +x
  } else {
    const double xm = 0.5 * (lo.x() + hi.x());
    const Vec3 a(lo.x(), lo.y(), ze), b(hi.x(), lo.y(), ze), c(hi.x(), hi.y(), ze),
        d(lo.x(), hi.y(), ze), r0(xm, lo.y(), zr), r1(xm, hi.y(), zr);
    addQuad(mesh, a, d, c, b);     // bottom
    addQuad(mesh, b, c, r1, r0);   // slope facing +x
    addQuad(mesh, d, a, r0, r1);   // slope facing -x
    const auto base = static_cast<uint32_t>(mesh.vertices_m.size());
    for (const Vec3* p : {&a, &b, &r0, &c, &d, &r1}) mesh.vertices_m.push_back(p->cast<float>());
    mesh.triangles.push_back({base, base + 1, base + 2});      // gable at -y
    mesh.triangles.push_back({base + 3, base + 4, base + 5});  // gable at +y
  }
}

void addGround(TriangleMesh& mesh, double cx, double cy, double side_m, double z_m) {
  const double h = 0.5 * side_m;
  addQuad(mesh, {cx - h, cy - h, z_m}, {cx + h, cy - h, z_m}, {cx + h, cy + h, z_m},
          {cx - h, cy + h, z_m});
}

}  // namespace mesh_builder
}  // namespace plan3d
