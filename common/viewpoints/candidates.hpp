#pragma once
/// Candidate viewpoints (Plan3D Sec. 4.4, Alg. 2): grown from seed viewpoints through known
/// free space, dense near the ROI and sparse far from it, oriented towards the ROI.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/stop.hpp"
#include "core/camera.hpp"
#include "core/drone.hpp"
#include "core/geometry.hpp"
#include "mapping/voxel_grid.hpp"

namespace plan3d {

struct CandidateParams {
  static constexpr int kDefaultMaxCount = 10000;
  int max_count = kDefaultMaxCount;  ///< growth stops here (Plan3D: 5,000-10,000 candidates)
  int min_count = 1000;        ///< below this (or max_count) after growth, random free positions are added
  double base_step_m = 1.5;    ///< step along the axes at the ROI
  /// The step grows with the distance d from the ROI: step = base_step * (1 + step_growth * d).
  double step_growth = 0.08;
  /// A new position closer than this fraction of its step to an existing candidate is dropped.
  double min_separation = 0.75;
  int random_attempts = 200000;  ///< random positions tried when below min_count
  /// A seed that is not a valid position walks towards the ROI centre (in voxel steps) up to
  /// this far: the initial scan's own positions are rarely known free (a voxel needs 3 misses).
  double seed_walk_m = 80.0;
  /// Orientation noise: std = this times the angular radius (half the angular range) of the ROI
  /// box seen from the view.
  double orientation_std_scale = 1.0;
  uint64_t seed = 1;  ///< also seeds the graph's RRT* (GraphParams::seed)
  DroneModel drone;

  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"max_count", "candidates", "most candidate viewpoints to grow"}, max_count);
    v(Field{"min_count", "min-candidates", "top up with random free positions below this"}, min_count);
    v(Field{"base_step_m", "base-step", "candidate step at the ROI (m)"}, base_step_m);
    v(Field{"step_growth", "step-growth", "step growth per metre from the ROI"}, step_growth);
    v(Field{"min_separation", "", "closer than this fraction of the step to a candidate: dropped"}, min_separation);
    v(Field{"random_attempts", "", "random positions tried when below min_count"}, random_attempts);
    v(Field{"seed_walk_m", "", "a seed walks this far towards the ROI into free space (m)"}, seed_walk_m);
    v(Field{"orientation_std_scale", "orientation-noise",
            "orientation std, in units of the ROI's angular radius seen from the view"},
      orientation_std_scale);
    v(Field{"seed", "seed", "random seed (candidates, orientations, RRT*)"}, seed);
    v(Field{"drone", "", "the drone's box"}, drone);
  }
};

/// Where the drone may be: its box (with margin) in known free space of the grid, inside the
/// flight space, above its minimum altitude, and clear of every no-fly zone.
///
/// NOTE: the free-space part is precomputed as an eroded grid: a voxel is safe when every voxel
/// within ceil(half extent / voxel size) of it on each axis is free, so that a box centred
/// anywhere in a safe voxel touches only free voxels. A check is then one lookup, which is what
/// makes motion checking in steps of 0.1 m and RRT* affordable. It is conservative by less than
/// one voxel. Immutable after construction; thread safe.
class PositionValidator {
 public:
  PositionValidator(const VoxelGrid& grid, const FlightSpace& space, const DroneModel& drone);
  bool valid(const Vec3& p) const {
    if (!space_.allows(p, half_)) return false;
    const Eigen::Vector3i v = grid_.voxelOf(p);
    return safeVoxel(v.x(), v.y(), v.z());
  }
  /// True if a box centred anywhere in grid voxel (x, y, z) touches only free voxels.
  bool safeVoxel(int x, int y, int z) const {
    if (!grid_.contains(x, y, z)) return false;
    const size_t i = grid_.index(x, y, z);
    return (safe_[i >> 6] >> (i & 63)) & 1u;
  }
  const Vec3& halfExtent() const { return half_; }
  const VoxelGrid& grid() const { return grid_; }
  const FlightSpace& space() const { return space_; }
  size_t safeVoxels() const { return safe_count_; }

 private:
  const VoxelGrid& grid_;
  FlightSpace space_;
  Vec3 half_;
  std::vector<uint64_t> safe_;  // bit per grid voxel
  size_t safe_count_ = 0;
};

struct CandidateSet {
  std::vector<ViewPose> views;
  size_t from_growth = 0;
  size_t from_random = 0;
  size_t seeds_used = 0;
  size_t seeds_dropped = 0;  ///< seeds with no valid position within seed_walk_m
};

/// The orientation of a view at `position`: towards the ROI centre plus zero-mean Gaussian
/// yaw and pitch offsets whose std is (scale times) the angular radius of the ROI box seen from
/// there; roll 0, pitch clamped to [-90 deg, 0].
ViewPose sampleOrientation(const Vec3& position, const Box3& roi, double std_scale, std::mt19937_64& rng);

/// Alg. 2: a best-first front from the seeds (closest to the ROI first) steps along the six axis
/// directions; positions that are invalid or too close to a candidate are dropped. Deterministic
/// for params.seed. NOT thread safe (uses no shared state, but is serial by design).
/// Throws Stopped ("candidates") when `stop` says so.
CandidateSet generateCandidates(const PositionValidator& validator, const Region& roi,
                                const std::vector<ViewPose>& seeds, const CandidateParams& params,
                                const StopToken& stop = {});

}  // namespace plan3d
