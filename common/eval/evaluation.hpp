#pragma once
/// Evaluation as in Plan3D Sec. 5.1 / 5.4: render depth at the plan's capture views from the
/// ground-truth mesh, fuse it into a point cloud (3 agreeing measurements, limited distance and
/// incidence), and score it against the mesh (Tanks and Temples, Knapitsch et al. 2017):
/// precision, recall and F-score at a distance threshold, both clouds resampled on a grid.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "scene/raycaster.hpp"

namespace plan3d {

using PointCloud = std::vector<Eigen::Vector3f>;

struct FusionParams {
  double max_distance_m = 40.0;     ///< depth beyond this is too noisy for MVS: dropped
  double max_incidence_deg = 80.0;  ///< grazing measurements dropped
  /// Measurements agree when they fall in the same cell of this size (or a neighbouring one).
  double agree_radius_m = 0.05;
  int min_views = 3;                ///< a point needs this many images that agree on it
  int pixel_stride = 1;             ///< use every n-th pixel (1: all)
  /// Depth noise of multi-view stereo: sigma = noise_per_m2 * depth^2 / max(cos(incidence), 0.2).
  /// NOTE: 2e-4 gives 2.6 cm at 11.5 m, where the information model's resolution factor starts to
  /// decay (6 px per 0.2 m voxel), and 18 cm at 30 m. 0: the rendered depth as is. Seeded.
  double noise_per_m2 = 2e-4;
  /// Measurements whose expected error (sigma, m) is at most this are precise. A kept cell with
  /// precise measurements is their mean; a cell with only noisier ones adds its mean only where no
  /// precise point lies within min(2 sigma, noisy_reach_m): a plan that also sees a wall up close
  /// is not charged for the noise of its distant views of it. 0: one tier (every measurement
  /// counts alike). Default: half of delta (0.1 m).
  double precise_sigma_m = 0.05;
  double noisy_reach_m = 0.3;
  uint64_t seed = 1;
  /// Images rendered and summed before their cells are merged: memory grows with it (all images
  /// at once took 13.4 GB at 893 captures, bench/eval_memory.sh), the fused cloud does not depend on it.
  int batch_images = 64;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"max_distance_m", "max-distance", "fusion: drop depth beyond (m)"}, max_distance_m);
    v(Field{"max_incidence_deg", "max-incidence", "fusion: drop more grazing measurements (deg)"}, max_incidence_deg);
    v(Field{"agree_radius_m", "", "fusion: agreement cell (m)"}, agree_radius_m);
    v(Field{"min_views", "min-views", "fusion: images that must agree on a point"}, min_views);
    v(Field{"pixel_stride", "", "use every n-th pixel"}, pixel_stride);
    v(Field{"noise_per_m2", "depth-noise", "stereo depth noise: sigma = this * depth^2 (0: exact depth)"},
      noise_per_m2);
    v(Field{"precise_sigma_m", "precise-sigma",
            "fusion: measurements with expected error up to this are precise and take over from noisier ones "
            "nearby (m; 0: one tier)"},
      precise_sigma_m);
    v(Field{"noisy_reach_m", "", "fusion: reach of a precise point over noisy ones (m)"}, noisy_reach_m);
    v(Field{"seed", "noise-seed", "seed of the depth noise (another seed: another draw of the same noise)"}, seed);
    v(Field{"batch_images", "", "fusion: images summed before a merge (memory; the result does not depend on it)"},
      batch_images);
  }
};

struct EvalParams {
  double voxel_m = 0.05;      ///< resampling grid: half the 0.2 m map voxel (Plan3D Sec. 5.4)
  double delta_m = 0.1;       ///< distance threshold of precision and recall
  double gt_spacing_m = 0.01; ///< ground-truth sample spacing (well under the grid)
  FusionParams fusion;
  CameraIntrinsics camera;  ///< the flight camera (set by the caller, not a field)
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"voxel_m", "voxel", "resampling grid (m)"}, voxel_m);
    v(Field{"delta_m", "delta", "precision/recall distance threshold (m)"}, delta_m);
    v(Field{"gt_spacing_m", "gt-spacing", "ground-truth sampling step (m)"}, gt_spacing_m);
    v(Field{"fusion", "", "fusion"}, fusion);
  }
};

/// Multi-view stereo's depth error (sigma of z, m) at depth z: noise_per_m2 * z^2, divided by
/// max(cos(incidence), 0.2) (FusionParams::noise_per_m2). One model for the evaluation's fusion
/// and the simulated drone's camera.
inline double stereoDepthSigma(double noise_per_m2, double depth_m, double cos_incidence = 1.0) {
  return noise_per_m2 * depth_m * depth_m / std::max(cos_incidence, 0.2);
}

/// Adds stereo-like noise to a depth image: every measured pixel's z gets Gaussian noise of sigma
/// stereoDepthSigma(noise_per_m2, z) (the incidence is not known from depth alone: cos 1). A depth
/// pushed to 0 or below becomes no measurement (0). Seeded: a seed gives the same draw on every run.
void addStereoNoise(DepthImage& depth, double noise_per_m2, uint64_t seed);

/// Depth images at the views, back-projected (within the distance and incidence limits) and
/// fused: a point survives where at least min_views different images put a point in its cell or
/// a neighbouring one (measurements of either tier count); the fused point is the mean of the
/// cell's precise measurements, and noisy-only cells fill in only where the precise ones leave no
/// surface nearby (FusionParams::precise_sigma_m). TBB-parallel. Thread safe.
PointCloud fuseViews(const MeshRaycaster& scene, const std::vector<ViewPose>& views, const EvalParams& params,
                     size_t* raw_points = nullptr);

/// Points on the mesh surface inside the region: every triangle sampled in rows parallel to its
/// longest edge, neighbours at most spacing_m apart (samples in proportion to the area, also on
/// slivers). Deterministic.
PointCloud sampleSurface(const TriangleMesh& mesh, const Region& region, double spacing_m);

/// sampleSurface followed by voxelResample(voxel_m), without holding the samples: blocks of
/// triangles of about block_samples samples are summed into cells as they are sampled, and the
/// blocks' cell sums merged. Reports the number of samples and their mean nearest-neighbour
/// distance (measured on the samples of up to 8 blocks spread over the mesh). Deterministic.
PointCloud sampleSurfaceResampled(const TriangleMesh& mesh, const Region& region, double spacing_m, double voxel_m,
                                  size_t* samples, double* mean_spacing_m, size_t block_samples = 1000000);

/// The mean of the points in each cell of the grid, one point per occupied cell.
PointCloud voxelResample(const PointCloud& points, double voxel_m);

/// Points inside the region.
PointCloud crop(const PointCloud& points, const Region& region);

/// The points from which some direction (of 26) leaves `box` without meeting the mesh: surface
/// a camera outside can see. Faces inside closed solids or between touching buildings are not.
PointCloud exposedOnly(const PointCloud& points, const MeshRaycaster& scene, const Box3& box);

struct Scores {
  double precision = 0;  ///< percent of reconstructed points within delta of the ground truth
  double recall = 0;     ///< percent of ground-truth points within delta of the reconstruction
  double fscore = 0;     ///< 2 P R / (P + R)
  size_t reconstructed_points = 0;
  size_t ground_truth_points = 0;
};

/// Precision, recall and F-score of two (already resampled) clouds. TBB-parallel.
/// Recall is over `ground_truth`; precision is distance to `precision_reference` when given (the
/// whole surface, where `ground_truth` keeps only what a camera can see: a reconstructed point on
/// a real surface is precise even where the exposure test drops that surface from recall).
Scores scoreClouds(const PointCloud& reconstruction, const PointCloud& ground_truth, double delta_m,
                   const PointCloud* precision_reference = nullptr);

/// Mean distance from each point to its nearest other point (to check a sampling density).
double meanNearestNeighbour(const PointCloud& points, size_t max_queries = 20000);

}  // namespace plan3d
