#include "motion/graph.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <nanoflann.hpp>
#include <queue>
#include <set>

#include "core/error.hpp"
#include "core/timer.hpp"

namespace plan3d {
namespace {

struct PositionCloud {
  const std::vector<ViewPose>& views;
  size_t kdtree_get_point_count() const { return views.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return views[i].position_m[static_cast<int>(dim)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionCloud>,
                                                   PositionCloud, 3, uint32_t>;

uint64_t mix(uint64_t x) {  // splitmix64
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

void GraphParams::check() const {
  if (k_neighbors < 1 || k_neighbors > 1000)
    throw InputError("graph.k_neighbors", toText(k_neighbors), "must be within [1, 1000]");
  requireInRange(alpha, 0.0, 1.0, "graph.alpha");
  if (search_factor < 1 || search_factor > 100)
    throw InputError("graph.search_factor", toText(search_factor), "must be within [1, 100]");
  motion.check();
}

bool matchable(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b, double alpha) {
  if (a.empty() || b.empty()) return false;
  return static_cast<double>(sortedIntersectionSize(a, b)) >=
         alpha * 0.5 * static_cast<double>(a.size() + b.size());
}

bool matchable(const ViewObservations& a, const ViewObservations& b, double alpha) {
  return matchable(a.coarseCells(), b.coarseCells(), alpha);
}

void ViewpointGraph::finalize() {
  const size_t n = views.size();
  offsets_.assign(n + 1, 0);
  for (const GraphEdge& e : edges) {
    ++offsets_[e.a + 1];
    ++offsets_[e.b + 1];
  }
  for (size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  adjacency_.assign(offsets_[n], Neighbor{0, 0});
  std::vector<size_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (uint32_t i = 0; i < edges.size(); ++i) {
    adjacency_[fill[edges[i].a]++] = {edges[i].b, i};
    adjacency_[fill[edges[i].b]++] = {edges[i].a, i};
  }
  component_.assign(n, UINT32_MAX);
  component_sizes_.clear();
  std::vector<uint32_t> stack;
  for (uint32_t s = 0; s < n; ++s) {
    if (component_[s] != UINT32_MAX) continue;
    const auto c = static_cast<uint32_t>(component_sizes_.size());
    component_sizes_.push_back(0);
    stack.push_back(s);
    component_[s] = c;
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      ++component_sizes_[c];
      for (const Neighbor* it = neighborsBegin(v); it != neighborsEnd(v); ++it) {
        if (component_[it->node] == UINT32_MAX) {
          component_[it->node] = c;
          stack.push_back(it->node);
        }
      }
    }
  }
}

size_t ViewpointGraph::largestComponentSize() const {
  return component_sizes_.empty() ? 0 : *std::max_element(component_sizes_.begin(), component_sizes_.end());
}

std::vector<Vec3> ViewpointGraph::motion(uint32_t edge, uint32_t from) const {
  const GraphEdge& e = edges[edge];
  std::vector<Vec3> points;
  if (e.path == GraphEdge::kStraight) {
    points = {views[e.a].position_m, views[e.b].position_m};
  } else {
    points = rrt_paths[e.path];
  }
  if (from == e.b) std::reverse(points.begin(), points.end());
  return points;
}

size_t ViewpointGraph::memoryBytes() const {
  size_t bytes = views.capacity() * sizeof(ViewPose) + edges.capacity() * sizeof(GraphEdge) +
                 adjacency_.capacity() * sizeof(Neighbor) + offsets_.capacity() * sizeof(size_t) +
                 component_.capacity() * sizeof(uint32_t);
  for (const auto& o : observations) bytes += o.memoryBytes();
  for (const auto& p : rrt_paths) bytes += p.capacity() * sizeof(Vec3);
  return bytes;
}

ViewpointGraph buildGraph(std::vector<ViewPose> views, std::vector<ViewObservations> observations,
                          const MotionChecker& checker, const GraphParams& params, GraphStats* stats,
                          const StopToken& stop) {
  params.check();
  if (views.size() != observations.size())
    throw std::logic_error("buildGraph: one observation set per view expected");
  Stopwatch watch;
  ViewpointGraph graph;
  graph.views = std::move(views);
  graph.observations = std::move(observations);
  const size_t n = graph.views.size();

  // Matchable neighbours: each candidate takes its K nearest matchable candidates among its
  // search_factor * K nearest (kd-tree). NOTE: with orientations spread over the ROI's angular
  // radius, most of the plain K nearest neighbours of a view near the building look elsewhere and
  // fail Eq. 8, which splits the graph; looking a little further keeps it connected.
  std::vector<std::vector<uint32_t>> coarse(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) { coarse[i] = graph.observations[i].coarseCells(); });
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  size_t unmatchable = 0;
  if (n > 1) {
    const PositionCloud cloud{graph.views};
    KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    const size_t k = std::min<size_t>(static_cast<size_t>(params.k_neighbors) * params.search_factor + 1, n);
    std::vector<std::vector<uint32_t>> chosen(n);
    std::vector<size_t> rejected(n, 0);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
      std::vector<uint32_t> idx(k);
      std::vector<double> d2(k);
      const double q[3] = {graph.views[i].position_m.x(), graph.views[i].position_m.y(), graph.views[i].position_m.z()};
      idx.resize(tree.knnSearch(q, k, idx.data(), d2.data()));
      for (uint32_t j : idx) {  // nearest first
        if (j == i) continue;
        if (static_cast<int>(chosen[i].size()) >= params.k_neighbors) break;
        if (matchable(coarse[i], coarse[j], params.alpha)) {
          chosen[i].push_back(j);
        } else {
          ++rejected[i];
        }
      }
    });
    for (uint32_t i = 0; i < n; ++i) {
      unmatchable += rejected[i];
      for (uint32_t j : chosen[i]) pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  }

  // A motion for every matchable pair, in parallel.
  enum class Outcome : uint8_t { kStraight, kRrt, kFailed };
  std::vector<Outcome> outcome(pairs.size());
  std::vector<std::vector<Vec3>> paths(pairs.size());
  std::atomic<bool> stopped{false};
  tbb::parallel_for(size_t(0), pairs.size(), [&](size_t p) {
    // A motion (an RRT* search) is the unit of work: once stopped, the rest are skipped.
    if (stopped.load(std::memory_order_relaxed) || (p % 16 == 0 && stop.stop())) {
      stopped = true;
      return;
    }
    const auto [a, b] = pairs[p];
    const Vec3& pa = graph.views[a].position_m;
    const Vec3& pb = graph.views[b].position_m;
    if (checker.segmentValid(pa, pb)) {
      outcome[p] = Outcome::kStraight;
      return;
    }
    auto path = planRrtStar(checker, pa, pb, params.motion, mix(params.seed ^ (uint64_t(a) << 32 | b)));
    if (path) {
      outcome[p] = Outcome::kRrt;
      paths[p] = std::move(*path);
    } else {
      outcome[p] = Outcome::kFailed;
    }
  });

  if (stopped) stop.check("motions");
  GraphStats local;
  local.pairs = pairs.size();
  local.unmatchable = unmatchable;
  for (size_t p = 0; p < pairs.size(); ++p) {
    const auto [a, b] = pairs[p];
    switch (outcome[p]) {
      case Outcome::kFailed: ++local.rrt_failed; break;
      case Outcome::kStraight:
        ++local.straight;
        graph.edges.push_back({a, b, static_cast<float>((graph.views[a].position_m - graph.views[b].position_m).norm()),
                               GraphEdge::kStraight});
        break;
      case Outcome::kRrt:
        ++local.rrt;
        graph.edges.push_back({a, b, static_cast<float>(polylineLength(paths[p])),
                               static_cast<uint32_t>(graph.rrt_paths.size())});
        graph.rrt_paths.push_back(std::move(paths[p]));
        break;
    }
  }
  graph.finalize();
  local.seconds = watch.seconds();
  if (stats) *stats = local;
  return graph;
}

std::vector<uint32_t> addNodes(ViewpointGraph& graph, const std::vector<ViewPose>& views,
                               std::vector<ViewObservations> observations, const MotionChecker& checker,
                               const GraphParams& params, bool require_matchable) {
  params.check();
  const auto first = static_cast<uint32_t>(graph.views.size());
  graph.views.insert(graph.views.end(), views.begin(), views.end());
  for (auto& o : observations) graph.observations.push_back(std::move(o));
  const size_t n = graph.views.size();
  const PositionCloud cloud{graph.views};
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const size_t k = std::min<size_t>(static_cast<size_t>(params.k_neighbors) * params.search_factor + 1, n);
  std::vector<std::vector<GraphEdge>> found(views.size());
  std::vector<std::vector<std::vector<Vec3>>> found_paths(views.size());
  tbb::parallel_for(size_t(0), views.size(), [&](size_t t) {
    const auto i = static_cast<uint32_t>(first + t);
    std::vector<uint32_t> idx(k);
    std::vector<double> d2(k);
    const double q[3] = {graph.views[i].position_m.x(), graph.views[i].position_m.y(), graph.views[i].position_m.z()};
    idx.resize(tree.knnSearch(q, k, idx.data(), d2.data()));
    const std::vector<uint32_t> mine = graph.observations[i].coarseCells();
    for (uint32_t j : idx) {
      if (j == i || (j >= first && j < i)) continue;  // pairs among new nodes: from the later one
      if (static_cast<int>(found[t].size()) >= params.k_neighbors) break;
      if (require_matchable && !matchable(mine, graph.observations[j].coarseCells(), params.alpha)) continue;
      const Vec3& a = graph.views[i].position_m;
      const Vec3& b = graph.views[j].position_m;
      if (checker.segmentValid(a, b)) {
        found[t].push_back({i, j, static_cast<float>((a - b).norm()), GraphEdge::kStraight});
        continue;
      }
      auto path = planRrtStar(checker, a, b, params.motion, mix(params.seed ^ (uint64_t(i) << 32 | j)));
      if (path) {
        found[t].push_back({i, j, static_cast<float>(polylineLength(*path)), 0});
        found_paths[t].push_back(std::move(*path));
      }
    }
  });
  for (size_t t = 0; t < views.size(); ++t) {
    size_t p = 0;
    for (GraphEdge e : found[t]) {
      if (e.path != GraphEdge::kStraight) {
        e.path = static_cast<uint32_t>(graph.rrt_paths.size());
        graph.rrt_paths.push_back(std::move(found_paths[t][p++]));
      }
      graph.edges.push_back(e);
    }
  }
  graph.finalize();
  std::vector<uint32_t> ids(views.size());
  for (size_t t = 0; t < views.size(); ++t) ids[t] = static_cast<uint32_t>(first + t);
  return ids;
}

size_t joinNearestStraight(ViewpointGraph& graph, const std::vector<uint32_t>& nodes, int k,
                           const MotionChecker& checker, double alpha) {
  if (k < 1) throw InputError("k", toText(k), "must be at least 1");
  for (uint32_t v : nodes)
    if (v >= graph.nodeCount()) throw InputError("nodes", toText(v), "is not a node of the graph");
  auto key = [](uint32_t x, uint32_t y) { return std::make_pair(std::min(x, y), std::max(x, y)); };
  std::set<std::pair<uint32_t, uint32_t>> pairs;
  for (const GraphEdge& e : graph.edges) pairs.insert(key(e.a, e.b));
  // The candidate pairs: each node's k nearest (a few hundred pattern views: all pairs is cheap).
  std::vector<std::pair<uint32_t, uint32_t>> wanted;
  for (uint32_t a : nodes) {
    std::vector<std::pair<double, uint32_t>> by_distance;
    for (uint32_t b : nodes)
      if (b != a) by_distance.push_back({(graph.views[a].position_m - graph.views[b].position_m).squaredNorm(), b});
    const size_t keep = std::min(by_distance.size(), static_cast<size_t>(k));
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<long>(keep), by_distance.end());
    for (size_t i = 0; i < keep; ++i)
      if (pairs.insert(key(a, by_distance[i].second)).second) wanted.push_back(key(a, by_distance[i].second));
  }
  std::vector<char> free(wanted.size(), 0);
  tbb::parallel_for(size_t(0), wanted.size(), [&](size_t i) {
    const auto [a, b] = wanted[i];
    free[i] = matchable(graph.observations[a].coarseCells(), graph.observations[b].coarseCells(), alpha) &&
              checker.segmentValid(graph.views[a].position_m, graph.views[b].position_m);
  });
  size_t added = 0;
  for (size_t i = 0; i < wanted.size(); ++i) {
    if (!free[i]) continue;
    const auto [a, b] = wanted[i];
    graph.edges.push_back(
        {a, b, static_cast<float>((graph.views[a].position_m - graph.views[b].position_m).norm()), GraphEdge::kStraight});
    ++added;
  }
  graph.finalize();
  return added;
}

TravelDistances::TravelDistances(const ViewpointGraph& graph, size_t max_cached_sources)
    : graph_(graph), max_cached_(std::max<size_t>(1, max_cached_sources)) {}

void TravelDistances::dijkstra(uint32_t source, std::vector<float>* dist, std::vector<uint32_t>* parent_edge) const {
  const size_t n = graph_.nodeCount();
  dist->assign(n, std::numeric_limits<float>::infinity());
  if (parent_edge) parent_edge->assign(n, UINT32_MAX);
  using Item = std::pair<float, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  (*dist)[source] = 0;
  queue.emplace(0.f, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > (*dist)[v]) continue;
    for (auto it = graph_.neighborsBegin(v); it != graph_.neighborsEnd(v); ++it) {
      const float nd = d + graph_.edges[it->edge].length_m;
      if (nd < (*dist)[it->node]) {
        (*dist)[it->node] = nd;
        if (parent_edge) (*parent_edge)[it->node] = it->edge;
        queue.emplace(nd, it->node);
      }
    }
  }
}

std::shared_ptr<const std::vector<float>> TravelDistances::from(uint32_t source) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(source);
    if (it != cache_.end()) {
      it->second.second = ++clock_;
      return it->second.first;
    }
  }
  auto dist = std::make_shared<std::vector<float>>();
  dijkstra(source, dist.get(), nullptr);
  std::lock_guard<std::mutex> lock(mutex_);
  if (cache_.size() >= max_cached_) {
    auto oldest = cache_.begin();
    for (auto it = cache_.begin(); it != cache_.end(); ++it)
      if (it->second.second < oldest->second.second) oldest = it;
    cache_.erase(oldest);
  }
  cache_[source] = {dist, ++clock_};
  return dist;
}

std::vector<uint32_t> TravelDistances::path(uint32_t a, uint32_t b) const {
  std::vector<float> dist;
  std::vector<uint32_t> parent;
  dijkstra(a, &dist, &parent);
  if (!std::isfinite(dist[b])) return {};
  std::vector<uint32_t> nodes{b};
  for (uint32_t v = b; v != a;) {
    const GraphEdge& e = graph_.edges[parent[v]];
    v = e.a == v ? e.b : e.a;
    nodes.push_back(v);
  }
  std::reverse(nodes.begin(), nodes.end());
  return nodes;
}

std::vector<Vec3> TravelDistances::polyline(uint32_t a, uint32_t b) const {
  const std::vector<uint32_t> nodes = path(a, b);
  std::vector<Vec3> points;
  if (nodes.empty()) return points;
  points.push_back(graph_.views[nodes[0]].position_m);
  for (size_t i = 0; i + 1 < nodes.size(); ++i) {
    // The edge between consecutive nodes of a shortest path: the shortest one joining them.
    uint32_t best = UINT32_MAX;
    for (auto it = graph_.neighborsBegin(nodes[i]); it != graph_.neighborsEnd(nodes[i]); ++it) {
      if (it->node == nodes[i + 1] &&
          (best == UINT32_MAX || graph_.edges[it->edge].length_m < graph_.edges[best].length_m))
        best = it->edge;
    }
    const std::vector<Vec3> m = graph_.motion(best, nodes[i]);
    points.insert(points.end(), m.begin() + 1, m.end());
  }
  return points;
}

}  // namespace plan3d
