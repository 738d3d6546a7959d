#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "scoring/information.hpp"
#include "scoring/observations.hpp"

using namespace plan3d;

TEST_CASE("Eq. 7 factors: full within the thresholds, exponential decay beyond", "[scoring]") {
  const InfoParams p;
  CHECK(p.incidenceFactor(0) == 1.0);
  CHECK(p.incidenceFactor(25) == 1.0);
  CHECK(p.incidenceFactor(50) == Approx(std::exp(-1.0)));  // beta_i_F = 1/25 per degree
  CHECK(p.incidenceFactor(75) == Approx(std::exp(-2.0)));
  // px = 345 * 0.2 / d: 6 px at d = 11.5 m.
  CHECK(p.resolutionFactor(5.0, 0.2) == 1.0);   // close views get everything (max(beta_r_T - px, 0))
  CHECK(p.resolutionFactor(11.5, 0.2) == Approx(1.0));
  CHECK(p.resolutionFactor(23.0, 0.2) == Approx(std::exp(-1.0)));  // 3 px: (6 - 3) / 3
  CHECK(p.resolutionFactor(1e9, 0.2) == Approx(std::exp(-2.0)));   // the floor: (6 - 0) / 3
  CHECK(p.discount == 3.0);
  CHECK(p.crease_factor == 0.2);
  CHECK(p.crease_distance_m == 0.5);
  CHECK(p.unknown_rule == InfoParams::UnknownRule::kCrease);  // issue 18 part 5
  CHECK(p.unknown_factor == 1.0);
}

TEST_CASE("bad information parameters are clear errors", "[scoring]") {
  InfoParams p;
  p.discount = 0;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("scoring.discount"));
  p = InfoParams();
  p.coarse_factor = 3;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("scoring.coarse_factor"));
  p = InfoParams();
  p.max_range_m = -1;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("scoring.max_range"));
}

TEST_CASE("view observations encode compactly and decode exactly", "[scoring]") {
  std::vector<std::pair<uint32_t, float>> voxels = {{0, 1.0f}, {1, 0.5f}, {300, 0.2f}, {70000, 0.01f}, {70001, 1e-6f}};
  const std::vector<uint32_t> coarse = {3, 4, 900, 123456};
  const ViewObservations o(voxels, coarse, 3.0);
  CHECK(o.voxelCount() == 5);
  CHECK(o.coarseCount() == 4);
  std::vector<std::pair<uint32_t, float>> back;
  o.forEachVoxel([&](uint32_t id, float vi) { back.emplace_back(id, vi); });
  REQUIRE(back.size() == voxels.size());
  for (size_t i = 0; i < back.size(); ++i) {
    CHECK(back[i].first == voxels[i].first);
    // One byte of quantisation: within half a step of 1/255, and never zero.
    CHECK(back[i].second * 3.0f == Approx(std::max(voxels[i].second, 1.0f / 255)).margin(0.51 / 255));
  }
  CHECK(o.coarseCells() == coarse);
  CHECK(o.encodedVoxels().size() <= 5 * 4);
  const ViewObservations p(std::vector<std::pair<uint32_t, float>>{{1, 1.f}}, std::vector<uint32_t>{4, 5, 900}, 3.0);
  CHECK(o.sharedCoarse(p) == 2);
  CHECK(p.sharedCoarse(o) == 2);
  CHECK(ViewObservations::fromEncoded(o.encodedVoxels(), o.encodedCoarse(), 3.0f) == o);
  std::vector<uint8_t> broken = o.encodedVoxels();
  broken.pop_back();
  CHECK_THROWS(ViewObservations::fromEncoded(broken, o.encodedCoarse(), 3.0f));
}
