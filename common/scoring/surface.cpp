#include "scoring/surface.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>

namespace plan3d {
namespace {

constexpr uint64_t kCoordMask = (1ull << 20) - 1;

// Face key: axis (2 bits), side (1 bit), slice, v, u (20 bits each): sorting groups a plane's
// faces by row.
uint64_t packFace(int axis, int side, int slice, int v, int u) {
  return (uint64_t(axis) << 61) | (uint64_t(side > 0 ? 1 : 0) << 60) | (uint64_t(slice) << 40) |
         (uint64_t(v) << 20) | uint64_t(u);
}

bool isFree(VoxelState s) { return s == VoxelState::kFree; }

void unpackFace(uint64_t key, int* axis, int* side, int* slice, int* v, int* u) {
  *axis = static_cast<int>(key >> 61);
  *side = ((key >> 60) & 1) ? 1 : -1;
  *slice = static_cast<int>((key >> 40) & kCoordMask);
  *v = static_cast<int>((key >> 20) & kCoordMask);
  *u = static_cast<int>(key & kCoordMask);
}

// The non-free voxel behind a face.
Eigen::Vector3i voxelOfFace(int axis, int slice, int v, int u) {
  Eigen::Vector3i c;
  c[axis] = slice;
  c[(axis + 1) % 3] = u;
  c[(axis + 2) % 3] = v;
  return c;
}

}  // namespace

ObservableSurface::ObservableSurface(const VoxelGrid& grid, const Region& roi)
    : grid_(grid),
      origin_m_(grid.minCorner()),
      inv_resolution_(1.0 / grid.resolution()),
      origin_f_(origin_m_.cast<float>()),
      inv_resolution_f_(static_cast<float>(inv_resolution_)) {
  const std::vector<uint64_t> faces = collectFaces();
  collectRoiVoxels(faces, roi);
  mergeRects(faces);
  buildFaceTable();
  computeMapNormals();
  buildScene();
}

// Every face between a free voxel and a non-free neighbour, sorted, found brick by brick: inside
// a uniform brick there are none, so only its boundary layers are looked at.
std::vector<uint64_t> ObservableSurface::collectFaces() const {
  const Eigen::Vector3i dims = grid_.dims();
  const Eigen::Vector3i bdims = grid_.brickDims();
  constexpr int B = VoxelGrid::kBrick;
  tbb::enumerable_thread_specific<std::vector<uint64_t>> local_faces;
  tbb::parallel_for(0, bdims.z(), [&](int bz) {
    std::vector<uint64_t>& faces = local_faces.local();
    for (int by = 0; by < bdims.y(); ++by) {
      for (int bx = 0; bx < bdims.x(); ++bx) {
        const Eigen::Vector3i b(bx, by, bz);
        VoxelState state;
        const bool uniform = grid_.brickUniform(bx, by, bz, &state);
        for (int axis = 0; axis < 3; ++axis) {
          const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
          for (int side : {+1, -1}) {
            Eigen::Vector3i lo = b * B, hi = ((b + Eigen::Vector3i::Ones()) * B).cwiseMin(dims) - Eigen::Vector3i::Ones();
            if (uniform) {
              if (!isFree(state)) continue;  // faces belong to the free voxel's brick
              Eigen::Vector3i nb = b;
              nb[axis] += side;
              if (nb[axis] < 0 || nb[axis] >= bdims[axis]) continue;
              VoxelState ns;
              if (grid_.brickUniform(nb.x(), nb.y(), nb.z(), &ns) && isFree(ns)) continue;
              // Only the layer that touches the neighbour brick.
              if (side > 0) lo[axis] = hi[axis]; else hi[axis] = lo[axis];
            }
            for (int z = lo.z(); z <= hi.z(); ++z)
              for (int y = lo.y(); y <= hi.y(); ++y)
                for (int x = lo.x(); x <= hi.x(); ++x) {
                  Eigen::Vector3i n(x, y, z);
                  n[axis] += side;
                  if (n[axis] < 0 || n[axis] >= dims[axis]) continue;
                  if (!isFree(grid_.at(x, y, z)) || isFree(grid_.at(n.x(), n.y(), n.z()))) continue;
                  faces.push_back(packFace(axis, side, n[axis], n[va], n[ua]));
                }
          }
        }
      }
    }
  });
  std::vector<uint64_t> faces;
  for (auto& f : local_faces) faces.insert(faces.end(), f.begin(), f.end());
  tbb::parallel_sort(faces.begin(), faces.end());
  return faces;
}

// The ROI voxels behind the faces get ids, in grid-index order.
void ObservableSurface::collectRoiVoxels(const std::vector<uint64_t>& faces, const Region& roi) {
  tbb::enumerable_thread_specific<std::vector<size_t>> local;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, faces.size(), 4096), [&](const auto& r) {
    auto& out = local.local();
    for (size_t i = r.begin(); i < r.end(); ++i) {
      int axis, side, slice, v, u;
      unpackFace(faces[i], &axis, &side, &slice, &v, &u);
      const Eigen::Vector3i c = voxelOfFace(axis, slice, v, u);
      if (roi.contains(grid_.center(c.x(), c.y(), c.z()))) out.push_back(grid_.index(c.x(), c.y(), c.z()));
    }
  });
  for (auto& l : local) surface_grid_index_.insert(surface_grid_index_.end(), l.begin(), l.end());
  tbb::parallel_sort(surface_grid_index_.begin(), surface_grid_index_.end());
  surface_grid_index_.erase(std::unique(surface_grid_index_.begin(), surface_grid_index_.end()),
                            surface_grid_index_.end());
}

// Greedy merge of the sorted faces: runs of faces along u in a row, stacked over consecutive rows
// of equal runs.
void ObservableSurface::mergeRects(const std::vector<uint64_t>& faces) {
  for (size_t i = 0; i < faces.size();) {
    const uint64_t plane = faces[i] >> 40;
    size_t j = i;
    while (j < faces.size() && (faces[j] >> 40) == plane) ++j;
    std::vector<uint32_t> open;  // rects of the previous row, by u0
    int prev_v = -2;
    for (size_t k = i; k < j;) {
      int axis, side, slice, v, u;
      unpackFace(faces[k], &axis, &side, &slice, &v, &u);
      std::vector<uint32_t> next_open;
      size_t o = 0;
      const bool adjacent = (v == prev_v + 1);
      while (k < j) {
        int a2, s2, sl2, v2, u0;
        unpackFace(faces[k], &a2, &s2, &sl2, &v2, &u0);
        if (v2 != v) break;
        int u1 = u0;
        ++k;
        while (k < j) {
          int a3, s3, sl3, v3, u3;
          unpackFace(faces[k], &a3, &s3, &sl3, &v3, &u3);
          if (v3 != v || u3 != u1 + 1) break;
          u1 = u3;
          ++k;
        }
        // Continue the previous row's rect with the same run, if any.
        uint32_t found = kNone;
        if (adjacent) {
          while (o < open.size() && rects_[open[o]].u0 < u0) ++o;
          if (o < open.size() && rects_[open[o]].u0 == u0 && rects_[open[o]].u1 == u1) found = open[o];
        }
        if (found != kNone) {
          rects_[found].v1 = v;
        } else {
          found = static_cast<uint32_t>(rects_.size());
          rects_.push_back({static_cast<uint8_t>(axis), static_cast<int8_t>(side), slice, u0, u1, v, v, 0});
        }
        next_open.push_back(found);
      }
      open.swap(next_open);
      prev_v = v;
    }
    i = j;
  }
}

// Face table: the surface id behind every cell of every rect.
void ObservableSurface::buildFaceTable() {
  uint32_t offset = 0;
  for (Rect& r : rects_) {
    r.table_offset = offset;
    offset += static_cast<uint32_t>((r.u1 - r.u0 + 1) * (r.v1 - r.v0 + 1));
  }
  face_surface_id_.resize(offset);
  tbb::parallel_for(size_t(0), rects_.size(), [&](size_t ri) {
    const Rect& r = rects_[ri];
    for (int u = r.u0; u <= r.u1; ++u)
      for (int v = r.v0; v <= r.v1; ++v) {
        const Eigen::Vector3i c = voxelOfFace(r.axis, r.slice, v, u);
        face_surface_id_[r.table_offset + static_cast<size_t>(u - r.u0) * (r.v1 - r.v0 + 1) + (v - r.v0)] =
            idOfGridIndex(grid_.index(c.x(), c.y(), c.z()));
      }
  });
}

// Map normals: towards the free voxels among the 26 neighbours.
void ObservableSurface::computeMapNormals() {
  map_normal_.resize(surface_grid_index_.size());
  unknown_.resize(surface_grid_index_.size());
  tbb::parallel_for(size_t(0), surface_grid_index_.size(), [&](size_t id) {
    const Eigen::Vector3i c = grid_.coordsOf(surface_grid_index_[id]);
    unknown_[id] = grid_.at(c.x(), c.y(), c.z()) == VoxelState::kUnknown;
    Eigen::Vector3f n = Eigen::Vector3f::Zero();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx | dy | dz) == 0) continue;
          if (isFree(grid_.atOrUnknown(c.x() + dx, c.y() + dy, c.z() + dz)))
            n += Eigen::Vector3f(dx, dy, dz).normalized();
        }
    const float len = n.norm();
    map_normal_[id] = len > 1e-6f ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0, 0, 1);
  });
}

// The Embree scene: one quad per rect.
void ObservableSurface::buildScene() {
  RTCDevice device = embreeDevice();
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), 4 * std::max<size_t>(rects_.size(), 1)));
  auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                                                            4 * sizeof(uint32_t), std::max<size_t>(rects_.size(), 1)));
  const Vec3 origin = grid_.minCorner();
  const double res = grid_.resolution();
  tbb::parallel_for(size_t(0), rects_.size(), [&](size_t ri) {
    const Rect& r = rects_[ri];
    const int ua = (r.axis + 1) % 3, va = (r.axis + 2) % 3;
    const double plane = origin[r.axis] + (r.side > 0 ? r.slice : r.slice + 1) * res;
    const double u_lo = origin[ua] + r.u0 * res, u_hi = origin[ua] + (r.u1 + 1) * res;
    const double v_lo = origin[va] + r.v0 * res, v_hi = origin[va] + (r.v1 + 1) * res;
    const double uv[4][2] = {{u_lo, v_lo}, {u_hi, v_lo}, {u_hi, v_hi}, {u_lo, v_hi}};
    for (int k = 0; k < 4; ++k) {
      float* p = vb + 3 * (4 * ri + k);
      p[r.axis] = static_cast<float>(plane);
      p[ua] = static_cast<float>(uv[k][0]);
      p[va] = static_cast<float>(uv[k][1]);
      ib[4 * ri + k] = static_cast<uint32_t>(4 * ri + k);
    }
  });
  if (rects_.empty()) {  // Embree wants at least one primitive: a degenerate, unhittable quad
    for (int k = 0; k < 12; ++k) vb[k] = 0;
    for (int k = 0; k < 4; ++k) ib[k] = 0;
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  scene_ = EmbreeScene(scene);
}

Vec3 ObservableSurface::centerOf(uint32_t id) const {
  const Eigen::Vector3i c = grid_.coordsOf(surface_grid_index_[id]);
  return grid_.center(c.x(), c.y(), c.z());
}

uint32_t ObservableSurface::idOfGridIndex(size_t grid_index) const {
  auto it = std::lower_bound(surface_grid_index_.begin(), surface_grid_index_.end(), grid_index);
  if (it == surface_grid_index_.end() || *it != grid_index) return kNone;
  return static_cast<uint32_t>(it - surface_grid_index_.begin());
}

Eigen::Vector3i ObservableSurface::voxelAt(uint32_t ri, const Vec3& p) const {
  const Rect& r = rects_[ri];
  const int ua = (r.axis + 1) % 3, va = (r.axis + 2) % 3;
  Eigen::Vector3i c;
  c[r.axis] = r.slice;
  c[ua] = std::clamp(static_cast<int>(std::floor((p[ua] - origin_m_[ua]) * inv_resolution_)), r.u0, r.u1);
  c[va] = std::clamp(static_cast<int>(std::floor((p[va] - origin_m_[va]) * inv_resolution_)), r.v0, r.v1);
  return c;
}

size_t ObservableSurface::memoryBytes() const {
  return surface_grid_index_.capacity() * sizeof(size_t) + map_normal_.capacity() * sizeof(Eigen::Vector3f) +
         unknown_.capacity() +
         rects_.capacity() * sizeof(Rect) + face_surface_id_.capacity() * sizeof(uint32_t) +
         rects_.size() * (4 * 3 * sizeof(float) + 4 * sizeof(uint32_t));
}

}  // namespace plan3d
