#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.hpp"
#include "house_fixture.hpp"
#include "io/graph_file.hpp"
#include "io/json_io.hpp"
#include "io/plan_json.hpp"
#include "pipeline/plan_job.hpp"
#include "planning/methods.hpp"

using namespace plan3d;

namespace {
PlanJobResult plan(const std::string& method, Budget budget, int local_search = 200) {
  const test::House& h = test::house();
  PlanJobOptions o;
  o.method = method;
  o.budget = budget;
  o.optimiser.local_search_moves = local_search;
  o.optimiser.milp.time_limit_s = 10;
  o.optimiser.milp.reduced_candidates = 25;
  return planJob(h.prep, o);
}
}  // namespace

TEST_CASE("the trajectory model: cruise between viewpoints, slow near them, 3 s each", "[planning]") {
  TrajectoryParams p;
  // 30 m straight, viewpoints at both ends: 3 m slow at each end (12 s) + 24 m cruise (8 s).
  const TrajectoryEstimate t = estimateTrajectory({Vec3(0, 0, 0), Vec3(30, 0, 0)}, {0.0, 30.0}, p);
  CHECK(t.length_m == Approx(30));
  CHECK(t.flight_time_s == Approx(20).margin(0.3));
  CHECK(t.total_time_s == Approx(26).margin(0.3));
  // No viewpoints in between: cruise all the way.
  CHECK(estimateTrajectory({Vec3(0, 0, 0), Vec3(30, 0, 0)}, {}, p).flight_time_s == Approx(10).margin(0.3));
  // A path that doubles back is flown, not skipped.
  const TrajectoryEstimate back = estimateTrajectory({Vec3(0, 0, 0), Vec3(30, 0, 0), Vec3(0, 0, 0)}, {}, p);
  CHECK(back.flight_time_s > 18);
  CHECK(p.viewCostSeconds() == Approx(13.0));
}

TEST_CASE("every method gives a plan within budget that passes its recheck", "[planning]") {
  for (const PlanMethod& method : planMethods()) {
    const std::string m = method.name;
    if (method.kind == PlanMethod::Kind::kExact) continue;  // small graphs only
    for (Budget b : {Budget{Budget::Kind::kDistance, 120.0}, Budget{Budget::Kind::kTime, 300.0}}) {
      INFO(m << " budget " << b.value << " " << b.unit());
      const PlanJobResult r = plan(m, b, 50);
      CHECK(r.check_errors.empty());
      for (const auto& e : r.check_errors) WARN(e);
      const Plan& p = r.plan;
      CHECK(p.viewpoints.size() >= 2);
      CHECK((b.kind == Budget::Kind::kDistance ? p.length_m : p.total_time_s) <= b.value + 1e-6);
      CHECK(p.segments.size() + 1 == p.viewpoints.size());
      CHECK(p.objective > 0);
    }
  }
}

TEST_CASE("plans are deterministic, rechecked at a finer step, and consecutive views match", "[planning]") {
  const test::House& h = test::house();
  const PlanJobResult a = plan("recursive", {Budget::Kind::kDistance, 150.0});
  const PlanJobResult b = plan("recursive", {Budget::Kind::kDistance, 150.0});
  REQUIRE(a.plan.viewpoints.size() == b.plan.viewpoints.size());
  for (size_t i = 0; i < a.plan.viewpoints.size(); ++i) CHECK(a.plan.viewpoints[i].node == b.plan.viewpoints[i].node);
  const MotionChecker finer(*h.space().validator, 0.01);
  for (const auto& s : a.plan.segments) CHECK(finer.pathValid(s));
  for (size_t i = 0; i + 1 < a.plan.viewpoints.size(); ++i)
    CHECK(matchable(h.graph().observations[a.plan.viewpoints[i].node], h.graph().observations[a.plan.viewpoints[i + 1].node],
                    0.4));
  // The recheck catches a broken plan.
  Plan broken = a.plan;
  broken.segments[0].push_back(Vec3(1000, 1000, 1000));
  CHECK_FALSE(checkPlan(broken, h.graph(), *h.space().checker, PlanOptions()).empty());
}

TEST_CASE("a home position starts and ends the plan", "[planning]") {
  const test::House& h = test::house();
  PlanJobOptions o;
  o.budget = {Budget::Kind::kDistance, 120.0};
  o.home_m = h.graph().views[3].position_m + Vec3(0.05, 0.05, 0.0);
  o.optimiser.local_search_moves = 20;
  const PlanJobResult r = planJob(h.prep, o);
  CHECK(r.check_errors.empty());
  REQUIRE(r.plan.viewpoints.size() > 2);
  CHECK(r.plan.viewpoints.front().type == PlanViewpoint::Type::kHome);
  CHECK(r.plan.viewpoints.back().type == PlanViewpoint::Type::kHome);
  CHECK((r.plan.viewpoints.front().pose.position_m - *o.home_m).norm() < 1e-9);
  o.home_m = Vec3(0, 0, 1.0);  // inside the house
  CHECK_THROWS_WITH(planJob(h.prep, o), Catch::Contains("home"));
}

TEST_CASE("bad budgets and methods are clear errors; a tiny budget is an empty plan", "[planning]") {
  CHECK_THROWS_WITH(plan("recursive", {Budget::Kind::kDistance, -5}), Catch::Contains("budget_m = -5"));
  CHECK_THROWS_WITH(plan("recursive", {Budget::Kind::kDistance, std::nan("")}), Catch::Contains("budget_m"));
  CHECK_THROWS_WITH(plan("recursive", {Budget::Kind::kTime, 0}), Catch::Contains("budget_s = 0"));
  CHECK_THROWS_WITH(plan("teleport", {Budget::Kind::kDistance, 100}), Catch::Contains("method = teleport"));
  const PlanJobResult tiny = plan("recursive", {Budget::Kind::kDistance, 1e-3});
  CHECK(tiny.plan.viewpoints.size() == 1);
  CHECK(tiny.plan.length_m == 0);
  CHECK(tiny.check_errors.empty());
  // A time budget below the first viewpoint's 3 s: nothing fits at all.
  const PlanJobResult none = plan("recursive", {Budget::Kind::kTime, 1.0});
  CHECK(none.plan.status == PlanStatus::kBudgetTooSmall);
}

TEST_CASE("plan.json round trip keeps viewpoints, types and segments", "[planning]") {
  const PlanJobResult r = plan("recursive", {Budget::Kind::kDistance, 100.0}, 20);
  const Json j = planToJson(r.plan, r.check_errors);
  CHECK(j["schema"] == "plan3d.plan");
  CHECK(j["version"] == 1);
  for (const char* key : {"method", "status", "budget", "length_m", "flight_time_s", "objective", "viewpoints", "segments"})
    CHECK(j.contains(key));
  const Plan back = planFromJson(j);
  REQUIRE(back.viewpoints.size() == r.plan.viewpoints.size());
  for (size_t i = 0; i < back.viewpoints.size(); ++i) {
    CHECK((back.viewpoints[i].pose.position_m - r.plan.viewpoints[i].pose.position_m).norm() < 1e-9);
    CHECK(back.viewpoints[i].type == r.plan.viewpoints[i].type);
    CHECK(back.viewpoints[i].node == r.plan.viewpoints[i].node);
  }
  CHECK(back.segments.size() == r.plan.segments.size());
  // A graph node is an id: a negative, fractional or oversized one names the field.
  for (double node : {-1.0, 2.5, 5e9}) {
    Json bad_node = j;
    bad_node["viewpoints"][0]["node"] = node;
    CHECK_THROWS_WITH(planFromJson(bad_node), Catch::Contains("plan.viewpoints[0].node"));
  }
  Json bad = j;
  bad["viewpoints"][0]["pitch_deg"] = 30;
  CHECK_THROWS_WITH(planFromJson(bad), Catch::Contains("plan.viewpoints[0].pitch"));
  bad = j;
  bad["schema"] = "other";
  CHECK_THROWS_WITH(planFromJson(bad), Catch::Contains("plan.schema"));
  // The objective's model: kept, read as the paper's where absent (older plans), a string.
  CHECK(j["objective_model"] == "best-views");
  CHECK(back.objective_model == "best-views");
  bad = j;
  bad.erase("objective_model");
  CHECK(planFromJson(bad).objective_model == "paper");
  bad["objective_model"] = 3;
  CHECK_THROWS_WITH(planFromJson(bad), Catch::Contains("plan.objective_model = 3: must be a string"));
}

TEST_CASE("the portfolio keeps the best improved seed path and names it", "[planning]") {
  std::set<std::string> winners;
  // On the house these budgets make different seeds win.
  for (double budget : {40.0, 60.0, 150.0}) {
    const PlanJobResult portfolio = plan("portfolio", {Budget::Kind::kDistance, budget}, 50);
    winners.insert(portfolio.plan.seed);
    double best = -1;
    std::string best_seed;
    for (const std::string& seed : portfolioSeeds()) {
      // Each seed's own +improved method gets exactly the help the portfolio gives it.
      const PlanJobResult r = plan(seed + "+improved", {Budget::Kind::kDistance, budget}, 50);
      INFO("budget " << budget << ": portfolio " << portfolio.plan.objective << " (seed " << portfolio.plan.seed
                     << "), " << seed << "+improved " << r.plan.objective);
      CHECK(r.check_errors.empty());
      if (r.plan.objective > best) {
        best = r.plan.objective;
        best_seed = seed;
      }
    }
    INFO("budget " << budget);
    // Its objective is the best seed's, and plan.json names that seed (ties: the first).
    CHECK(portfolio.plan.objective == Approx(best).epsilon(1e-12));
    CHECK(portfolio.plan.seed == best_seed);
    CHECK(portfolio.plan.method == "portfolio");
  }
  // More than one seed wins somewhere: the alternatives are not dead weight.
  CHECK(winners.size() >= 2);
}

TEST_CASE("the portfolio's seeds in parallel give the plan they give one after the other", "[planning]") {
  const test::House& h = test::house();
  PlanJobOptions o;
  o.method = "portfolio";
  o.budget = {Budget::Kind::kDistance, 150.0};
  o.optimiser.local_search_moves = 50;
  const PlanJobResult parallel = planJob(h.prep, o);
  o.optimiser.parallel_seeds = false;
  const PlanJobResult sequential = planJob(h.prep, o);
  REQUIRE(parallel.plan.viewpoints.size() == sequential.plan.viewpoints.size());
  for (size_t i = 0; i < parallel.plan.viewpoints.size(); ++i)
    CHECK(parallel.plan.viewpoints[i].node == sequential.plan.viewpoints[i].node);
  CHECK(parallel.plan.objective == sequential.plan.objective);
  CHECK(parallel.plan.seed == sequential.plan.seed);
  CHECK(parallel.plan.evaluations == sequential.plan.evaluations);  // every seed's evaluations counted
}

TEST_CASE("a saved map and graph plan as the built ones, with no initial scan", "[planning]") {
  const test::House& h = test::house();
  const std::string dir = (std::filesystem::temp_directory_path() / "plan3d_test_saved").string();
  std::filesystem::create_directories(dir);
  h.map().save(dir + "/map.ot");
  saveGraph(h.graph(), dir + "/graph.bin");
  PrepareOptions o = test::smallHouseOptions(800);
  o.map_file = dir + "/map.ot";
  o.graph_file = dir + "/graph.bin";
  Preparation saved(o);
  PlanJobOptions po;
  po.budget = {Budget::Kind::kDistance, 120.0};
  po.optimiser.local_search_moves = 20;
  const PlanJobResult a = planJob(h.prep, po), b = planJob(saved, po);
  CHECK(b.check_errors.empty());
  CHECK(saved.graphLoaded());
  CHECK_FALSE(saved.hasScan());  // neither the map nor the graph needed the scan
  REQUIRE(a.plan.viewpoints.size() == b.plan.viewpoints.size());
  for (size_t i = 0; i < a.plan.viewpoints.size(); ++i) CHECK(a.plan.viewpoints[i].node == b.plan.viewpoints[i].node);
  CHECK(a.plan.objective == b.plan.objective);
}

TEST_CASE("a graph built on another map is refused, naming what differs", "[planning]") {
  const test::House& h = test::house();
  const ObservableSurface& surface = h.prep.surface();
  const Box3 bounds = planningBounds(h.job());
  CHECK_NOTHROW(checkGraphMatchesMap(h.graph(), h.grid(), surface, bounds, "graph"));
  ViewpointGraph g = h.graph();
  g.voxel_size_m = 0.4;
  CHECK_THROWS_WITH(checkGraphMatchesMap(g, h.grid(), surface, bounds, "graph"),
                    Catch::Contains("graph = 0.4 m voxels: was built on another map"));
  g = h.graph();
  g.voxel_centers_m.pop_back();
  CHECK_THROWS_WITH(checkGraphMatchesMap(g, h.grid(), surface, bounds, "graph"),
                    Catch::Contains("surface voxels: was built on another map"));
  g = h.graph();
  g.voxel_centers_m[7].x() += 1.0f;
  CHECK_THROWS_WITH(checkGraphMatchesMap(g, h.grid(), surface, bounds, "graph"), Catch::Contains("surface voxel 7"));
  g = h.graph();
  g.views[3].position_m.x() += 1000;
  CHECK_THROWS_WITH(checkGraphMatchesMap(g, h.grid(), surface, bounds, "graph"),
                    Catch::Contains("view 3: lies outside this job's planning volume"));
}

TEST_CASE("a map without a scene plans as the scene's job when map, site and seeds are the same", "[planning]") {
  // The planner's live and file maps: a site job (no mesh), an empty scan, a given map. Given
  // the map the scene's own scan built, the site of the scene and the scan's views as seeds, the
  // graph and the plan are the scene's, bit for bit.
  PrepareOptions o = test::smallHouseOptions(400);
  o.graph.normals = "map";  // what a map without a mesh gives
  Preparation scene(o);
  const std::string dir = (std::filesystem::temp_directory_path() / "plan3d_test_site_job").string();
  std::filesystem::create_directories(dir);
  scene.map().save(dir + "/map.ot");
  const Job& job = scene.job();
  test::writeSiteFile(job, dir + "/site.json");
  PrepareOptions s = o;
  s.site.site_file = dir + "/site.json";
  s.map_file = dir + "/map.ot";
  s.graph.seeds = scene.scan().views;
  Preparation site(s);
  site.useJob(loadSiteJob(s.site, "map map.ot"));
  site.useScan(InitialScan{"map map.ot", {}, {}, {}});
  PlanJobOptions po;
  po.budget = {Budget::Kind::kDistance, 120.0};
  po.optimiser.local_search_moves = 20;
  const PlanJobResult a = planJob(scene, po), b = planJob(site, po);
  CHECK(site.job().scene.mesh.empty());
  CHECK(site.graph().nodeCount() == scene.graph().nodeCount());
  CHECK(site.graph().edges.size() == scene.graph().edges.size());
  REQUIRE(a.plan.viewpoints.size() == b.plan.viewpoints.size());
  for (size_t i = 0; i < a.plan.viewpoints.size(); ++i) CHECK(a.plan.viewpoints[i].node == b.plan.viewpoints[i].node);
  CHECK(a.plan.objective == b.plan.objective);
  CHECK(b.check_errors.empty());
}

TEST_CASE("a re-plan with the flown views counts what they saw as gained", "[planning]") {
  const test::House& h = test::house();
  PlanJobOptions first;
  first.budget = {Budget::Kind::kDistance, 120.0};
  first.optimiser.local_search_moves = 20;
  const PlanJobResult r1 = planJob(h.prep, first);
  PlanJobOptions again = first;
  for (const PlanViewpoint& v : r1.plan.viewpoints) again.flown.push_back(v.pose);
  again.home_m = r1.plan.viewpoints.back().pose.position_m;
  const PlanJobResult r2 = planJob(h.prep, again);
  CHECK(r2.check_errors.empty());
  // The second plan is worth what it adds on top of the first: less than the same plan alone
  // would be worth, and it goes elsewhere (most of its captures are new views).
  PlanJobOptions alone = again;
  alone.flown.clear();
  const PlanJobResult r3 = planJob(h.prep, alone);
  CHECK(r2.plan.objective < r3.plan.objective);
  std::set<uint32_t> first_nodes;
  for (const PlanViewpoint& v : r1.plan.viewpoints) first_nodes.insert(v.node);
  size_t captures = 0, again_flown = 0;
  for (const PlanViewpoint& v : r2.plan.viewpoints) {
    captures += v.type == PlanViewpoint::Type::kCapture;
    again_flown += v.type == PlanViewpoint::Type::kCapture && first_nodes.count(v.node);
  }
  INFO(again_flown << " of " << captures << " captures again at a first-plan view");
  CHECK(2 * again_flown < captures);
}

TEST_CASE("an improved method given its published path plans what it plans from scratch", "[planning]") {
  const test::House& h = test::house();
  PlanJobOptions o;
  o.budget = {Budget::Kind::kDistance, 150.0};
  o.optimiser.local_search_moves = 50;
  auto nodes = [](const Plan& p) {
    std::vector<uint32_t> n;
    for (const PlanViewpoint& v : p.viewpoints) n.push_back(v.node);
    return n;
  };
  for (const auto& [published_method, improved_method] :
       std::vector<std::pair<std::string, std::string>>{{"cost-benefit", "cost-benefit+improved"},
                                                        {"recursive", "portfolio"}}) {
    INFO(improved_method);
    o.method = published_method;
    const PlanJobResult published = planJob(h.prep, o);
    REQUIRE(published.published.method == published_method);
    CHECK(published.published.views.size() >= 2);
    o.method = improved_method;
    const PlanJobResult from_scratch = planJob(h.prep, o);
    const PlanJobResult handed = planJob(h.prep, o, {}, &published.published);
    CHECK(from_scratch.published.views == published.published.views);
    CHECK(nodes(handed.plan) == nodes(from_scratch.plan));
    CHECK(handed.plan.objective == from_scratch.plan.objective);
    CHECK(handed.plan.seed == from_scratch.plan.seed);
    CHECK(handed.check_errors.empty());
    // The improvement added something, so the test does not compare a path with itself.
    CHECK(handed.plan.objective > published.published.objective);
  }
  // Another method's path is refused: the improvement would be credited to the wrong method.
  o.method = "greedy";
  const PlanJobResult greedy = planJob(h.prep, o);
  o.method = "cost-benefit+improved";
  CHECK_THROWS_AS(planJob(h.prep, o, {}, &greedy.published), std::logic_error);
  // The handed path is what gets improved (not planned again): greedy's path under
  // cost-benefit's name, improved, is greedy+improved's plan.
  ViewpointPath relabelled = greedy.published;
  relabelled.method = "cost-benefit";
  const PlanJobResult improved_greedy = planJob(h.prep, o, {}, &relabelled);
  o.method = "greedy+improved";
  const PlanJobResult greedy_improved = planJob(h.prep, o);
  CHECK(nodes(improved_greedy.plan) == nodes(greedy_improved.plan));
  o.method = "cost-benefit+improved";
  CHECK(nodes(planJob(h.prep, o).plan) != nodes(greedy_improved.plan));
  // The handed path's planning time is part of the improved method's.
  relabelled.seconds = 1e6;
  o.method = "cost-benefit+improved";
  CHECK(planJob(h.prep, o, {}, &relabelled).plan.planning_s >= 1e6);
  // With a home position (a node added to the graph), the published path is handed over too.
  o.home_m = h.graph().views[3].position_m + Vec3(0.05, 0.05, 0.0);
  o.method = "cost-benefit";
  const PlanJobResult from_home = planJob(h.prep, o);
  o.method = "cost-benefit+improved";
  const PlanJobResult home_handed = planJob(h.prep, o, {}, &from_home.published);
  CHECK(nodes(home_handed.plan) == nodes(planJob(h.prep, o).plan));
  CHECK(home_handed.check_errors.empty());
  // A path of another problem (from the best view, not the home) is refused.
  CHECK_THROWS_AS(planJob(h.prep, o, {}, &relabelled), std::logic_error);
}
