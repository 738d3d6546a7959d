#pragma once
/// Embree ray casting over triangle meshes: depth rendering and first-hit queries.

#include <embree3/rtcore.h>

#include <memory>

#include "core/camera.hpp"
#include "scene/mesh.hpp"

namespace plan3d {

/// Pixels in packets of 16, as 4 x 4 tiles: neighbouring rays traverse the BVH together, which
/// is what Embree's packet queries are fast at. Pixels beyond the image are marked invalid (0).
struct PixelPacket {
  int u[16];
  int v[16];
  alignas(64) int valid[16];
};
template <typename F>
void forEachPixelPacket(int width_px, int height_px, F&& f) {
  PixelPacket p;
  for (int v0 = 0; v0 < height_px; v0 += 4) {
    for (int u0 = 0; u0 < width_px; u0 += 4) {
      for (int k = 0; k < 16; ++k) {
        const int u = u0 + (k & 3), v = v0 + (k >> 2);
        const bool inside = u < width_px && v < height_px;
        p.u[k] = inside ? u : u0;
        p.v[k] = inside ? v : v0;
        p.valid[k] = inside ? -1 : 0;
      }
      f(p);
    }
  }
}

/// Lane k of a packet: a ray from `origin` along `direction` over [tnear, tfar], all mask bits
/// set, time 0, no flags, no hit yet. The values are stored as given: callers compute them.
inline void setPacketRay(RTCRayHit16& rh, int k, const Eigen::Vector3f& origin,
                         const Eigen::Vector3f& direction, float tnear, float tfar) {
  rh.ray.org_x[k] = origin.x();
  rh.ray.org_y[k] = origin.y();
  rh.ray.org_z[k] = origin.z();
  rh.ray.dir_x[k] = direction.x();
  rh.ray.dir_y[k] = direction.y();
  rh.ray.dir_z[k] = direction.z();
  rh.ray.tnear[k] = tnear;
  rh.ray.tfar[k] = tfar;
  rh.ray.mask[k] = 0xFFFFFFFF;
  rh.ray.time[k] = 0.f;
  rh.ray.flags[k] = 0;
  rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
}

/// The process-wide Embree device (created on first use, with one error callback).
/// Thread safe.
RTCDevice embreeDevice();

/// RAII owner of a committed Embree scene. Movable, not copyable.
class EmbreeScene {
 public:
  EmbreeScene() = default;
  explicit EmbreeScene(RTCScene scene) : scene_(scene) {}
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&& other) noexcept : scene_(other.scene_) { other.scene_ = nullptr; }
  EmbreeScene& operator=(EmbreeScene&& other) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  RTCScene get() const { return scene_; }

 private:
  RTCScene scene_ = nullptr;
};

/// Per-pixel result of rendering a mesh: z-depth and the unit geometric normal of the hit
/// triangle (world frame, oriented towards the camera). depth 0 = no hit.
struct DepthNormalImage {
  DepthImage depth;
  std::vector<Eigen::Vector3f> normal;  ///< row-major like depth
};

/// A triangle mesh in an Embree BVH. Queries are thread safe (the scene is immutable).
class MeshRaycaster {
 public:
  explicit MeshRaycaster(const TriangleMesh& mesh);
  /// Z-depth image of the mesh seen by the camera, TBB-parallel over 16 x 16 tiles, packets of
  /// 16 rays. Hits farther than max_range_m (along the ray) are dropped (depth 0).
  DepthImage renderDepth(const CameraIntrinsics& camera, const Eigen::Isometry3d& world_from_camera,
                         double max_range_m = 1e9) const;
  DepthNormalImage renderDepthNormal(const CameraIntrinsics& camera,
                                     const Eigen::Isometry3d& world_from_camera,
                                     double max_range_m = 1e9) const;
  /// Distance along the unit direction to the first hit, or +inf. Thread safe.
  double castRay(const Vec3& origin, const Vec3& unit_direction, double max_range_m = 1e9) const;
  /// As castRay, also giving the unit geometric normal of the hit triangle (towards the ray's
  /// origin) when there is a hit. Thread safe.
  double castRay(const Vec3& origin, const Vec3& unit_direction, double max_range_m, Eigen::Vector3f* normal) const;
  /// First hit with distance in [min_range_m, max_range_m]. Thread safe.
  double castRay(const Vec3& origin, const Vec3& unit_direction, double min_range_m, double max_range_m,
                 Eigen::Vector3f* normal) const;
  /// One packet of up to 16 rays sharing a unit direction: bit k of the result is set where ray
  /// k (k < count) meets the mesh between tnear_m[k] and tfar_m[k] from origin_m[k]. Cheaper than
  /// castRay for yes/no questions on coherent rays (any hit ends a ray). Thread safe.
  uint32_t occluded16(int count, const Eigen::Vector3f* origin_m, const Eigen::Vector3f& unit_direction,
                      const float* tnear_m, const float* tfar_m) const;
  RTCScene scene() const { return scene_.get(); }
  const TriangleMesh& mesh() const { return mesh_; }

 private:
  void render(const CameraIntrinsics& camera, const Eigen::Isometry3d& world_from_camera,
              double max_range_m, DepthImage* depth, std::vector<Eigen::Vector3f>* normal) const;
  TriangleMesh mesh_;  // Embree shares (does not copy) the vertex and index buffers
  EmbreeScene scene_;
};

}  // namespace plan3d
