#include "pipeline/graph_build.hpp"

#include "core/error.hpp"
#include "core/timer.hpp"
#include "planning/patterns.hpp"
#include "scene/depth_mesh.hpp"

namespace plan3d {

void GraphOptions::check() const {
  candidates.check();
  scoring.check();
  graph.check();
  if (normals.empty()) throw InputError("normals", "\"\"", "must be initial-scan, scene, map or a mesh file");
}

FreeSpace::FreeSpace(const OccupancyMap& map, const Job& job, const DroneModel& drone, double check_step_m)
    : grid(VoxelGrid::fromMap(map, planningBounds(job))) {
  validator = std::make_unique<PositionValidator>(grid, job.space, drone);
  checker = std::make_unique<MotionChecker>(*validator, check_step_m);
}

bool isNormalsKeyword(const std::string& normals) {
  return normals == "initial-scan" || normals == "scene" || normals == "map";
}

NormalsMesh makeNormalsMesh(const GraphOptions& options, const Scene& scene,
                            const std::function<const InitialScan&()>& scan) {
  NormalsMesh n;
  if (options.normals == "initial-scan") {
    n.mesh = std::make_unique<MeshRaycaster>(meshFromDepth(scan().images));
    n.source = "mesh from the initial scan's depth maps (" + toText(n.mesh->mesh().triangleCount()) + " triangles)";
  } else if (options.normals == "scene") {
    if (scene.mesh.triangles.empty())
      throw InputError("normals", "scene", "this job has no scene mesh (a real site): use initial-scan, map or a mesh");
    n.mesh = std::make_unique<MeshRaycaster>(scene.mesh);
    n.source = "ground-truth scene mesh";
  } else if (options.normals == "map") {
    n.source = "occupancy map (no mesh)";
  } else {
    n.mesh = std::make_unique<MeshRaycaster>(loadMesh(options.normals, options.normals_mesh_options));
    n.source = "mesh " + options.normals;
  }
  return n;
}

ScoringContext::ScoringContext(const ObservableSurface& s, NormalsMesh n, const InfoParams& p)
    : surface(s), mesh(std::move(n.mesh)), params(p), normals(std::move(n.source)) {
  params.check();
  scorer = std::make_unique<RaycastScorer>(surface, params, mesh.get());
}

ViewpointGraph buildCandidateGraph(const Job& job, const std::vector<ViewPose>& seeds, const OccupancyMap& map,
                                   const FreeSpace& space, const ScoringContext& scoring, const GraphOptions& options,
                                   GraphBuildStats* out,
                                   const std::function<void(const std::string&, size_t, size_t)>& progress,
                                   const StopToken& stop) {
  options.check();
  GraphBuildStats stats;
  const ObservableSurface& surface = scoring.surface;
  stats.surface_voxels = surface.size();
  stats.surface_rects = surface.rectCount();
  stats.surface_faces = surface.faceCount();
  stats.normals = scoring.normals;

  Stopwatch w;
  if (progress) progress("candidates", 0, 0);
  const CandidateSet candidates = generateCandidates(*space.validator, job.roi, options.seeds.empty() ? seeds : options.seeds,
                                                     options.candidates, stop);
  stats.candidates_s = w.seconds();
  stats.seeds_used = candidates.seeds_used;
  stats.seeds_dropped = candidates.seeds_dropped;
  stats.from_growth = candidates.from_growth;
  stats.from_random = candidates.from_random;

  // The meander's views, where the option asks for them: the bench's small meander, flyable.
  std::vector<ViewPose> views = candidates.views;
  size_t meander_views = 0;
  if (options.meander_candidates) {
    const double reach_m = options.scoring.max_range_m;
    const Box3 roi = job.roi.bounds();
    const PatternOptions small =
        benchPatternSizes(PatternKind::kMeander, "meander", roi, job.scene.ground_z_m, reach_m).front().second;
    const std::vector<ViewPose> meander =
        flyablePatternPoses(PatternKind::kMeander, roi, job.scene.ground_z_m, small, *space.validator, reach_m);
    views.insert(views.end(), meander.begin(), meander.end());
    meander_views = meander.size();
  }

  std::vector<ViewObservations> observations =
      scoring.remote ? scoring.remote(views, &stats.scoring)
                     : scoring.scorer->scoreAll(
                           views, &stats.scoring,
                           [&](size_t d, size_t t) {
                             if (progress) progress("scoring", d, t);
                           },
                           stop);
  stop.check("scoring");

  w.reset();
  if (progress) progress("motions", 0, 0);
  ViewpointGraph graph = buildGraph(views, std::move(observations), *space.checker, options.graph, &stats.motions, stop);
  if (meander_views > 0) {
    // Flown view to view too, as the pattern is (their K nearest are mostly dense candidates).
    std::vector<uint32_t> nodes(meander_views);
    for (size_t i = 0; i < meander_views; ++i) nodes[i] = static_cast<uint32_t>(candidates.views.size() + i);
    stats.motions.straight += joinNearestStraight(graph, nodes, kPatternNeighbours, *space.checker, options.graph.alpha);
  }
  stats.from_meander = meander_views;
  stats.motions_s = w.seconds();
  if (progress) progress("motions", graph.edges.size(), graph.edges.size());

  graph.voxel_size_m = space.grid.resolution();
  graph.voxel_centers_m.resize(surface.size());
  graph.voxel_observations.resize(surface.size());
  const Eigen::Vector3i min_key = space.grid.minKey();
  for (uint32_t id = 0; id < surface.size(); ++id) {
    graph.voxel_centers_m[id] = surface.centerOf(id).cast<float>();
    const Eigen::Vector3i c = space.grid.coordsOf(surface.gridIndexOf(id)) + min_key;
    graph.voxel_observations[id] = map.observations(octomap::OcTreeKey(c.x(), c.y(), c.z()));
  }
  const VoxelCounts roi_counts = map.counts(job.roi);
  graph.roi_nonfree_voxels = roi_counts.occupied + roi_counts.unknown;
  stats.memory_bytes = graph.memoryBytes() + space.grid.memoryBytes() + surface.memoryBytes();
  if (out) *out = stats;
  return graph;
}

}  // namespace plan3d
