#pragma once
/// A dense snapshot of the map's voxel states over a box: the fast structure for collision
/// checks and for building the ray-casting geometry.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/occupancy_map.hpp"

namespace plan3d {

/// Voxels are addressed by integer indices (x, y, z) from the grid's minimum voxel; the voxel
/// (x, y, z) is the map voxel with key min_key + (x, y, z). Read access is thread safe.
class VoxelGrid {
 public:
  VoxelGrid() = default;
  /// All voxels whose centres lie in `bounds` (at least one per axis), with the map's states.
  static VoxelGrid fromMap(const OccupancyMap& map, const Box3& bounds);
  /// A grid of the given size with every voxel in `fill` (tests, tools).
  VoxelGrid(const Eigen::Vector3i& dims, const Eigen::Vector3i& min_key, double resolution_m,
            VoxelState fill);

  const Eigen::Vector3i& dims() const { return dims_; }
  const Eigen::Vector3i& minKey() const { return min_key_; }
  double resolution() const { return resolution_m_; }
  size_t voxelCount() const { return states_.size(); }

  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims_.x() && y < dims_.y() && z < dims_.z();
  }
  size_t index(int x, int y, int z) const {
    return (static_cast<size_t>(z) * dims_.y() + y) * dims_.x() + x;
  }
  VoxelState at(int x, int y, int z) const { return states_[index(x, y, z)]; }
  VoxelState atIndex(size_t i) const { return states_[i]; }
  void set(int x, int y, int z, VoxelState s) { states_[index(x, y, z)] = s; }
  /// Outside the grid counts as unknown.
  VoxelState atOrUnknown(int x, int y, int z) const {
    return contains(x, y, z) ? at(x, y, z) : VoxelState::kUnknown;
  }

  /// World position (m) of a voxel's centre / of the grid's minimum corner.
  Vec3 center(int x, int y, int z) const {
    return Vec3((min_key_.x() - kKeyOffset + x + 0.5) * resolution_m_,
                (min_key_.y() - kKeyOffset + y + 0.5) * resolution_m_,
                (min_key_.z() - kKeyOffset + z + 0.5) * resolution_m_);
  }
  Vec3 minCorner() const { return ((min_key_.array() - kKeyOffset).cast<double>() * resolution_m_).matrix(); }
  Vec3 maxCorner() const { return minCorner() + dims_.cast<double>() * resolution_m_; }
  /// Index of the voxel containing p (may lie outside the grid), as OctoMap's coordToKey.
  Eigen::Vector3i voxelOf(const Vec3& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / resolution_m_)) + kKeyOffset - min_key_.x(),
                           static_cast<int>(std::floor(p.y() / resolution_m_)) + kKeyOffset - min_key_.y(),
                           static_cast<int>(std::floor(p.z() / resolution_m_)) + kKeyOffset - min_key_.z());
  }
  VoxelState stateAt(const Vec3& p) const {
    const Eigen::Vector3i v = voxelOf(p);
    return atOrUnknown(v.x(), v.y(), v.z());
  }

  /// True if every voxel that the closed box [lo, hi] (world, m) touches is in the grid and free.
  bool boxFree(const Vec3& lo, const Vec3& hi) const;

  const std::vector<VoxelState>& states() const { return states_; }

  static constexpr int kKeyOffset = 32768;  // OctoMap's tree_max_val at depth 16

 private:
  Eigen::Vector3i dims_{0, 0, 0};
  Eigen::Vector3i min_key_{0, 0, 0};
  double resolution_m_ = 0.2;
  std::vector<VoxelState> states_;
};

}  // namespace plan3d
