#include <catch2/catch.hpp>
#include <algorithm>
#include <random>

#include "house_fixture.hpp"
#include "planning/objective.hpp"

using namespace plan3d;


TEST_CASE("objective: each voxel saturates at 1 (Eq. 4), summed over voxels (Eq. 2)", "[planning]") {
  const ViewpointGraph& g = test::house().graph();
  const Objective obj(g, ObjectiveParams{"paper"});
  // One view alone: the sum of its vi, each voxel capped at 1.
  const uint32_t v = 5;
  double expected = 0;
  g.observations[v].forEachVoxel([&](uint32_t, float vi) { expected += std::min(1.0f, vi); });
  CHECK(obj.evaluate({v}) == Approx(expected).epsilon(1e-6));  // float sums vs exact integer units
  // The same view twice counts once; a view's gain is the difference of I.
  CHECK(obj.evaluate({v, v}) == obj.evaluate({v}));
  Coverage c = obj.emptyCoverage();
  obj.add(7, c);
  CHECK(obj.gain(v, c) == Approx(obj.evaluate({7, v}) - obj.evaluate({7})).epsilon(1e-9));
  // Saturation: many views of the same voxels never give more than one per voxel.
  std::vector<uint32_t> all(g.nodeCount());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  CHECK(obj.evaluate(all) <= g.voxel_centers_m.size() + 1e-6);
  CHECK(obj.maximum() == Approx(g.voxel_centers_m.size()));
}

TEST_CASE("objective is monotone and submodular on random sets", "[planning]") {
  const std::string cap = GENERATE(as<std::string>{}, "paper", "best-views");
  INFO(cap);
  const ViewpointGraph& g = test::house().graph();
  const Objective obj(g, ObjectiveParams{cap});
  std::mt19937 rng(11);
  std::uniform_int_distribution<uint32_t> pick(0, static_cast<uint32_t>(g.nodeCount() - 1));
  for (int trial = 0; trial < 50; ++trial) {
    Coverage small = obj.emptyCoverage(), large = obj.emptyCoverage();
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = pick(rng);
      obj.add(v, small);
      obj.add(v, large);
    }
    for (int k = 0; k < 10; ++k) obj.add(pick(rng), large);
    const uint32_t e = pick(rng);
    CHECK(obj.gainUnits(e, small) >= obj.gainUnits(e, large));  // diminishing returns, exactly
    CHECK(obj.value(large) >= obj.value(small));                 // monotone
  }
}

TEST_CASE("the uncertainty objective caps voxels by how often the scan saw them", "[planning]") {
  const ViewpointGraph& g = test::house().graph();
  ObjectiveParams p;
  p.model = "uncertainty";
  const Objective weighted(g, p), paper(g, ObjectiveParams{"paper"});
  CHECK(weighted.maximum() < paper.maximum());
  for (uint32_t id = 0; id < g.voxel_centers_m.size(); id += 97) {
    const double expected = 1.0 / (1.0 + g.voxel_observations[id] / p.uncertainty_scale);
    CHECK(weighted.unitsToInformation(weighted.capUnits(id)) == Approx(expected).margin(1.0 / 765));
  }
  p.model = "fancy";
  CHECK_THROWS_WITH(p.check(), Catch::Contains("objective = fancy"));
}

TEST_CASE("best views: a voxel is worth the mean of its xi best factors, however many views see it", "[planning]") {
  const ViewpointGraph& g = test::house().graph();
  const Objective best(g), paper(g, ObjectiveParams{"paper"});  // best views is the default
  REQUIRE(best.bestViews() == 3);
  REQUIRE(paper.bestViews() == 0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<uint32_t> pick(0, static_cast<uint32_t>(g.nodeCount() - 1));
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<uint32_t> views;
    for (int k = 0; k < 2 + 4 * trial; ++k) views.push_back(pick(rng));
    std::sort(views.begin(), views.end());
    views.erase(std::unique(views.begin(), views.end()), views.end());
    // Brute force: every voxel's factors, the three best summed (q / 255 / 3 each).
    std::vector<std::vector<uint32_t>> factors(g.voxel_centers_m.size());
    for (uint32_t v : views) g.observations[v].forEachVoxelQ([&](uint32_t id, uint32_t q) { factors[id].push_back(q); });
    uint64_t units = 0, paper_units = 0;
    size_t crowded = 0;  // voxels seen by more than three of the views
    for (auto& f : factors) {
      std::sort(f.rbegin(), f.rend());
      uint64_t sum = 0;
      for (size_t k = 0; k < f.size(); ++k) {
        if (k < 3) units += f[k];
        sum += f[k];
      }
      paper_units += std::min<uint64_t>(sum, 765);
      crowded += f.size() > 3;
    }
    INFO("views " << views.size());
    CHECK(best.evaluate(views) == Approx(static_cast<double>(units) / 765).epsilon(1e-12));
    CHECK(paper.evaluate(views) == Approx(static_cast<double>(paper_units) / 765).epsilon(1e-12));
    // The two agree while no voxel has more than three views; past that best views is lower.
    if (crowded == 0) CHECK(best.evaluate(views) == paper.evaluate(views));
    else CHECK(best.evaluate(views) < paper.evaluate(views));
    // Gains in any order sum to the value (insertion into the packed best three is exact).
    Coverage c = best.emptyCoverage();
    uint64_t gained = 0;
    for (auto it = views.rbegin(); it != views.rend(); ++it) {
      gained += best.gainUnits(*it, c);
      best.add(*it, c);
    }
    CHECK(gained == units);
    CHECK(best.value(c) == best.evaluate(views));
  }
}

TEST_CASE("best views needs a whole number of views per voxel: any other discount is named", "[planning]") {
  ViewpointGraph g;
  g.voxel_centers_m = {Eigen::Vector3f(0, 0, 0)};
  g.observations.emplace_back(std::vector<std::pair<uint32_t, float>>{{0, 0.5f}}, std::vector<uint32_t>{}, 2.5);
  CHECK_THROWS_WITH(Objective(g), Catch::Contains("discount = 2.5"));
  CHECK_NOTHROW(Objective(g, ObjectiveParams{"paper"}));
}

TEST_CASE("views already flown count as gained: a plan is worth only what it adds to them", "[planning]") {
  const std::string cap = GENERATE(as<std::string>{}, "paper", "best-views");
  INFO(cap);
  const ViewpointGraph& g = test::house().graph();
  const Objective plain(g, ObjectiveParams{cap});
  Objective after(g, ObjectiveParams{cap});
  const std::vector<uint32_t> flown = {3, 17, 42};
  std::vector<ViewObservations> flown_obs;
  Coverage flown_coverage = plain.emptyCoverage();
  for (uint32_t v : flown) {
    flown_obs.push_back(g.observations[v]);
    plain.add(v, flown_coverage);
  }
  after.setGained(flown_obs);
  // Every gain is the gain on top of the flown views (a view at a flown pose is one more image
  // of what it sees: it gains where the voxels are not saturated yet), and values count only that.
  CHECK(after.evaluate({}) == 0.0);
  for (uint32_t v : {3u, 5u, 99u, 250u}) {
    CHECK(after.gain(v, after.emptyCoverage()) == plain.gain(v, flown_coverage));
    Coverage c = flown_coverage;
    plain.add(v, c);
    CHECK(after.evaluate({v}) == Approx(plain.value(c) - plain.value(flown_coverage)).epsilon(1e-9));
  }
  CHECK(after.maximum() == Approx(plain.maximum() - plain.value(flown_coverage)).epsilon(1e-9));
  CHECK(after.maximum() < plain.maximum());
  after.setGained({});  // nothing flown: the plain objective again
  CHECK(after.evaluate({5, 99}) == plain.evaluate({5, 99}));
}

TEST_CASE("taking views out of a coverage equals adding the others, for every model and gained views", "[planning]") {
  const ViewpointGraph& g = test::house().graph();
  std::mt19937 rng(11);
  for (const char* model : {"paper", "uncertainty", "best-views"}) {
    for (bool gained : {false, true}) {
      INFO(model << (gained ? ", with views flown before" : ""));
      Objective obj(g, ObjectiveParams{model});
      if (gained) obj.setGained({g.observations[1], g.observations[2]});
      std::uniform_int_distribution<uint32_t> pick(0, static_cast<uint32_t>(g.nodeCount() - 1));
      std::vector<uint32_t> set;
      while (set.size() < 40) {
        const uint32_t v = pick(rng);
        if (std::find(set.begin(), set.end(), v) == set.end()) set.push_back(v);
      }
      const CoverageIndex index = obj.indexViews(set);
      Coverage all = obj.emptyCoverage();
      for (uint32_t v : set) obj.add(v, all);
      for (size_t first : {size_t{0}, size_t{17}, size_t{32}}) {
        for (size_t n : {size_t{1}, size_t{3}, size_t{8}}) {
          Coverage taken_out = all;
          obj.removeViews(index, set.data() + first, n, taken_out);
          Coverage rest = obj.emptyCoverage();
          for (size_t i = 0; i < set.size(); ++i)
            if (i < first || i >= first + n) obj.add(set[i], rest);
          CHECK(taken_out == rest);
        }
      }
    }
  }
}
