#include "mapping/observed_octree.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cstring>

namespace plan3d {
namespace {

constexpr unsigned kTreeDepth = 16;
constexpr unsigned kBrickDepth = kTreeDepth - VoxelBrick::kSideLog2;  // depth of a brick's node

uint64_t spreadBits3(uint32_t v) {
  // Classic bit interleaving for 21-bit inputs: bit i moves to bit 3i.
  uint64_t x = v & 0x1FFFFFu;
  x = (x | (x << 32)) & 0x1F00000000FFFFull;
  x = (x | (x << 16)) & 0x1F0000FF0000FFull;
  x = (x | (x << 8)) & 0x100F00F00F00F00Full;
  x = (x | (x << 4)) & 0x10C30C30C30C30C3ull;
  x = (x | (x << 2)) & 0x1249249249249249ull;
  return x;
}

// True if any bit in [first, first + count) of either word array is set.
bool anyBits(const VoxelBrick& b, unsigned first, unsigned count) {
  if (count >= 64) {
    for (unsigned w = first / 64; w < (first + count) / 64; ++w) {
      if ((b.hit[w] | b.miss[w]) != 0) return true;
    }
    return false;
  }
  const uint64_t mask = ((count == 64 ? 0 : (1ull << count)) - 1) << (first % 64);
  return ((b.hit[first / 64] | b.miss[first / 64]) & mask) != 0;
}

bool testBit(const std::array<uint64_t, VoxelBrick::kWords>& words, unsigned bit) {
  return (words[bit / 64] >> (bit % 64)) & 1u;
}

}  // namespace

uint64_t morton3(uint32_t x, uint32_t y, uint32_t z) {
  return spreadBits3(x) | (spreadBits3(y) << 1) | (spreadBits3(z) << 2);
}

std::istream& ObservedNode::readData(std::istream& s) {
  s.read(reinterpret_cast<char*>(&value), sizeof(value));
  s.read(reinterpret_cast<char*>(&observations_), sizeof(observations_));
  return s;
}

std::ostream& ObservedNode::writeData(std::ostream& s) const {
  s.write(reinterpret_cast<const char*>(&value), sizeof(value));
  s.write(reinterpret_cast<const char*>(&observations_), sizeof(observations_));
  return s;
}

ObservedOcTree::StaticMemberInitializer ObservedOcTree::registration_;

ObservedOcTree::StaticMemberInitializer::StaticMemberInitializer() {
  auto* prototype = new ObservedOcTree(0.1);  // owned by OctoMap's type registry
  prototype->clearKeyRays();
  octomap::AbstractOcTree::registerTreeType(prototype);
}

ObservedOcTree::ObservedOcTree(double resolution_m)
    : octomap::OccupancyOcTreeBase<ObservedNode>(resolution_m) {
  registration_.ensureLinking();
}

void ObservedOcTree::updateLeaf(ObservedNode* leaf, bool hit) {
  // As OccupancyOcTreeBase::updateNodeLogOdds: add, then clamp.
  leaf->addValue(hit ? prob_hit_log : prob_miss_log);
  if (leaf->getLogOdds() < clamping_thres_min) {
    leaf->setLogOdds(clamping_thres_min);
  } else if (leaf->getLogOdds() > clamping_thres_max) {
    leaf->setLogOdds(clamping_thres_max);
  }
  leaf->addObservation();
}

ObservedNode* ObservedOcTree::ensureChild(ObservedNode* node, bool node_just_created,
                                          unsigned child, bool* child_created, Counts* counts) {
  *child_created = false;
  if (nodeChildExists(node, child)) return getNodeChild(node, child);
  if (!nodeHasChildren(node) && !node_just_created) {
    // A pruned leaf: expand it into eight children with its value, as updateNodeRecurs does.
    allocNodeChildren(node);
    for (unsigned k = 0; k < 8; ++k) {
      auto* c = new ObservedNode();
      c->copyData(*node);
      node->children[k] = c;
    }
    counts->created += 8;
  } else {
    if (node->children == nullptr) allocNodeChildren(node);
    node->children[child] = new ObservedNode();
    ++counts->created;
    *child_created = true;
  }
  return getNodeChild(node, child);
}

bool ObservedOcTree::collapsible(const ObservedNode* node) const {
  if (!nodeChildExists(node, 0)) return false;
  const ObservedNode* first = getNodeChild(node, 0);
  if (nodeHasChildren(first)) return false;
  const bool free = !isNodeOccupied(first);
  for (unsigned k = 1; k < 8; ++k) {
    if (!nodeChildExists(node, k)) return false;
    const ObservedNode* c = getNodeChild(node, k);
    if (nodeHasChildren(c) || c->getValue() != first->getValue()) return false;
    // Counts matter for the information model only where a voxel is not free.
    if (!free && c->observations_ != first->observations_) return false;
  }
  return true;
}

void ObservedOcTree::finishInner(ObservedNode* node, Counts* counts) {
  // lazy_eval = false semantics: prune if the eight children are equal leaves, else take the
  // maximum of the children.
  if (collapsible(node)) {
    uint16_t max_obs = 0;
    for (unsigned k = 0; k < 8; ++k) max_obs = std::max(max_obs, getNodeChild(node, k)->observations_);
    node->copyData(*getNodeChild(node, 0));
    node->observations_ = max_obs;
    for (unsigned k = 0; k < 8; ++k) {
      delete static_cast<ObservedNode*>(node->children[k]);
      node->children[k] = nullptr;
    }
    delete[] node->children;
    node->children = nullptr;
    counts->deleted += 8;
    return;
  }
  node->updateOccupancyChildren();
  uint16_t max_obs = 0;
  for (unsigned k = 0; k < 8; ++k) {
    if (nodeChildExists(node, k)) max_obs = std::max(max_obs, getNodeChild(node, k)->observations_);
  }
  node->observations_ = max_obs;
}

void ObservedOcTree::applyInBrick(ObservedNode* node, bool just_created, unsigned depth,
                                  const VoxelBrick& brick, unsigned first_bit, Counts* counts) {
  if (depth == kTreeDepth) {
    updateLeaf(node, testBit(brick.hit, first_bit));
    return;
  }
  const unsigned child_span = 1u << (3 * (kTreeDepth - depth - 1));
  for (unsigned c = 0; c < 8; ++c) {
    const unsigned first = first_bit + c * child_span;
    if (!anyBits(brick, first, child_span)) continue;
    bool child_created = false;
    ObservedNode* child = ensureChild(node, just_created, c, &child_created, counts);
    applyInBrick(child, child_created, depth + 1, brick, first, counts);
  }
  finishInner(node, counts);
}

void ObservedOcTree::applyRecurs(ObservedNode* node, bool just_created, unsigned depth,
                                 const VoxelBrick* const* first, const VoxelBrick* const* last,
                                 Counts* counts) {
  if (depth == kBrickDepth) {
    assert(last - first == 1);
    applyInBrick(node, just_created, depth, **first, 0, counts);
    return;
  }
  // Bricks are Morton-sorted, so each child's bricks are one contiguous run.
  struct Group {
    const VoxelBrick* const* first;
    const VoxelBrick* const* last;
    ObservedNode* child;
    bool created;
  };
  Group groups[8];
  unsigned n = 0;
  const unsigned shift = 3 * (kBrickDepth - 1 - depth);
  for (const VoxelBrick* const* it = first; it != last;) {
    const unsigned c = static_cast<unsigned>((*it)->morton >> shift) & 7u;
    const VoxelBrick* const* end = it;
    while (end != last && ((static_cast<unsigned>((*end)->morton >> shift) & 7u) == c)) ++end;
    bool created = false;
    ObservedNode* child = ensureChild(node, just_created, c, &created, counts);  // serial: edits node
    groups[n++] = {it, end, child, created};
    it = end;
  }
  if (n == 1) {
    applyRecurs(groups[0].child, groups[0].created, depth + 1, groups[0].first, groups[0].last, counts);
  } else {
    // Children are disjoint subtrees: safe to update in parallel.
    Counts part[8];
    tbb::parallel_for(0u, n, [&](unsigned g) {
      applyRecurs(groups[g].child, groups[g].created, depth + 1, groups[g].first, groups[g].last,
                  &part[g]);
    });
    for (unsigned g = 0; g < n; ++g) {
      counts->created += part[g].created;
      counts->deleted += part[g].deleted;
    }
  }
  finishInner(node, counts);
}

void ObservedOcTree::applyBricks(const std::vector<const VoxelBrick*>& bricks_sorted) {
  if (bricks_sorted.empty()) return;
  bool created_root = false;
  if (root == nullptr) {
    root = new ObservedNode();
    ++tree_size;
    created_root = true;
  }
  Counts counts;
  applyRecurs(root, created_root, 0, bricks_sorted.data(), bricks_sorted.data() + bricks_sorted.size(),
              &counts);
  tree_size = tree_size + counts.created - counts.deleted;
  size_changed = true;
}

namespace {
void copyRecurs(ObservedOcTree& dst_tree, ObservedNode* dst, const octomap::OcTree& src_tree,
                const octomap::OcTreeNode* src, uint16_t observations) {
  dst->setLogOdds(src->getLogOdds());
  dst->setObservations(observations);
  if (!src_tree.nodeHasChildren(src)) return;
  for (unsigned k = 0; k < 8; ++k) {
    if (!src_tree.nodeChildExists(src, k)) continue;
    copyRecurs(dst_tree, dst_tree.createNodeChild(dst, k), src_tree, src_tree.getNodeChild(src, k),
               observations);
  }
}
}  // namespace

void ObservedOcTree::assignFrom(const octomap::OcTree& plain, uint16_t observations) {
  clear();
  if (plain.getRoot() == nullptr) return;
  root = new ObservedNode();
  tree_size = 1;
  size_changed = true;
  copyRecurs(*this, root, plain, plain.getRoot(), observations);
}

void ObservedOcTree::copyFrom(const ObservedOcTree& other) {
  clear();
  if (other.root == nullptr) return;
  // Iterative, so that the copy needs no deep recursion of its own (depth is at most 16 anyway).
  struct Item {
    ObservedNode* dst;
    const ObservedNode* src;
  };
  root = new ObservedNode();
  std::vector<Item> stack{{root, other.root}};
  size_t nodes = 0;
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    it.dst->copyData(*it.src);
    ++nodes;
    if (!other.nodeHasChildren(it.src)) continue;
    for (unsigned k = 0; k < 8; ++k) {
      if (!other.nodeChildExists(it.src, k)) continue;
      if (it.dst->children == nullptr) allocNodeChildren(it.dst);
      auto* c = new ObservedNode();
      it.dst->children[k] = c;
      stack.push_back({c, other.getNodeChild(it.src, k)});
    }
  }
  tree_size = nodes;
  size_changed = true;
}

std::ostream& ObservedOcTree::writeData(std::ostream& s) const {
  if (root == nullptr) return s;
  constexpr size_t kNodeBytes = sizeof(float) + sizeof(uint16_t) + 1;
  // Written in chunks of a buffer reused: no copy of the whole data in fresh memory.
  char buffer[4096 * kNodeBytes];
  size_t used = 0;
  // Depth first, children in index order, as OctoMap's writeNodesRecurs (a stack: no recursion).
  std::vector<const ObservedNode*> stack{root};
  while (!stack.empty()) {
    const ObservedNode* node = stack.back();
    stack.pop_back();
    char* bytes = buffer + used;
    std::memcpy(bytes, &node->value, sizeof(float));
    std::memcpy(bytes + sizeof(float), &node->observations_, sizeof(uint16_t));
    uint8_t children = 0;
    for (unsigned k = 0; k < 8; ++k)
      if (nodeChildExists(node, k)) children |= static_cast<uint8_t>(1u << k);
    bytes[kNodeBytes - 1] = static_cast<char>(children);
    used += kNodeBytes;
    if (used == sizeof buffer) {
      s.write(buffer, static_cast<std::streamsize>(used));
      used = 0;
    }
    for (unsigned k = 8; k-- > 0;)
      if (children & (1u << k)) stack.push_back(getNodeChild(node, k));
  }
  return s.write(buffer, static_cast<std::streamsize>(used));
}

void ObservedOcTree::setRecurs(ObservedNode* node, bool just_created, unsigned depth, const octomap::OcTreeKey& key,
                               float log_odds, uint16_t observations, Counts* counts) {
  if (depth == kTreeDepth) {
    node->setLogOdds(log_odds);
    node->observations_ = observations;
    return;
  }
  const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(kTreeDepth - 1 - depth));
  bool child_created = false;
  ObservedNode* child = ensureChild(node, just_created, pos, &child_created, counts);
  setRecurs(child, child_created, depth + 1, key, log_odds, observations, counts);
  finishInner(node, counts);
}

void ObservedOcTree::setVoxel(const octomap::OcTreeKey& key, float log_odds, uint16_t observations) {
  bool created_root = false;
  if (root == nullptr) {
    root = new ObservedNode();
    ++tree_size;
    created_root = true;
  }
  Counts counts;
  setRecurs(root, created_root, 0, key, log_odds, observations, &counts);
  tree_size = tree_size + counts.created - counts.deleted;
  size_changed = true;
}

bool ObservedOcTree::deleteRecurs(ObservedNode* node, unsigned depth, const octomap::OcTreeKey& key, Counts* counts) {
  if (depth == kTreeDepth) return true;  // the voxel itself: its parent deletes it
  const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(kTreeDepth - 1 - depth));
  if (!nodeChildExists(node, pos)) {
    if (nodeHasChildren(node)) return false;  // no such voxel: it is unknown already
    // A pruned leaf: expand it into eight children with its value, then go on.
    if (node->children == nullptr) allocNodeChildren(node);
    for (unsigned k = 0; k < 8; ++k) {
      auto* c = new ObservedNode();
      c->copyData(*node);
      node->children[k] = c;
    }
    counts->created += 8;
  }
  ObservedNode* child = getNodeChild(node, pos);
  if (deleteRecurs(child, depth + 1, key, counts)) {
    delete child;
    node->children[pos] = nullptr;
    ++counts->deleted;
    if (!nodeHasChildren(node)) {
      delete[] node->children;
      node->children = nullptr;
      return true;  // nothing known below: this node goes too
    }
  }
  finishInner(node, counts);
  return false;
}

void ObservedOcTree::deleteVoxel(const octomap::OcTreeKey& key) {
  if (root == nullptr) return;
  Counts counts;
  if (deleteRecurs(root, 0, key, &counts)) {
    delete root;
    root = nullptr;
    ++counts.deleted;
  }
  tree_size = tree_size + counts.created - counts.deleted;
  size_changed = true;
}

}  // namespace plan3d
