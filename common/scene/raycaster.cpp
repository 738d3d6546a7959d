#include "scene/raycaster.hpp"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "core/parallel.hpp"

namespace plan3d {
namespace {

void embreeError(void* /*user*/, RTCError code, const char* message) {
  // Embree errors are programmer errors here (bad buffers, uncommitted scenes): report loudly.
  std::fprintf(stderr, "embree error %d: %s\n", static_cast<int>(code), message ? message : "");
}

constexpr int kTile = 16;

}  // namespace

RTCDevice embreeDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (d == nullptr) throw std::runtime_error("cannot create the Embree device");
    rtcSetDeviceErrorFunction(d, embreeError, nullptr);
    enableFlushDenormalsInWorkers();
    return d;
  }();
  return device;
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
}

EmbreeScene& EmbreeScene::operator=(EmbreeScene&& other) noexcept {
  if (this != &other) {
    if (scene_) rtcReleaseScene(scene_);
    scene_ = other.scene_;
    other.scene_ = nullptr;
  }
  return *this;
}

MeshRaycaster::MeshRaycaster(const TriangleMesh& mesh) : mesh_(mesh) {
  RTCDevice device = embreeDevice();
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree-owned buffers: they come padded as its SSE loads require.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                        mesh_.vertices_m.size()));
  for (size_t i = 0; i < mesh_.vertices_m.size(); ++i) {
    v[3 * i + 0] = mesh_.vertices_m[i].x();
    v[3 * i + 1] = mesh_.vertices_m[i].y();
    v[3 * i + 2] = mesh_.vertices_m[i].z();
  }
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
                                                             mesh_.triangles.size()));
  for (size_t i = 0; i < mesh_.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh_.triangles[i][k];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  // Queries on an uncommitted scene silently return no hits: commit before any use.
  rtcCommitScene(scene);
  scene_ = EmbreeScene(scene);
}

double MeshRaycaster::castRay(const Vec3& origin, const Vec3& d, double max_range_m) const {
  return castRay(origin, d, max_range_m, nullptr);
}

double MeshRaycaster::castRay(const Vec3& origin, const Vec3& d, double max_range_m,
                              Eigen::Vector3f* normal) const {
  return castRay(origin, d, 0.0, max_range_m, normal);
}

double MeshRaycaster::castRay(const Vec3& origin, const Vec3& d, double min_range_m, double max_range_m,
                              Eigen::Vector3f* normal) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = static_cast<float>(min_range_m);
  rh.ray.tfar = static_cast<float>(std::min(max_range_m, 1e30));
  rh.ray.mask = 0xFFFFFFFF;
  rh.ray.time = 0.f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_.get(), &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::numeric_limits<double>::infinity();
  if (normal) {
    Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    if (n.dot(d.cast<float>()) > 0) n = -n;
    const float len = n.norm();
    *normal = len > 0 ? Eigen::Vector3f(n / len) : n;
  }
  return static_cast<double>(rh.ray.tfar);
}

uint32_t MeshRaycaster::occluded16(int count, const Eigen::Vector3f* origin, const Eigen::Vector3f& d,
                                   const float* tnear, const float* tfar) const {
  if (count <= 0) return 0;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // NOTE: not COHERENT. With that hint Embree 3.13's rtcOccluded16 missed hits of packets whose
  // rays share a direction but not an origin: on the Den Haag window 3% of the surface cells were
  // judged exposed that single rays find hidden (not reproduced on synthetic boxes, see
  // test_raycaster). INCOHERENT agrees with single rays to 0.015% there.
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  alignas(64) RTCRay16 ray;
  alignas(64) int valid[16];
  for (int k = 0; k < 16; ++k) {
    const int i = std::min(k, count - 1);  // idle lanes repeat the last ray
    valid[k] = k < count ? -1 : 0;
    ray.org_x[k] = origin[i].x();
    ray.org_y[k] = origin[i].y();
    ray.org_z[k] = origin[i].z();
    ray.dir_x[k] = d.x();
    ray.dir_y[k] = d.y();
    ray.dir_z[k] = d.z();
    ray.tnear[k] = tnear[i];
    ray.tfar[k] = tfar[i];
    ray.mask[k] = 0xFFFFFFFF;
    ray.time[k] = 0.f;
    ray.flags[k] = 0;
  }
  rtcOccluded16(valid, scene_.get(), &context, &ray);
  uint32_t hit = 0;
  for (int k = 0; k < count; ++k)
    if (ray.tfar[k] == -std::numeric_limits<float>::infinity()) hit |= 1u << k;  // Embree's mark for a hit
  return hit;
}

void MeshRaycaster::render(const CameraIntrinsics& camera, const Eigen::Isometry3d& world_from_camera,
                           double max_range_m, DepthImage* depth,
                           std::vector<Eigen::Vector3f>* normal) const {
  *depth = DepthImage(camera.width_px, camera.height_px);
  if (normal) normal->assign(camera.pixelCount(), Eigen::Vector3f::Zero());
  const Eigen::Matrix3f rot = world_from_camera.linear().cast<float>();
  const Eigen::Vector3f org = world_from_camera.translation().cast<float>();
  const int tiles_x = (camera.width_px + kTile - 1) / kTile;
  const int tiles_y = (camera.height_px + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 0, tiles_x), [&](const auto& range) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (int ty = range.rows().begin(); ty < range.rows().end(); ++ty) {
      for (int tx = range.cols().begin(); tx < range.cols().end(); ++tx) {
        const int u0 = tx * kTile;
        for (int v = ty * kTile; v < std::min((ty + 1) * kTile, camera.height_px); ++v) {
          // One packet = one row of the tile (coherent rays).
          for (int k = 0; k < 16; ++k) {
            const int u = u0 + k;
            valid[k] = u < camera.width_px ? -1 : 0;
            // Unnormalised direction with camera z = 1: Embree's t is then the z-depth.
            const Eigen::Vector3f d = rot * camera.rayCamera(std::min(u, camera.width_px - 1), v).cast<float>();
            setPacketRay(rh, k, org, d, 0.f, static_cast<float>(std::min(max_range_m / d.norm(), 1e30)));
          }
          rtcIntersect16(valid, scene_.get(), &context, &rh);
          for (int k = 0; k < 16; ++k) {
            const int u = u0 + k;
            if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
            depth->at(u, v) = rh.ray.tfar[k];
            if (normal) {
              Eigen::Vector3f n(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]);
              const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
              if (n.dot(d) > 0) n = -n;
              const float len = n.norm();
              (*normal)[static_cast<size_t>(v) * camera.width_px + u] = len > 0 ? Eigen::Vector3f(n / len) : n;
            }
          }
        }
      }
    }
  });
}

DepthImage MeshRaycaster::renderDepth(const CameraIntrinsics& camera,
                                      const Eigen::Isometry3d& world_from_camera,
                                      double max_range_m) const {
  DepthImage depth;
  render(camera, world_from_camera, max_range_m, &depth, nullptr);
  return depth;
}

DepthNormalImage MeshRaycaster::renderDepthNormal(const CameraIntrinsics& camera,
                                                  const Eigen::Isometry3d& world_from_camera,
                                                  double max_range_m) const {
  DepthNormalImage out;
  render(camera, world_from_camera, max_range_m, &out.depth, &out.normal);
  return out;
}

}  // namespace plan3d
