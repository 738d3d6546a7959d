#include "mapping/voxel_grid.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace plan3d {

VoxelGrid::VoxelGrid(const Eigen::Vector3i& dims, const Eigen::Vector3i& min_key, double resolution_m,
                     VoxelState fill)
    : dims_(dims), min_key_(min_key), resolution_m_(resolution_m),
      states_(static_cast<size_t>(dims.x()) * dims.y() * dims.z(), fill) {}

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
  // 2^31 voxels (2 GiB) is far beyond any scene we plan for: refuse rather than thrash.
  if (static_cast<double>(dims.x()) * dims.y() * dims.z() > 2147483647.0) {
    throw InputError("grid bounds", toText(dims.x()) + "x" + toText(dims.y()) + "x" + toText(dims.z()) + " voxels",
                     "too large for a dense grid (more than 2^31 voxels)");
  }
  VoxelGrid grid(dims, lo + Eigen::Vector3i::Constant(kKeyOffset), res, VoxelState::kUnknown);
  const ObservedOcTree& tree = map.tree();
  const octomap::OcTreeKey kmin(grid.min_key_.x(), grid.min_key_.y(), grid.min_key_.z());
  const octomap::OcTreeKey kmax(grid.min_key_.x() + dims.x() - 1, grid.min_key_.y() + dims.y() - 1,
                                grid.min_key_.z() + dims.z() - 1);
  const unsigned tree_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const VoxelState s = map.classify(*it);
    const int span = 1 << (tree_depth - it.getDepth());
    const octomap::OcTreeKey k = it.getKey();
    int b[3], e[3];
    bool any = true;
    for (int i = 0; i < 3; ++i) {
      const int base = span > 1 ? k[i] - span / 2 : k[i];  // iterator keys sit at node centres
      b[i] = std::max(base, static_cast<int>(kmin[i])) - grid.min_key_[i];
      e[i] = std::min(base + span - 1, static_cast<int>(kmax[i])) - grid.min_key_[i];
      any &= b[i] <= e[i];
    }
    if (!any) continue;
    for (int z = b[2]; z <= e[2]; ++z)
      for (int y = b[1]; y <= e[1]; ++y) {
        VoxelState* row = &grid.states_[grid.index(0, y, z)];
        std::fill(row + b[0], row + e[0] + 1, s);
      }
  }
  return grid;
}

bool VoxelGrid::boxFree(const Vec3& lo, const Vec3& hi) const {
  const Eigen::Vector3i a = voxelOf(lo), b = voxelOf(hi);
  if (!contains(a.x(), a.y(), a.z()) || !contains(b.x(), b.y(), b.z())) return false;
  for (int z = a.z(); z <= b.z(); ++z)
    for (int y = a.y(); y <= b.y(); ++y) {
      const VoxelState* row = &states_[index(0, y, z)];
      for (int x = a.x(); x <= b.x(); ++x) {
        if (row[x] != VoxelState::kFree) return false;
      }
    }
  return true;
}

}  // namespace plan3d
