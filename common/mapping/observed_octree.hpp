#pragma once
/// An OctoMap occupancy tree whose voxels also count how often they were observed, with a
/// batched, parallel update path.

#include <octomap/OcTree.h>
#include <octomap/OcTreeNode.h>
#include <octomap/OccupancyOcTreeBase.h>

#include <array>
#include <cstdint>
#include <vector>

namespace plan3d {

class ObservedOcTree;

/// Occupancy node (log-odds, as octomap::OcTreeNode) plus the number of scans (depth images or
/// point clouds) that updated it, saturating at 65535. Inner nodes hold the maximum of their
/// children, as OctoMap does for occupancy.
/// NOTE: eight equal free children are pruned into one even when their counts differ (the parent
/// keeps the largest): free space needs no count, and without pruning a large map does not fit
/// in memory. Non-free voxels keep exact counts.
class ObservedNode : public octomap::OcTreeNode {
 public:
  ObservedNode() = default;
  ObservedNode(const ObservedNode& rhs) : octomap::OcTreeNode(rhs), observations_(rhs.observations_) {}
  ObservedNode& operator=(const ObservedNode&) = delete;

  bool operator==(const ObservedNode& rhs) const {
    return rhs.value == value && rhs.observations_ == observations_;
  }
  void copyData(const ObservedNode& from) {
    value = from.value;
    observations_ = from.observations_;
  }

  uint16_t observations() const { return observations_; }
  void setObservations(uint16_t n) { observations_ = n; }
  void addObservation() {
    if (observations_ < UINT16_MAX) ++observations_;
  }

  // .ot node payload: log-odds then the count (OctoMap calls these through the NODE type).
  std::istream& readData(std::istream& s);
  std::ostream& writeData(std::ostream& s) const;

 private:
  friend class ObservedOcTree;
  uint16_t observations_ = 0;
};

/// The updates of one scan for the 16^3 voxels of an aligned brick of keys. Bits are indexed by
/// the local Morton code (x in bit 0, y in bit 1, z in bit 2 of each triple), the order of
/// OctoMap's child indices, so every octree node inside the brick is a contiguous bit range.
struct VoxelBrick {
  static constexpr unsigned kSideLog2 = 4;
  static constexpr unsigned kSide = 1u << kSideLog2;
  static constexpr unsigned kVoxels = kSide * kSide * kSide;
  static constexpr unsigned kWords = kVoxels / 64;

  std::array<uint16_t, 3> brick_key{};  ///< voxel key >> 4 on each axis
  uint64_t morton = 0;                  ///< Morton code of brick_key (sort order)
  std::array<uint64_t, kWords> hit{};   ///< voxel holds an end point: occupancy update
  std::array<uint64_t, kWords> miss{};  ///< a ray passed through (and no end point): free update
};

/// Morton code of three 16-bit values (x in the lowest bit of each triple).
uint64_t morton3(uint32_t x, uint32_t y, uint32_t z);

/// OcTree of ObservedNode. Registered with OctoMap under "ObservedOcTree" so that .ot files
/// written by plan3d read back through AbstractOcTree::read().
class ObservedOcTree : public octomap::OccupancyOcTreeBase<ObservedNode> {
 public:
  explicit ObservedOcTree(double resolution_m);
  ObservedOcTree* create() const override { return new ObservedOcTree(resolution); }
  std::string getTreeType() const override { return "ObservedOcTree"; }

  /// Applies one scan's updates, given as bricks sorted by `morton`, each voxel at most once (a
  /// hit bit wins over a miss bit). Leaves end exactly as updateNode(key, hit, lazy_eval=false)
  /// on each voxel would leave them, and each updated voxel's count grows by one. Descends the
  /// tree once per batch, TBB-parallel over disjoint subtrees.
  /// NOT thread safe with respect to any other use of this tree.
  void applyBricks(const std::vector<const VoxelBrick*>& bricks_sorted);

  /// Replaces the contents with a copy of a plain OctoMap tree (same shape and log-odds), every
  /// node with the given observation count.
  void assignFrom(const octomap::OcTree& plain, uint16_t observations);
  /// Replaces the contents with a deep copy of another tree (shape, log-odds, counts; the
  /// sensor model is the caller's to set). OctoMap's copy constructor cannot be used: it copies
  /// the children as plain OcTreeDataNode, losing the counts.
  void copyFrom(const ObservedOcTree& other);

  /// The node data of a .ot file: the bytes OctoMap's OcTreeBaseImpl::writeData writes (each
  /// node's log-odds, count and child bits, depth first), written to the stream in chunks.
  /// OctoMap's own makes three stream calls per node (10 M on the house map), which the mapping
  /// service's snapshot pays on its integration loop.
  std::ostream& writeData(std::ostream& s) const override;

  /// Sets one voxel (a leaf at full depth) to a log-odds value and an observation count. A pruned
  /// node on its path is expanded first, as updateNode does; on the way back inner nodes are
  /// pruned or take the maximum of their children (lazy_eval = false semantics, the same rule
  /// as applyBricks). NOT thread safe.
  void setVoxel(const octomap::OcTreeKey& key, float log_odds, uint16_t observations);
  /// Removes one voxel (it becomes unknown): a pruned node on its path is expanded first; inner
  /// nodes left without children are removed too. Nothing happens if the voxel is unknown.
  /// NOT thread safe.
  void deleteVoxel(const octomap::OcTreeKey& key);

 private:
  struct Counts {
    size_t created = 0;
    size_t deleted = 0;
  };
  void applyRecurs(ObservedNode* node, bool just_created, unsigned depth,
                   const VoxelBrick* const* first, const VoxelBrick* const* last, Counts* counts);
  void applyInBrick(ObservedNode* node, bool just_created, unsigned depth, const VoxelBrick& brick,
                    unsigned first_bit, Counts* counts);
  ObservedNode* ensureChild(ObservedNode* node, bool node_just_created, unsigned child,
                            bool* child_created, Counts* counts);
  void finishInner(ObservedNode* node, Counts* counts);
  bool collapsible(const ObservedNode* node) const;
  void updateLeaf(ObservedNode* leaf, bool hit);
  void setRecurs(ObservedNode* node, bool just_created, unsigned depth, const octomap::OcTreeKey& key,
                 float log_odds, uint16_t observations, Counts* counts);
  bool deleteRecurs(ObservedNode* node, unsigned depth, const octomap::OcTreeKey& key, Counts* counts);

  // Registers the tree type once per process (OctoMap's pattern for custom trees).
  class StaticMemberInitializer {
   public:
    StaticMemberInitializer();
    void ensureLinking() {}
  };
  static StaticMemberInitializer registration_;
};

}  // namespace plan3d
