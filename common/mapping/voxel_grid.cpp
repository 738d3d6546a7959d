#include "mapping/voxel_grid.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace plan3d {

VoxelGrid::VoxelGrid(const Eigen::Vector3i& dims, const Eigen::Vector3i& min_key, double resolution_m,
                     VoxelState fill_state)
    : dims_(dims), min_key_(min_key), resolution_m_(resolution_m), inv_resolution_(1.0 / resolution_m) {
  bdims_ = (dims.array() + kBrick - 1) / kBrick;
  const size_t n = static_cast<size_t>(bdims_.x()) * bdims_.y() * bdims_.z();
  uniform_.assign(n, static_cast<uint8_t>(fill_state));
  slot_.assign(n, 0);
}

size_t VoxelGrid::memoryBytes() const {
  return uniform_.capacity() + slot_.capacity() * sizeof(uint32_t) + bricks_.capacity() * sizeof(Brick) +
         free_slots_.capacity() * sizeof(uint32_t);
}

VoxelGrid::Brick& VoxelGrid::mixedBrick(size_t b) {
  if (uniform_[b] == kMixed) return bricks_[slot_[b]];
  uint32_t s;
  if (!free_slots_.empty()) {
    s = free_slots_.back();
    free_slots_.pop_back();
  } else {
    s = static_cast<uint32_t>(bricks_.size());
    bricks_.emplace_back();
  }
  bricks_[s].fill(static_cast<VoxelState>(uniform_[b]));
  uniform_[b] = kMixed;
  slot_[b] = s;
  return bricks_[s];
}

void VoxelGrid::set(int x, int y, int z, VoxelState s) {
  const size_t b = brickIndex(x >> kBrickLog2, y >> kBrickLog2, z >> kBrickLog2);
  if (uniform_[b] == static_cast<uint8_t>(s)) return;
  mixedBrick(b)[local(x, y, z)] = s;
}

void VoxelGrid::fill(const Eigen::Vector3i& lo_in, const Eigen::Vector3i& hi_in, VoxelState s) {
  const Eigen::Vector3i lo = lo_in.cwiseMax(0);
  const Eigen::Vector3i hi = hi_in.cwiseMin(dims_ - Eigen::Vector3i::Ones());
  if ((hi.array() < lo.array()).any()) return;
  const Eigen::Vector3i blo = lo.array() / kBrick, bhi = hi.array() / kBrick;
  for (int bz = blo.z(); bz <= bhi.z(); ++bz)
    for (int by = blo.y(); by <= bhi.y(); ++by)
      for (int bx = blo.x(); bx <= bhi.x(); ++bx) {
        const Eigen::Vector3i b0(bx * kBrick, by * kBrick, bz * kBrick);
        const Eigen::Vector3i b1 = b0 + Eigen::Vector3i::Constant(kBrick - 1);
        const Eigen::Vector3i c0 = b0.cwiseMax(lo), c1 = b1.cwiseMin(hi);
        const size_t b = brickIndex(bx, by, bz);
        if (c0 == b0 && c1 == b1) {  // the whole brick: one byte
          if (uniform_[b] == kMixed) free_slots_.push_back(slot_[b]);
          uniform_[b] = static_cast<uint8_t>(s);
          continue;
        }
        if (uniform_[b] == static_cast<uint8_t>(s)) continue;
        Brick& brick = mixedBrick(b);
        for (int z = c0.z(); z <= c1.z(); ++z)
          for (int y = c0.y(); y <= c1.y(); ++y)
            for (int x = c0.x(); x <= c1.x(); ++x) brick[local(x, y, z)] = s;
      }
}

VoxelGrid VoxelGrid::fromMap(const OccupancyMap& map, const Box3& bounds) {
  bounds.check("grid bounds");
  const double res = map.resolution();
  Eigen::Vector3i lo, hi;
  for (int i = 0; i < 3; ++i) {
    // Voxel centres (k + 0.5) * res within [min, max].
    lo[i] = static_cast<int>(std::floor(bounds.min_m[i] / res + 0.5));
    hi[i] = static_cast<int>(std::floor(bounds.max_m[i] / res - 0.5));
    if (hi[i] < lo[i]) hi[i] = lo[i];
  }
  const Eigen::Vector3i dims = hi - lo + Eigen::Vector3i::Ones();
  // Linear indices are used as 32-bit ids downstream; 2^32 voxels (a 330 m cube at 0.2 m) is
  // far beyond a building-scale job.
  if (static_cast<double>(dims.x()) * dims.y() * dims.z() >= 4294967295.0) {
    throw InputError("grid bounds", toText(dims.x()) + "x" + toText(dims.y()) + "x" + toText(dims.z()) + " voxels",
                     "too large (2^32 voxels or more); shrink the flight space or the ROI");
  }
  VoxelGrid grid(dims, lo + Eigen::Vector3i::Constant(kKeyOffset), res, VoxelState::kUnknown);
  const ObservedOcTree& tree = map.tree();
  const octomap::OcTreeKey kmin(grid.min_key_.x(), grid.min_key_.y(), grid.min_key_.z());
  const octomap::OcTreeKey kmax(grid.min_key_.x() + dims.x() - 1, grid.min_key_.y() + dims.y() - 1,
                                grid.min_key_.z() + dims.z() - 1);
  const unsigned tree_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const int span = 1 << (tree_depth - it.getDepth());
    const octomap::OcTreeKey k = it.getKey();
    Eigen::Vector3i b;
    for (int i = 0; i < 3; ++i) b[i] = (span > 1 ? k[i] - span / 2 : k[i]) - grid.min_key_[i];  // keys sit at node centres
    grid.fill(b, b + Eigen::Vector3i::Constant(span - 1), map.classify(*it));
  }
  return grid;
}

bool VoxelGrid::boxFree(const Vec3& lo_m, const Vec3& hi_m) const {
  const Eigen::Vector3i a = voxelOf(lo_m), c = voxelOf(hi_m);
  if (!contains(a.x(), a.y(), a.z()) || !contains(c.x(), c.y(), c.z())) return false;
  const Eigen::Vector3i blo = a.array() / kBrick, bhi = c.array() / kBrick;
  for (int bz = blo.z(); bz <= bhi.z(); ++bz)
    for (int by = blo.y(); by <= bhi.y(); ++by)
      for (int bx = blo.x(); bx <= bhi.x(); ++bx) {
        const size_t b = brickIndex(bx, by, bz);
        if (uniform_[b] != kMixed) {
          if (uniform_[b] != static_cast<uint8_t>(VoxelState::kFree)) return false;
          continue;
        }
        const Brick& brick = bricks_[slot_[b]];
        const Eigen::Vector3i b0(bx * kBrick, by * kBrick, bz * kBrick);
        const Eigen::Vector3i c0 = b0.cwiseMax(a), c1 = (b0 + Eigen::Vector3i::Constant(kBrick - 1)).cwiseMin(c);
        for (int z = c0.z(); z <= c1.z(); ++z)
          for (int y = c0.y(); y <= c1.y(); ++y)
            for (int x = c0.x(); x <= c1.x(); ++x)
              if (brick[local(x, y, z)] != VoxelState::kFree) return false;
      }
  return true;
}

}  // namespace plan3d
