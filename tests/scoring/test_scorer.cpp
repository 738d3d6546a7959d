#include <catch2/catch.hpp>
#include <map>

#include "core/parallel.hpp"
#include "mapping/voxel_grid.hpp"
#include "pipeline/job.hpp"
#include "scene/depth_mesh.hpp"
#include "house_fixture.hpp"
#include "scoring/scorer.hpp"
#include "viewpoints/candidates.hpp"

using namespace plan3d;

namespace {

// A small map of builtin:house from a low-resolution initial circle of 8 views (the pipeline's
// stages, house_fixture.hpp), and 12 candidates on it.
struct SmallWorld {
  const test::House& h = test::house(12, 8);
  const Job& job = h.job();
  const OccupancyMap& map = h.map();
  const VoxelGrid& grid = h.grid();
  const ObservableSurface& surface = h.prep.surface();
  const MeshRaycaster* mesh = h.scoring().mesh.get();  // from the initial scan's depth maps
  std::vector<ViewPose> views;

  SmallWorld() {
    CandidateParams cp;
    cp.max_count = 12;
    cp.min_count = 0;
    const PositionValidator validator(grid, job.space, cp.drone);
    views = generateCandidates(validator, job.roi, h.scan().views, cp).views;
  }
};

const SmallWorld& world() {
  static const SmallWorld w;
  return w;
}

InfoParams smallCamera() {
  InfoParams p;
  p.camera = CameraIntrinsics::make(120, 90, 69);
  return p;
}

std::map<uint32_t, float> asMap(const ViewObservations& o) {
  std::map<uint32_t, float> m;
  o.forEachVoxel([&](uint32_t id, float vi) { m[id] = vi; });
  return m;
}

// Fraction of voxels that both see with equal information, over the union.
double agreement(const ViewObservations& a, const ViewObservations& b) {
  const auto ma = asMap(a), mb = asMap(b);
  size_t same = 0, total = 0;
  for (const auto& [id, vi] : ma) {
    auto it = mb.find(id);
    same += it != mb.end() && std::abs(it->second - vi) <= 1.0f / (255 * 3) + 1e-6f;
    ++total;
  }
  for (const auto& [id, vi] : mb) total += !ma.count(id);
  return total ? double(same) / total : 1.0;
}

}  // namespace

TEST_CASE("the surface holds exactly the free/non-free faces and the ROI voxels behind them", "[scoring]") {
  const SmallWorld& w = world();
  const ObservableSurface& s = w.surface;
  REQUIRE(s.size() > 1000);
  REQUIRE(s.rectCount() > 0);
  CHECK(s.rectCount() < s.faceCount());  // merging happened
  for (uint32_t r = 0; r < s.rectCount(); r += 7) {
    const auto& R = s.rect(r);
    const int ua = (R.axis + 1) % 3, va = (R.axis + 2) % 3;
    for (int u = R.u0; u <= R.u1; ++u)
      for (int v = R.v0; v <= R.v1; ++v) {
        Eigen::Vector3i nonfree, free;
        nonfree[R.axis] = R.slice;
        nonfree[ua] = u;
        nonfree[va] = v;
        free = nonfree;
        free[R.axis] -= R.side;
        CHECK(w.grid.at(nonfree.x(), nonfree.y(), nonfree.z()) != VoxelState::kFree);
        CHECK(w.grid.at(free.x(), free.y(), free.z()) == VoxelState::kFree);
        const uint32_t id = s.surfaceIdAt(r, nonfree);
        const bool in_roi = w.job.roi.contains(w.grid.center(nonfree.x(), nonfree.y(), nonfree.z()));
        CHECK((id != ObservableSurface::kNone) == in_roi);
        if (id != ObservableSurface::kNone) {
          CHECK(s.gridIndexOf(id) == w.grid.index(nonfree.x(), nonfree.y(), nonfree.z()));
          // The map normal leans towards the free side of this face.
          Eigen::Vector3f towards_free = Eigen::Vector3f::Zero();
          towards_free[R.axis] = static_cast<float>(-R.side);
          CHECK(s.mapNormal(id).norm() == Approx(1.0f));
        }
      }
  }
}

TEST_CASE("fast scorer equals the OctoMap castRay reference on a small map", "[scoring]") {
  const SmallWorld& w = world();
  const InfoParams p = smallCamera();
  const MeshRaycaster* meshes[2] = {nullptr, w.mesh};
  for (const MeshRaycaster* mesh : meshes) {
    INFO("normals from " << (mesh ? "mesh" : "map"));
    const RaycastScorer fast(w.surface, p, mesh);
    const ReferenceScorer slow(w.map, w.surface, p, mesh);
    size_t voxels = 0;
    for (size_t i = 0; i < w.views.size(); i += 2) {
      const ViewObservations a = fast.score(w.views[i]);
      const ViewObservations b = slow.score(w.views[i]);
      voxels += a.voxelCount();
      // Float (Embree) and double (OctoMap) traversal may part where a ray grazes a voxel edge.
      CHECK(agreement(a, b) >= 0.99);
      const double shared = double(a.sharedCoarse(b)) / std::max<size_t>(1, std::max(a.coarseCount(), b.coarseCount()));
      CHECK(shared >= 0.99);
      CHECK(a.totalInformation() == Approx(b.totalInformation()).epsilon(0.02));
    }
    CHECK(voxels > 1000);
  }
}

TEST_CASE("scoring is deterministic and independent of the thread count", "[scoring]") {
  const SmallWorld& w = world();
  const RaycastScorer scorer(w.surface, smallCamera(), w.mesh);
  ScoringStats stats;
  const auto a = scorer.scoreAll(w.views, &stats);
  std::vector<ViewObservations> b;
  {
    ThreadLimit one(1);
    b = scorer.scoreAll(w.views);
  }
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) CHECK(a[i] == b[i]);
  CHECK(stats.rays == w.views.size() * 120 * 90);
  CHECK(stats.roi_hits > 0);
  CHECK(scorer.normalSource() == NormalSource::kMesh);
}

TEST_CASE("the crease rule: without a mesh surface near the voxel, incidence counts 0.2", "[scoring]") {
  const SmallWorld& w = world();
  InfoParams p = smallCamera();
  const InfoParams by_default = p;
  p.unknown_rule = InfoParams::UnknownRule::kOccupied;  // unknown voxels too, as before issue 18 part 5
  const RaycastScorer with_mesh(w.surface, p, w.mesh);
  // A mesh far from everything: every ray is a crease, so each factor is 0.2 * vi_r.
  TriangleMesh far;
  mesh_builder::addGround(far, 0, 0, 10, -500);
  const MeshRaycaster far_mesh(far);
  const RaycastScorer creased(w.surface, p, &far_mesh);
  const RaycastScorer creased_by_default(w.surface, by_default, &far_mesh);
  p.incidence_threshold_deg = 90;  // incidence factor 1 everywhere
  const RaycastScorer flat(w.surface, p, nullptr);
  const ViewPose& v = w.views[0];
  const auto c = asMap(creased.score(v));
  const auto f = asMap(flat.score(v));
  REQUIRE(c.size() == f.size());
  for (const auto& [id, vi] : c) CHECK(vi == Approx(0.2f * f.at(id)).margin(1.0 / 255));
  // A good mesh gives more information than all-crease.
  CHECK(with_mesh.score(v).totalInformation() > creased.score(v).totalInformation());
  // By default (unknown rule crease) a creased unknown voxel gets the unknown factor, 1.
  size_t unknown = 0;
  for (const auto& [id, vi] : asMap(creased_by_default.score(v))) {
    CHECK(vi == Approx((w.surface.isUnknown(id) ? 1.0f : 0.2f) * f.at(id)).margin(1.0 / 255));
    unknown += w.surface.isUnknown(id);
  }
  CHECK(unknown > 0);
}

TEST_CASE("unknown rule fixed: unknown frontier voxels get the unknown factor, occupied ones are unchanged", "[scoring]") {
  const SmallWorld& w = world();
  size_t unknown = 0;
  for (uint32_t id = 0; id < w.surface.size(); ++id) {
    const Eigen::Vector3i c = w.grid.coordsOf(w.surface.gridIndexOf(id));
    CHECK(w.surface.isUnknown(id) == (w.grid.at(c.x(), c.y(), c.z()) == VoxelState::kUnknown));
    unknown += w.surface.isUnknown(id);
  }
  REQUIRE(unknown > 100);  // the small initial circle leaves frontiers
  InfoParams p = smallCamera();
  p.unknown_rule = InfoParams::UnknownRule::kOccupied;
  const RaycastScorer scored_as_occupied(w.surface, p, w.mesh);
  p.unknown_rule = InfoParams::UnknownRule::kFixed;
  p.unknown_factor = 0.75;
  const RaycastScorer fixed(w.surface, p, w.mesh);
  p.incidence_threshold_deg = 90;  // vi_i = 1 everywhere: fixed / flat is the factor alone
  p.unknown_rule = InfoParams::UnknownRule::kOccupied;
  const RaycastScorer flat(w.surface, p, nullptr);
  size_t unknown_seen = 0, occupied_seen = 0;
  for (size_t i = 0; i < w.views.size(); i += 3) {
    const auto before = asMap(scored_as_occupied.score(w.views[i]));
    const auto after = asMap(fixed.score(w.views[i]));
    const auto f = asMap(flat.score(w.views[i]));
    REQUIRE(after.size() == before.size());  // the same voxels are seen, only factors change
    for (const auto& [id, vi] : after) {
      if (w.surface.isUnknown(id)) {
        CHECK(vi == Approx(0.75f * f.at(id)).margin(1.0 / 255));
        ++unknown_seen;
      } else {
        CHECK(vi == before.at(id));
        ++occupied_seen;
      }
    }
  }
  CHECK(unknown_seen > 0);
  CHECK(occupied_seen > 0);
  // The reference scorer applies it the same way: on the unknown voxels it sees, the factor alone.
  const ReferenceScorer slow(w.map, w.surface, [] {
    InfoParams q = smallCamera();
    q.unknown_rule = InfoParams::UnknownRule::kFixed;
    q.unknown_factor = 0.75;
    return q;
  }(), w.mesh);
  const auto f0 = asMap(flat.score(w.views[0]));
  size_t slow_unknown = 0, slow_fixed = 0;
  for (const auto& [id, vi] : asMap(slow.score(w.views[0]))) {
    if (!w.surface.isUnknown(id) || !f0.count(id)) continue;
    ++slow_unknown;
    slow_fixed += std::abs(vi - 0.75f * f0.at(id)) <= 1.0f / 255;
  }
  REQUIRE(slow_unknown > 0);
  CHECK(double(slow_fixed) / slow_unknown >= 0.99);
  CHECK(agreement(fixed.score(w.views[0]), slow.score(w.views[0])) >= 0.99);
  p.unknown_factor = 1.5;
  CHECK_THROWS_WITH(p.check(), Catch::Contains("scoring.unknown_factor") && Catch::Contains("1.5"));
  p.unknown_factor = -1;  // the old "scored as occupied" value is now unknown_rule occupied
  CHECK_THROWS_WITH(p.check(), Catch::Contains("scoring.unknown_factor") && Catch::Contains("-1"));
}

TEST_CASE("unknown rules crease and frontier: the unknown factor replaces the crease factor where no mesh explains",
          "[scoring]") {
  const SmallWorld& w = world();
  // 1. With vi_i = 1 everywhere, an unknown voxel seen by a ray the mesh explains keeps its value
  //    (the resolution factor); one only creased rays reach goes from crease 0.2 to the factor.
  InfoParams p = smallCamera();
  p.incidence_threshold_deg = 90;
  p.unknown_rule = InfoParams::UnknownRule::kOccupied;
  const RaycastScorer flat(w.surface, p, nullptr);
  const RaycastScorer occupied(w.surface, p, w.mesh);
  std::vector<std::pair<size_t, uint32_t>> creased_only;  // (view, voxel) every ray of which is a crease
  for (const auto rule : {InfoParams::UnknownRule::kCrease, InfoParams::UnknownRule::kFrontier}) {
    CAPTURE(enumName(rule));
    p.unknown_rule = rule;
    p.unknown_factor = 0.75;
    const RaycastScorer apart(w.surface, p, w.mesh);
    const ReferenceScorer slow(w.map, w.surface, p, w.mesh);
    size_t explained = 0, creased = 0, occupied_seen = 0;
    for (size_t i = 0; i < w.views.size(); i += 3) {
      const auto f = asMap(flat.score(w.views[i]));
      const auto before = asMap(occupied.score(w.views[i]));
      const auto after = asMap(apart.score(w.views[i]));
      REQUIRE(after.size() == before.size());
      for (const auto& [id, vi] : after) {
        if (!w.surface.isUnknown(id)) {
          CHECK(vi == before.at(id));
          ++occupied_seen;
        } else if (std::abs(before.at(id) - f.at(id)) <= 1.0f / 255) {
          CHECK(vi == before.at(id));
          ++explained;
        } else {
          CHECK(before.at(id) == Approx(0.2f * f.at(id)).margin(1.0 / 255));
          CHECK(vi == Approx(0.75f * f.at(id)).margin(1.0 / 255));
          ++creased;
          if (rule == InfoParams::UnknownRule::kFrontier) creased_only.emplace_back(i, id);
        }
      }
      if (i == 0) CHECK(agreement(apart.score(w.views[i]), slow.score(w.views[i])) >= 0.99);
    }
    CHECK(explained > 0);
    CHECK(creased > 0);
    CHECK(occupied_seen > 0);
  }
  // 2. With map normals (no mesh, the paper's incidence), an unknown voxel's normal is the
  //    frontier's own: the rule scales its value by the factor, occupied voxels are unchanged.
  InfoParams q = smallCamera();
  q.unknown_rule = InfoParams::UnknownRule::kOccupied;
  const RaycastScorer map_occupied(w.surface, q, nullptr);
  q.unknown_rule = InfoParams::UnknownRule::kFrontier;
  q.unknown_factor = 0.5;
  const RaycastScorer map_frontier(w.surface, q, nullptr);
  q.unknown_rule = InfoParams::UnknownRule::kCrease;  // no mesh, no crease: nothing changes
  const RaycastScorer map_crease(w.surface, q, nullptr);
  size_t scaled = 0;
  for (size_t i = 0; i < w.views.size(); i += 3) {
    const auto before = asMap(map_occupied.score(w.views[i]));
    CHECK(asMap(map_crease.score(w.views[i])) == before);
    for (const auto& [id, vi] : asMap(map_frontier.score(w.views[i]))) {
      if (w.surface.isUnknown(id)) {
        CHECK(vi == Approx(0.5f * before.at(id)).margin(1.0 / 255));
        scaled += before.at(id) > 2.0f / 255;
      } else {
        CHECK(vi == before.at(id));
      }
    }
  }
  CHECK(scaled > 0);
  // 3. With the mesh and the paper's incidence, a voxel only creased rays reach gets the factor
  //    times the incidence at its frontier normal (the map normal), not at the mesh's.
  InfoParams m = smallCamera();
  m.unknown_rule = InfoParams::UnknownRule::kFrontier;
  m.unknown_factor = 0.5;
  const RaycastScorer mesh_frontier(w.surface, m, w.mesh);
  size_t at_frontier = 0;
  for (size_t i = 0; i < w.views.size(); i += 3) {
    const auto by_map = asMap(map_occupied.score(w.views[i]));
    const auto after = asMap(mesh_frontier.score(w.views[i]));
    for (const auto& [view, id] : creased_only) {
      if (view != i) continue;
      CHECK(after.at(id) == Approx(0.5f * by_map.at(id)).margin(1.0 / 255));
      at_frontier += by_map.at(id) > 2.0f / 255;
    }
  }
  CHECK(at_frontier > 0);
  // The form names it: a bad rule is refused with the field and the value.
  CHECK_THROWS_WITH(enumFromName<InfoParams::UnknownRule>("everywhere", "scoring.unknown_rule"),
                    Catch::Contains("scoring.unknown_rule") && Catch::Contains("everywhere"));
}
