#pragma once
/// A snapshot of the map's voxel states over a box: the fast structure for collision checks and
/// for building the ray-casting geometry. Stored in 8^3 bricks; a brick whose voxels all share a
/// state is one byte, so large free or unknown volumes cost almost nothing.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/occupancy_map.hpp"

namespace plan3d {

/// Voxels are addressed by integer indices (x, y, z) from the grid's minimum voxel; voxel
/// (x, y, z) is the map voxel with key min_key + (x, y, z). Reads are thread safe; set() is not.
class VoxelGrid {
 public:
  static constexpr int kBrickLog2 = 3;
  static constexpr int kBrick = 1 << kBrickLog2;
  static constexpr int kKeyOffset = 32768;  // OctoMap's tree_max_val at depth 16

  VoxelGrid() = default;
  /// All voxels whose centres lie in `bounds` (at least one per axis), with the map's states.
  static VoxelGrid fromMap(const OccupancyMap& map, const Box3& bounds);
  /// A grid of the given size with every voxel in `fill` (tests, tools).
  VoxelGrid(const Eigen::Vector3i& dims, const Eigen::Vector3i& min_key, double resolution_m,
            VoxelState fill);

  const Eigen::Vector3i& dims() const { return dims_; }
  const Eigen::Vector3i& minKey() const { return min_key_; }
  double resolution() const { return resolution_m_; }
  size_t voxelCount() const { return static_cast<size_t>(dims_.x()) * dims_.y() * dims_.z(); }
  /// Bytes held by the grid's arrays.
  size_t memoryBytes() const;

  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims_.x() && y < dims_.y() && z < dims_.z();
  }
  /// Linear voxel index (x fastest); unique within the grid.
  size_t index(int x, int y, int z) const {
    return (static_cast<size_t>(z) * dims_.y() + y) * dims_.x() + x;
  }
  Eigen::Vector3i coordsOf(size_t index) const {
    const int x = static_cast<int>(index % dims_.x());
    const size_t r = index / dims_.x();
    return {x, static_cast<int>(r % dims_.y()), static_cast<int>(r / dims_.y())};
  }
  VoxelState at(int x, int y, int z) const {
    const size_t b = brickIndex(x >> kBrickLog2, y >> kBrickLog2, z >> kBrickLog2);
    const uint8_t u = uniform_[b];
    if (u != kMixed) return static_cast<VoxelState>(u);
    return bricks_[slot_[b]][local(x, y, z)];
  }
  /// Outside the grid counts as unknown.
  VoxelState atOrUnknown(int x, int y, int z) const {
    return contains(x, y, z) ? at(x, y, z) : VoxelState::kUnknown;
  }
  void set(int x, int y, int z, VoxelState s);
  /// Sets every voxel of the inclusive index box [lo, hi] (clipped to the grid).
  void fill(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, VoxelState s);

  /// World position (m) of a voxel's centre / of the grid's corners.
  Vec3 center(int x, int y, int z) const {
    return Vec3((min_key_.x() - kKeyOffset + x + 0.5) * resolution_m_,
                (min_key_.y() - kKeyOffset + y + 0.5) * resolution_m_,
                (min_key_.z() - kKeyOffset + z + 0.5) * resolution_m_);
  }
  Vec3 minCorner() const { return ((min_key_.array() - kKeyOffset).cast<double>() * resolution_m_).matrix(); }
  Vec3 maxCorner() const { return minCorner() + dims_.cast<double>() * resolution_m_; }
  /// Index of the voxel containing p (may lie outside the grid), exactly as OctoMap's coordToKey
  /// (which multiplies by the inverse resolution).
  Eigen::Vector3i voxelOf(const Vec3& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(inv_resolution_ * p.x())) + kKeyOffset - min_key_.x(),
                           static_cast<int>(std::floor(inv_resolution_ * p.y())) + kKeyOffset - min_key_.y(),
                           static_cast<int>(std::floor(inv_resolution_ * p.z())) + kKeyOffset - min_key_.z());
  }
  VoxelState stateAt(const Vec3& p) const {
    const Eigen::Vector3i v = voxelOf(p);
    return atOrUnknown(v.x(), v.y(), v.z());
  }

  /// True if every voxel that the closed box [lo, hi] (world, m) touches is in the grid and free.
  bool boxFree(const Vec3& lo, const Vec3& hi) const;

  /// The brick layout, for code that skips uniform volumes (a brick is kBrick^3 voxels).
  const Eigen::Vector3i& brickDims() const { return bdims_; }
  /// True (and its state) if all voxels of brick (bx, by, bz) share one state. Voxels of the
  /// last bricks beyond dims() count with the brick's state.
  bool brickUniform(int bx, int by, int bz, VoxelState* state) const {
    const uint8_t u = uniform_[brickIndex(bx, by, bz)];
    if (u == kMixed) return false;
    *state = static_cast<VoxelState>(u);
    return true;
  }

 private:
  static constexpr uint8_t kMixed = 0xFF;
  using Brick = std::array<VoxelState, kBrick * kBrick * kBrick>;

  size_t brickIndex(int bx, int by, int bz) const {
    return (static_cast<size_t>(bz) * bdims_.y() + by) * bdims_.x() + bx;
  }
  static int local(int x, int y, int z) {
    return ((z & (kBrick - 1)) << (2 * kBrickLog2)) | ((y & (kBrick - 1)) << kBrickLog2) | (x & (kBrick - 1));
  }
  Brick& mixedBrick(size_t b);  // converts a uniform brick to a stored one

  Eigen::Vector3i dims_{0, 0, 0};
  Eigen::Vector3i bdims_{0, 0, 0};
  Eigen::Vector3i min_key_{0, 0, 0};
  double resolution_m_ = 0.2;
  double inv_resolution_ = 5.0;
  std::vector<uint8_t> uniform_;  // per brick: its state, or kMixed
  std::vector<uint32_t> slot_;    // per mixed brick: index into bricks_
  std::vector<Brick> bricks_;
  std::vector<uint32_t> free_slots_;
};

}  // namespace plan3d
