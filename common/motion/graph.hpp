#pragma once
/// The viewpoint graph (Plan3D Sec. 4.4, Alg. 3): candidates joined to their K nearest
/// neighbours by free-space motions, where the two views are matchable (Eq. 8).

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <limits>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/stop.hpp"
#include "core/camera.hpp"
#include "motion/motion.hpp"
#include "scoring/observations.hpp"

namespace plan3d {

struct GraphParams {
  static constexpr int kDefaultNeighbors = 10;   // Plan3D Sec. 4.4
  static constexpr double kDefaultAlpha = 0.4;   // Eq. 8
  int k_neighbors = kDefaultNeighbors;
  double alpha = kDefaultAlpha;
  /// Matchable neighbours are sought among the search_factor * K nearest candidates.
  int search_factor = 3;
  MotionParams motion;
  uint64_t seed = 1;  ///< RRT*; the pipeline sets it from CandidateParams::seed (one --seed)
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"k_neighbors", "k", "neighbours per candidate"}, k_neighbors);
    v(Field{"alpha", "alpha", "matchability threshold (Eq. 8)"}, alpha);
    v(Field{"search_factor", "", "matchable neighbours among this many times K nearest"}, search_factor);
    v(Field{"motion", "", "motions"}, motion);
  }
};

/// Eq. 8: |obs(a) ∩ obs(b)| >= alpha * (|obs(a)| + |obs(b)|) / 2, on the coarse visible cells.
bool matchable(const ViewObservations& a, const ViewObservations& b, double alpha);
bool matchable(const std::vector<uint32_t>& coarse_a, const std::vector<uint32_t>& coarse_b, double alpha);

struct GraphEdge {
  uint32_t a = 0, b = 0;
  float length_m = 0;
  /// kStraight, or an index into ViewpointGraph::rrt_paths (polyline from a to b, ends included)
  uint32_t path = kStraight;
  static constexpr uint32_t kStraight = std::numeric_limits<uint32_t>::max();
};

struct GraphStats {
  size_t pairs = 0;        ///< distinct matchable neighbour pairs (each gets a motion search)
  size_t unmatchable = 0;  ///< near candidates passed over because Eq. 8 failed
  size_t straight = 0;
  size_t rrt = 0;          ///< edges found by RRT*
  size_t rrt_failed = 0;   ///< matchable pairs with no motion
  double seconds = 0;
};

/// Candidates, what each observes, and the motions between them. After finalize(), read-only
/// access is thread safe.
class ViewpointGraph {
 public:
  std::vector<ViewPose> views;
  std::vector<ViewObservations> observations;
  std::vector<GraphEdge> edges;
  std::vector<std::vector<Vec3>> rrt_paths;

  /// The ROI surface voxels that observations refer to (by index): centres (world, m) and how
  /// often the map observed them; the voxel size; and how many ROI voxels are not free.
  std::vector<Eigen::Vector3f> voxel_centers_m;
  std::vector<uint16_t> voxel_observations;
  double voxel_size_m = 0.2;
  size_t roi_nonfree_voxels = 0;

  struct Neighbor {
    uint32_t node;
    uint32_t edge;
  };
  /// Builds the adjacency lists and the connected components. Call after changing edges.
  void finalize();
  size_t nodeCount() const { return views.size(); }
  const Neighbor* neighborsBegin(uint32_t v) const { return adjacency_.data() + offsets_[v]; }
  const Neighbor* neighborsEnd(uint32_t v) const { return adjacency_.data() + offsets_[v + 1]; }
  size_t degree(uint32_t v) const { return offsets_[v + 1] - offsets_[v]; }
  uint32_t componentOf(uint32_t v) const { return component_[v]; }
  size_t componentCount() const { return component_sizes_.size(); }
  size_t componentSize(uint32_t c) const { return component_sizes_[c]; }
  size_t largestComponentSize() const;
  /// The motion of an edge as a polyline from `from` (one of its ends) to the other end.
  std::vector<Vec3> motion(uint32_t edge, uint32_t from) const;
  size_t memoryBytes() const;

 private:
  std::vector<size_t> offsets_;
  std::vector<Neighbor> adjacency_;
  std::vector<uint32_t> component_;
  std::vector<size_t> component_sizes_;
};

/// Alg. 3: each candidate's K nearest matchable neighbours (kd-tree, Eq. 8), joined by a straight
/// line or RRT*. TBB-parallel over pairs; deterministic for params.seed (edges in pair order).
/// Throws Stopped ("motions") when `stop` says so.
ViewpointGraph buildGraph(std::vector<ViewPose> views, std::vector<ViewObservations> observations,
                          const MotionChecker& checker, const GraphParams& params, GraphStats* stats = nullptr,
                          const StopToken& stop = {});

/// Adds views (with what they observe) to a graph and joins each to its K nearest nodes (the
/// matchable ones if require_matchable; a take-off position has nothing to match) by straight
/// lines or RRT*. Returns the new nodes' ids; the graph is finalized again.
std::vector<uint32_t> addNodes(ViewpointGraph& graph, const std::vector<ViewPose>& views,
                               std::vector<ViewObservations> observations, const MotionChecker& checker,
                               const GraphParams& params, bool require_matchable);

/// Joins each of `nodes` to its `k` nearest among them by a straight line where the two are
/// matchable (Eq. 8, `alpha`) and the checker finds the line free: a pattern flown view to view
/// (the graph's K nearest of a pattern view are its dense candidates, rarely the next pattern
/// view). Pairs already joined are skipped. Returns the edges added; the graph is finalized.
size_t joinNearestStraight(ViewpointGraph& graph, const std::vector<uint32_t>& nodes, int k,
                           const MotionChecker& checker, double alpha);

/// Shortest travel distances along the graph's motions (Dijkstra), from a source to every node,
/// computed on demand and cached (up to max_cached_sources, least recently used dropped).
/// Thread safe.
class TravelDistances {
 public:
  /// max_cached_sources: rows kept (OptimiserOptions::distanceCacheSources gives the default).
  TravelDistances(const ViewpointGraph& graph, size_t max_cached_sources);
  /// Distances (m) from `source`; +inf where unreachable. The reference stays valid until
  /// max_cached_sources other sources have been asked for.
  std::shared_ptr<const std::vector<float>> from(uint32_t source) const;
  double between(uint32_t a, uint32_t b) const { return (*from(a))[b]; }
  /// The node sequence of a shortest path (a first, b last); empty if unreachable.
  std::vector<uint32_t> path(uint32_t a, uint32_t b) const;
  /// The flown polyline of that path (the edges' motions joined).
  std::vector<Vec3> polyline(uint32_t a, uint32_t b) const;
  const ViewpointGraph& graph() const { return graph_; }

 private:
  void dijkstra(uint32_t source, std::vector<float>* dist, std::vector<uint32_t>* parent_edge) const;
  const ViewpointGraph& graph_;
  size_t max_cached_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<uint32_t, std::pair<std::shared_ptr<const std::vector<float>>, uint64_t>> cache_;
  mutable uint64_t clock_ = 0;
};

}  // namespace plan3d
