#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/graph_file.hpp"
#include "house_fixture.hpp"
#include "pipeline/graph_build.hpp"

using namespace plan3d;

namespace {

// A free 20 x 20 x 10 m box (0.2 m voxels) with a wall across x = 10 m, open above 6 m.
VoxelGrid wallGrid() {
  VoxelGrid grid(Eigen::Vector3i(100, 100, 50), Eigen::Vector3i::Constant(VoxelGrid::kKeyOffset), 0.2, VoxelState::kFree);
  grid.fill(Eigen::Vector3i(49, 0, 0), Eigen::Vector3i(50, 99, 29), VoxelState::kOccupied);
  return grid;
}

FlightSpace boxSpace() {
  FlightSpace space;
  space.bounds = Box3(Vec3(0, 0, 0), Vec3(20, 20, 10));
  space.min_altitude_m = 1;
  return space;
}

}  // namespace

TEST_CASE("matchability is Eq. 8 on the coarse sets, and symmetric", "[motion]") {
  const std::vector<uint32_t> a = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<uint32_t> b = {7, 8, 9, 10, 11, 12};  // 4 shared, mean size 8: 4 >= 0.4 * 8
  const std::vector<uint32_t> c = {10, 11, 12, 13};       // 1 shared, mean size 7
  CHECK(matchable(a, b, 0.4));
  CHECK(matchable(b, a, 0.4));
  CHECK_FALSE(matchable(a, c, 0.4));
  CHECK_FALSE(matchable(c, a, 0.4));
  CHECK_FALSE(matchable(a, b, 0.6));
  CHECK_FALSE(matchable(std::vector<uint32_t>{}, a, 0.0));
  const test::House& h = test::house(600);
  for (const GraphEdge& e : h.graph().edges) {
    CHECK(matchable(h.graph().observations[e.a], h.graph().observations[e.b], h.options().graph.alpha));
    CHECK(matchable(h.graph().observations[e.b], h.graph().observations[e.a], h.options().graph.alpha));
  }
}

TEST_CASE("every edge's motion is collision-free when rechecked at a finer step", "[motion]") {
  const test::House& h = test::house(600);
  REQUIRE(h.graph().edges.size() > 300);
  const MotionChecker fine(*h.space().validator, h.options().graph.motion.check_step_m / 4);
  size_t rrt = 0;
  for (uint32_t i = 0; i < h.graph().edges.size(); ++i) {
    const GraphEdge& e = h.graph().edges[i];
    const std::vector<Vec3> m = h.graph().motion(i, e.a);
    CHECK(m.front() == h.graph().views[e.a].position_m);
    CHECK(m.back() == h.graph().views[e.b].position_m);
    CHECK(fine.pathValid(m));
    CHECK(polylineLength(m) == Approx(e.length_m).epsilon(1e-5));
    CHECK(e.length_m >= (m.front() - m.back()).norm() - 1e-4);
    rrt += e.path != GraphEdge::kStraight;
  }
  CHECK(h.stats().motions.rrt == rrt);
  CHECK(h.graph().largestComponentSize() > h.graph().nodeCount() / 2);
}

TEST_CASE("RRT* finds a way around an obstacle, deterministically for a seed", "[motion]") {
  VoxelGrid grid = wallGrid();
  const FlightSpace space = boxSpace();
  const PositionValidator validator(grid, space, DroneModel());
  const MotionChecker checker(validator, 0.1);
  const Vec3 a(5, 10, 3), b(15, 10, 3);
  REQUIRE(checker.positionValid(a));
  REQUIRE(checker.positionValid(b));
  CHECK_FALSE(checker.segmentValid(a, b));
  MotionParams p;
  p.rrt_iterations = 3000;
  p.rrt_time_limit_s = 10;
  const auto path = planRrtStar(checker, a, b, p, 42);
  REQUIRE(path.has_value());
  CHECK(checker.pathValid(*path, 0.02));
  double top = 0;
  for (const Vec3& q : *path) top = std::max(top, q.z());
  CHECK(top > 6.0);  // over the wall
  CHECK(polylineLength(*path) < 3 * (b - a).norm());
  const auto again = planRrtStar(checker, a, b, p, 42);
  REQUIRE(again.has_value());
  CHECK(*again == *path);
  // Closed off: no path.
  grid.fill(Eigen::Vector3i(49, 0, 0), Eigen::Vector3i(50, 99, 49), VoxelState::kOccupied);
  const PositionValidator closed(grid, space, DroneModel());
  CHECK_FALSE(planRrtStar(MotionChecker(closed, 0.1), a, b, p, 42).has_value());
}

TEST_CASE("pattern views are joined to their nearest matchable ones by free straight lines only", "[motion]") {
  const VoxelGrid grid = wallGrid();
  const FlightSpace space = boxSpace();
  const PositionValidator validator(grid, space, DroneModel());
  const MotionChecker checker(validator, 0.1);
  ViewpointGraph g;
  auto add = [&](const Vec3& p, std::vector<uint32_t> cells) {
    ViewPose pose;
    pose.position_m = p;
    g.views.push_back(pose);
    g.observations.emplace_back(std::vector<std::pair<uint32_t, float>>{}, cells, 1.0);
  };
  add(Vec3(5, 5, 3), {1, 2, 3, 4});    // 0
  add(Vec3(5, 8, 3), {2, 3, 4, 5});    // 1: matches 0, line free
  add(Vec3(15, 5, 3), {1, 2, 3, 4});   // 2: matches 0, but the wall is between
  add(Vec3(5, 11, 3), {7, 8, 9});      // 3: near 1, sees nothing of what it sees
  add(Vec3(5, 14, 3), {7, 8, 9, 10});  // 4: matches 3
  g.finalize();
  CHECK(joinNearestStraight(g, {0, 1, 2, 3, 4}, 2, checker, 0.4) == 2);
  std::set<std::pair<uint32_t, uint32_t>> joined;
  for (const GraphEdge& e : g.edges) {
    joined.insert({std::min(e.a, e.b), std::max(e.a, e.b)});
    CHECK(e.path == GraphEdge::kStraight);
    CHECK(e.length_m == Approx((g.views[e.a].position_m - g.views[e.b].position_m).norm()));
  }
  CHECK(joined == std::set<std::pair<uint32_t, uint32_t>>{{0, 1}, {3, 4}});
  CHECK(g.componentOf(0) == g.componentOf(1));
  CHECK(g.componentOf(0) != g.componentOf(2));
  // Again: nothing new (pairs already joined are skipped); a node that is not in the graph is an error.
  CHECK(joinNearestStraight(g, {0, 1, 2, 3, 4}, 2, checker, 0.4) == 0);
  CHECK(g.edges.size() == 2);
  CHECK_THROWS_WITH(joinNearestStraight(g, {0, 9}, 2, checker, 0.4), Catch::Contains("nodes"));
  CHECK_THROWS_WITH(joinNearestStraight(g, {0, 1}, 0, checker, 0.4), Catch::Contains("k"));
}

TEST_CASE("travel distances are shortest paths over the motions", "[motion]") {
  const test::House& h = test::house(600);
  const TravelDistances travel(h.graph(), 16);
  uint32_t s = 0;
  while (h.graph().componentSize(h.graph().componentOf(s)) != h.graph().largestComponentSize()) ++s;
  const auto d = travel.from(s);
  CHECK((*d)[s] == 0.0f);
  size_t reachable = 0;
  for (uint32_t v = 0; v < h.graph().nodeCount(); ++v) {
    const bool same = h.graph().componentOf(v) == h.graph().componentOf(s);
    CHECK(std::isfinite((*d)[v]) == same);
    if (!same) continue;
    ++reachable;
    // Triangle inequality over every edge: no edge offers a shortcut.
    for (auto it = h.graph().neighborsBegin(v); it != h.graph().neighborsEnd(v); ++it)
      CHECK((*d)[it->node] <= (*d)[v] + h.graph().edges[it->edge].length_m + 1e-3f);
  }
  CHECK(reachable == h.graph().largestComponentSize());
  // The path's polyline has the path's length and starts and ends at the two views.
  uint32_t far = s;
  for (uint32_t v = 0; v < h.graph().nodeCount(); ++v)
    if (std::isfinite((*d)[v]) && (*d)[v] > (*d)[far]) far = v;
  const std::vector<Vec3> line = travel.polyline(s, far);
  CHECK(polylineLength(line) == Approx((*d)[far]).epsilon(1e-4));
  CHECK(line.front() == h.graph().views[s].position_m);
  CHECK(line.back() == h.graph().views[far].position_m);
  CHECK(travel.between(far, s) == Approx((*d)[far]).epsilon(1e-5));
}

TEST_CASE("graph building is deterministic for a seed", "[motion]") {
  const test::House& h = test::house(600);
  GraphBuildStats stats;
  const ViewpointGraph again = buildCandidateGraph(h.job(), h.scan().views, h.map(), h.space(), h.scoring(), h.options(), &stats);
  REQUIRE(again.edges.size() == h.graph().edges.size());
  for (size_t i = 0; i < again.edges.size(); ++i) {
    CHECK(again.edges[i].a == h.graph().edges[i].a);
    CHECK(again.edges[i].b == h.graph().edges[i].b);
    CHECK(again.edges[i].length_m == h.graph().edges[i].length_m);
  }
  for (size_t i = 0; i < again.nodeCount(); ++i) CHECK(again.observations[i] == h.graph().observations[i]);
}

TEST_CASE("the graph file saves and loads back identically; corrupt files are clear errors", "[motion]") {
  const test::House& h = test::house(600);
  const std::string path = (std::filesystem::temp_directory_path() / "plan3d_test_graph.bin").string();
  saveGraph(h.graph(), path);
  const ViewpointGraph g = loadGraph(path);
  REQUIRE(g.nodeCount() == h.graph().nodeCount());
  for (size_t i = 0; i < g.nodeCount(); ++i) {
    CHECK(g.views[i].position_m == h.graph().views[i].position_m);
    CHECK(g.views[i].yaw_rad == h.graph().views[i].yaw_rad);
    CHECK(g.observations[i] == h.graph().observations[i]);
  }
  REQUIRE(g.edges.size() == h.graph().edges.size());
  for (size_t i = 0; i < g.edges.size(); ++i) {
    CHECK(g.edges[i].a == h.graph().edges[i].a);
    CHECK(g.edges[i].path == h.graph().edges[i].path);
    CHECK(g.edges[i].length_m == h.graph().edges[i].length_m);
  }
  CHECK(g.rrt_paths == h.graph().rrt_paths);
  CHECK(g.voxel_centers_m == h.graph().voxel_centers_m);
  CHECK(g.voxel_observations == h.graph().voxel_observations);
  CHECK(g.roi_nonfree_voxels == h.graph().roi_nonfree_voxels);
  CHECK(g.componentCount() == h.graph().componentCount());

  // Flip one byte in the middle: the checksum catches it.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    bytes = s.str();
  }
  std::string bad = bytes;
  bad[bad.size() / 2] ^= 0x40;
  std::ofstream(path + ".bad", std::ios::binary) << bad;
  CHECK_THROWS_WITH(loadGraph(path + ".bad"), Catch::Contains("checksum"));
  std::ofstream(path + ".short", std::ios::binary) << bytes.substr(0, 100);
  CHECK_THROWS_AS(loadGraph(path + ".short"), InputError);
  std::ofstream(path + ".junk", std::ios::binary) << "hello";
  CHECK_THROWS_WITH(loadGraph(path + ".junk"), Catch::Contains("not a plan3d graph file"));
  CHECK_THROWS_WITH(loadGraph("/nonexistent/graph.bin"), Catch::Contains("no such file"));
}

TEST_CASE("bad graph options are clear errors", "[motion]") {
  GraphParams p;
  p.k_neighbors = 0;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("graph.k_neighbors"));
  p = GraphParams();
  p.alpha = 1.5;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("graph.alpha"));
  p = GraphParams();
  p.motion.check_step_m = 0;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("motion.check_step"));
}
