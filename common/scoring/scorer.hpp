#pragma once
/// Scoring candidate views by ray casting into the occupancy map (Plan3D Sec. 4.4): one ray per
/// pixel; the first non-free voxel (occupied or unknown) a ray meets within the max range is
/// observed; ROI voxels get vi (Eq. 7), the largest over the pixels that see them.

#include <tbb/enumerable_thread_specific.h>

#include <functional>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/stop.hpp"
#include "mapping/occupancy_map.hpp"
#include "scene/raycaster.hpp"
#include "scoring/information.hpp"
#include "scoring/observations.hpp"
#include "scoring/surface.hpp"

namespace plan3d {

struct ScoringStats {
  size_t views = 0;
  size_t rays = 0;         ///< one per pixel
  size_t mesh_rays = 0;    ///< normal lookups in the mesh (rays that met an ROI voxel)
  size_t roi_hits = 0;
  double seconds = 0;
  double raysPerSecond() const { return seconds > 0 ? rays / seconds : 0.0; }
};

/// Where incidence angles come from: the normal of the mesh surface hit by the same pixel
/// (view-dependent, with the crease rule), or without a mesh the map normal of the voxel.
enum class NormalSource { kMesh, kMap };
const char* toString(NormalSource s);

/// The fast scorer: Embree first-hit queries against the free/non-free boundary, packets of 16,
/// TBB-parallel over views, per-thread accumulators. Thread safe.
class RaycastScorer {
 public:
  /// @param normals_mesh the (initial) reconstruction mesh for normals; nullptr: map normals.
  RaycastScorer(const ObservableSurface& surface, const InfoParams& params, const MeshRaycaster* normals_mesh);
  ~RaycastScorer();

  ViewObservations score(const ViewPose& view, ScoringStats* stats = nullptr) const;
  /// All views, in parallel. progress(done, total) is called from worker threads, serialised.
  /// Throws Stopped ("scoring") when `stop` says so, seen between views.
  std::vector<ViewObservations> scoreAll(const std::vector<ViewPose>& views, ScoringStats* stats = nullptr,
                                         const std::function<void(size_t, size_t)>& progress = {},
                                         const StopToken& stop = {}) const;

  NormalSource normalSource() const { return mesh_ ? NormalSource::kMesh : NormalSource::kMap; }
  const InfoParams& params() const { return params_; }
  const ObservableSurface& surface() const { return surface_; }
  /// Coarse cell of a grid voxel (for matchability).
  uint32_t coarseCellOf(const Eigen::Vector3i& voxel) const;

 private:
  struct Scratch;
  Scratch& scratch() const;

  const ObservableSurface& surface_;
  InfoParams params_;
  const MeshRaycaster* mesh_;
  Eigen::Vector3i coarse_dims_;
  int coarse_shift_ = 2;
  std::vector<Eigen::Vector3f> unit_rays_;  // per pixel, camera frame
  mutable tbb::enumerable_thread_specific<std::unique_ptr<Scratch>> scratch_;
};

/// The slow reference: OctoMap castRay per pixel through the map (stopping at unknown voxels),
/// single Embree rays into the mesh. Same information model; for tests. Thread safe.
class ReferenceScorer {
 public:
  ReferenceScorer(const OccupancyMap& map, const ObservableSurface& surface, const InfoParams& params,
                  const MeshRaycaster* normals_mesh);
  ViewObservations score(const ViewPose& view) const;

 private:
  const OccupancyMap& map_;
  const ObservableSurface& surface_;
  InfoParams params_;
  const MeshRaycaster* mesh_;
  Eigen::Vector3i coarse_dims_;
};

}  // namespace plan3d
