#pragma once
/// What a ray from free space can observe: the faces between known-free voxels and the rest
/// (occupied or unknown), merged into rectangles and put into an Embree BVH, so that the first
/// non-free voxel along a ray is one Embree first-hit query.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/voxel_grid.hpp"
#include "scene/raycaster.hpp"

namespace plan3d {

/// The free/non-free boundary of a voxel grid and the ROI voxels on it.
/// Immutable after construction; all queries are thread safe.
class ObservableSurface {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;

  /// A face rectangle on the plane between slices of `axis`: the non-free voxels are at index
  /// `slice` along the axis, the free ones at slice - side; cells [u0, u1] x [v0, v1] on the
  /// other two axes ((axis + 1) % 3 and (axis + 2) % 3).
  struct Rect {
    uint8_t axis;
    int8_t side;  ///< +1: rays cross it travelling towards +axis; -1: towards -axis
    int32_t slice;
    int32_t u0, u1, v0, v1;
    uint32_t table_offset;  ///< first cell in the face table (row-major in u, then v)
  };

  ObservableSurface(const VoxelGrid& grid, const Region& roi);

  const VoxelGrid& grid() const { return grid_; }
  /// ROI voxels that are non-free and have a free face neighbour: the only ones a ray from free
  /// space can meet. Ids 0 .. size()-1, in grid-index order.
  size_t size() const { return surface_grid_index_.size(); }
  size_t gridIndexOf(uint32_t id) const { return surface_grid_index_[id]; }
  Vec3 centerOf(uint32_t id) const;
  /// Unit normal estimated from the map: towards the free voxels around it.
  const Eigen::Vector3f& mapNormal(uint32_t id) const { return map_normal_[id]; }
  /// Whether the voxel is unknown (a frontier voxel), not occupied.
  bool isUnknown(uint32_t id) const { return unknown_[id] != 0; }
  /// The surface id of a grid voxel, or kNone if it is not an ROI surface voxel.
  uint32_t idOfGridIndex(size_t grid_index) const;

  /// The rectangles, as quads (geometry 0, primitive = rectangle index) of an Embree scene.
  RTCScene scene() const { return scene_.get(); }
  const Rect& rect(uint32_t i) const { return rects_[i]; }
  size_t rectCount() const { return rects_.size(); }
  size_t faceCount() const { return face_surface_id_.size(); }

  /// The non-free voxel (grid coordinates) behind rectangle `r` where a ray hits it at point p.
  Eigen::Vector3i voxelAt(uint32_t r, const Vec3& p) const;
  Eigen::Vector3i voxelAt(uint32_t r, const Eigen::Vector3f& p) const {
    const Rect& R = rects_[r];
    const int ua = (R.axis + 1) % 3, va = (R.axis + 2) % 3;
    Eigen::Vector3i c;
    c[R.axis] = R.slice;
    c[ua] = std::clamp(static_cast<int>(std::floor((p[ua] - origin_f_[ua]) * inv_resolution_f_)), R.u0, R.u1);
    c[va] = std::clamp(static_cast<int>(std::floor((p[va] - origin_f_[va]) * inv_resolution_f_)), R.v0, R.v1);
    return c;
  }
  /// Its surface id (kNone outside the ROI).
  uint32_t surfaceIdAt(uint32_t r, const Eigen::Vector3i& voxel) const {
    const Rect& R = rects_[r];
    const int u = voxel[(R.axis + 1) % 3], v = voxel[(R.axis + 2) % 3];
    return face_surface_id_[R.table_offset + static_cast<size_t>(u - R.u0) * (R.v1 - R.v0 + 1) + (v - R.v0)];
  }
  size_t memoryBytes() const;

 private:
  // The construction, step by step (each uses what the ones before it made).
  std::vector<uint64_t> collectFaces() const;  // free/non-free faces, packed and sorted
  void collectRoiVoxels(const std::vector<uint64_t>& faces, const Region& roi);  // surface_grid_index_
  void mergeRects(const std::vector<uint64_t>& faces);                           // rects_
  void buildFaceTable();                                                         // face_surface_id_
  void computeMapNormals();                                                      // map_normal_, unknown_
  void buildScene();                                                             // scene_

  const VoxelGrid& grid_;
  Vec3 origin_m_;            // the grid's minimum corner
  double inv_resolution_;
  Eigen::Vector3f origin_f_;
  float inv_resolution_f_;
  std::vector<size_t> surface_grid_index_;  // sorted
  std::vector<Eigen::Vector3f> map_normal_;
  std::vector<uint8_t> unknown_;  // per id: 1 where the voxel is unknown
  std::vector<Rect> rects_;
  std::vector<uint32_t> face_surface_id_;
  EmbreeScene scene_;
};

}  // namespace plan3d
