#include <catch2/catch.hpp>
#include <random>

#include "planning/fixture.hpp"
#include "planning/objective.hpp"

using namespace plan3d;

TEST_CASE("objective: each voxel saturates at 1 (Eq. 4), summed over voxels (Eq. 2)", "[planning]") {
  const ViewpointGraph& g = test::house().graph;
  const Objective obj(g);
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
  const ViewpointGraph& g = test::house().graph;
  const Objective obj(g);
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
  const ViewpointGraph& g = test::house().graph;
  ObjectiveParams p;
  p.cap = "uncertainty";
  const Objective weighted(g, p), paper(g);
  CHECK(weighted.maximum() < paper.maximum());
  for (uint32_t id = 0; id < g.voxel_centers_m.size(); id += 97) {
    const double expected = 1.0 / (1.0 + g.voxel_observations[id] / p.uncertainty_scale);
    CHECK(weighted.unitsToInformation(weighted.capUnits(id)) == Approx(expected).margin(1.0 / 765));
  }
  p.cap = "fancy";
  CHECK_THROWS_WITH(p.check(), Catch::Contains("objective = fancy"));
}
