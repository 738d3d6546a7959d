#pragma once
/// The occupancy map of Plan3D (Sec. 3 and Sec. 7): an OctoMap tree at 0.2 m with a beam sensor
/// model, built from depth images or point clouds.

#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "mapping/observed_octree.hpp"

namespace plan3d {

struct MapParams {
  // Plan3D Sec. 7: 0.2 m voxels; beam model with hit 0.7, miss 0.4, clamped to [0.12, 0.97];
  // a voxel below 0.25 is free.
  static constexpr double kDefaultResolution_m = 0.2;
  static constexpr double kDefaultProbHit = 0.7;
  static constexpr double kDefaultProbMiss = 0.4;
  static constexpr double kDefaultClampMin = 0.12;
  static constexpr double kDefaultClampMax = 0.97;
  static constexpr double kDefaultFreeBelow = 0.25;
  // Beyond this range a measurement only clears space up to it (stereo depth degrades with
  // distance); 120 m covers a building-scale scene seen from its initial circle.
  static constexpr double kDefaultMaxRange_m = 120.0;

  double resolution_m = kDefaultResolution_m;
  double prob_hit = kDefaultProbHit;
  double prob_miss = kDefaultProbMiss;
  double clamp_min = kDefaultClampMin;
  double clamp_max = kDefaultClampMax;
  double free_below = kDefaultFreeBelow;  ///< occupancy probability under which a voxel is free
  double max_range_m = kDefaultMaxRange_m;
  /// If set, only voxels inside `bounds` are updated (rays are clipped to it). Planning never
  /// looks outside the flight space and the ROI, so the pipeline bounds the map by them; the
  /// unbounded default equals OctoMap's insertPointCloud.
  bool bounded = false;
  Box3 bounds;

  /// Throws InputError naming the field unless the values make a valid sensor model.
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"resolution_m", "resolution", "map voxel size (m)"}, resolution_m);
    v(Field{"prob_hit", "", "beam model: hit probability"}, prob_hit);
    v(Field{"prob_miss", "", "beam model: miss probability"}, prob_miss);
    v(Field{"clamp_min", "", "occupancy clamped from below"}, clamp_min);
    v(Field{"clamp_max", "", "occupancy clamped from above"}, clamp_max);
    v(Field{"free_below", "", "a voxel below this occupancy is free"}, free_below);
    v(Field{"max_range_m", "max-range", "depth beyond this only clears space up to it (m)"}, max_range_m);
  }
};

/// A voxel is unknown (never observed), free (probability below free_below) or occupied
/// (observed, not free: the planner treats it as an obstacle and as a surface to look at).
enum class VoxelState : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };
const char* toString(VoxelState s);

/// End points of one scan with their sensor origins (world, m): either one origin for all
/// points, or one per point.
struct ScanPoints {
  std::vector<Eigen::Vector3f> points_m;
  std::vector<Eigen::Vector3f> origins_m;
  const Eigen::Vector3f& originOf(size_t i) const {
    return origins_m.size() == 1 ? origins_m[0] : origins_m[i];
  }
  /// Throws InputError unless there is one origin, or one per point, and all are finite.
  void check(const std::string& field) const;
};

/// The end points of a depth image (pixels with depth 0 skipped), one origin.
ScanPoints pointsFromDepth(const PosedDepth& image);

struct VoxelCounts {
  size_t free = 0;
  size_t occupied = 0;
  size_t unknown = 0;
  size_t total() const { return free + occupied + unknown; }
};

/// Sets a plain OctoMap tree to the map's sensor model (used for the reference integration).
void configureTree(octomap::OcTree& tree, const MapParams& params);

class OccupancyMap {
 public:
  explicit OccupancyMap(const MapParams& params = {});

  const MapParams& params() const { return params_; }
  const ObservedOcTree& tree() const { return *tree_; }
  ObservedOcTree& tree() { return *tree_; }
  double resolution() const { return params_.resolution_m; }

  /// Integrates one scan: every voxel on a ray from its origin to the end point gets one miss,
  /// the end voxel one hit (a hit wins within the scan); end points beyond max range only clear
  /// space up to it. Each voxel is updated at most once per scan, as OctoMap's insertPointCloud
  /// does, and ends in the same state. Ray keys are computed TBB-parallel.
  /// NOT thread safe.
  struct IntegrationTimes {
    double rays_s = 0;    ///< ray keys and marking (parallel)
    double merge_s = 0;   ///< merging the threads' bricks
    double update_s = 0;  ///< the tree update
    size_t bricks = 0;
  };
  /// A voxel whose state an integration changed.
  struct VoxelChange {
    octomap::OcTreeKey key;
    VoxelState before, after;
  };
  void integrate(const ScanPoints& scan, IntegrationTimes* times = nullptr, std::vector<VoxelChange>* changes = nullptr);
  void integrate(const PosedDepth& image, IntegrationTimes* times = nullptr,
                 std::vector<VoxelChange>* changes = nullptr) {
    integrate(pointsFromDepth(image), times, changes);
  }
  size_t scans() const { return scans_; }
  /// For a map rebuilt from elsewhere (a map message, a synced copy): the scans it covers.
  void setScans(size_t scans) { scans_ = scans; }

  /// A deep copy (tree, counts, parameters, scan count). OccupancyMap has no copy constructor
  /// on purpose: a map can be hundreds of megabytes, so copies are spelled out.
  OccupancyMap clone() const;

  /// Sets one voxel to a state, as an incremental update (which carries states only) does:
  /// occupied -> the clamping maximum's log-odds, free -> the clamping minimum's (or just below
  /// the free threshold if that were not below it), unknown -> the voxel's node is removed, so
  /// that state(key) returns the state set. A voxel already in that state is left as it is. An
  /// observed voxel keeps its observation count (at least 1: the count of the node it was in,
  /// e.g. the pruned free block around it); an unknown one has none. NOT thread safe.
  void setState(const octomap::OcTreeKey& key, VoxelState state);

  /// Thread safe (read only).
  VoxelState state(const octomap::OcTreeKey& key) const;
  VoxelState state(const Vec3& point) const;
  uint16_t observations(const octomap::OcTreeKey& key) const;
  VoxelState classify(const ObservedNode& node) const {
    return tree_->isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree;
  }

  /// Counts of the voxels whose centres lie in the region.
  VoxelCounts counts(const Region& region) const;

  /// Writes an OctoMap .ot file (tree type "ObservedOcTree"), through a temporary file and a
  /// rename so that a failed write never leaves a partial file. Throws InputError on failure.
  void save(const std::string& path) const;
  /// The bytes save() writes (fromFileBytes reads them back), appended to `out`: for a file
  /// written elsewhere, or a consistent copy of a map that goes on changing.
  void appendFileBytes(std::string* out) const;
  std::string fileBytes() const;
  /// Reads a .ot file written by save(), or a plain OctoMap OcTree (.ot or .bt; counts start at
  /// 1 for observed voxels). The file's resolution wins over params.resolution_m.
  /// The header and the node data are checked before OctoMap reads them (mapping/octree_data.hpp):
  /// a malformed file is an InputError naming the field, never a crash.
  static OccupancyMap load(const std::string& path, const MapParams& params = {});
  /// The same from a file's bytes; `name` is named in errors, `binary` selects the .bt form.
  static OccupancyMap fromFileBytes(const std::string& bytes, const std::string& name, bool binary,
                                    const MapParams& params = {});

 private:
  MapParams params_;
  std::unique_ptr<ObservedOcTree> tree_;
  size_t scans_ = 0;
};

}  // namespace plan3d
