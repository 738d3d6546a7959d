#pragma once
/// Building the candidate graph of a job: grid -> surface -> candidates -> scoring -> motions.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mapping/voxel_grid.hpp"
#include "motion/graph.hpp"
#include "pipeline/job.hpp"
#include "scoring/scorer.hpp"
#include "viewpoints/candidates.hpp"

namespace plan3d {

struct GraphOptions {
  CandidateParams candidates;
  InfoParams scoring;
  GraphParams graph;
  /// Normals for the incidence factor: "initial-scan" (a coarse mesh from the initial scan's
  /// depth maps: what an MVS mesh of it would show), "scene" (the ground-truth mesh: an upper
  /// bound), "map" (from the occupancy map, no mesh) or a mesh file (e.g. COLMAP's Poisson mesh).
  std::string normals = "initial-scan";
  MeshLoadOptions normals_mesh_options;
  std::vector<ViewPose> seeds;  ///< user seeds; empty: the initial scan's views
  /// Also offer the small meander's views as candidates (planning/patterns: a lawnmower over the
  /// ROI at 15 m spacing, 45 deg obliques beyond the scoring range), joined view to view. Off by
  /// default (the paper's candidates are Alg. 2's alone): on city blocks Alg. 2, grown from the
  /// initial scan's known free space, lacks views over a block's middle, where this meander
  /// out-scores every graph method (docs/RESULTS.md, the protocol on Den Haag and Munich).
  bool meander_candidates = false;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"candidates", "", "candidates"}, candidates);
    v(Field{"scoring", "", "scoring"}, scoring);
    v(Field{"graph", "", "motions"}, graph);
    v(Field{"normals", "normals", "initial-scan | scene | map | MESH_FILE (incidence normals)"}, normals);
    v(Field{"seeds", "seeds", "seed viewpoints; default: the initial scan's views"}, seeds);
    v(Field{"meander_candidates", "meander-candidates",
            "also offer the small meander's views (lawnmower over the ROI, 45 deg obliques) as candidates"},
      meander_candidates);
  }
};

struct GraphBuildStats {
  double grid_s = 0, surface_s = 0, candidates_s = 0, motions_s = 0;
  size_t surface_voxels = 0, surface_rects = 0, surface_faces = 0;
  size_t seeds_used = 0, seeds_dropped = 0, from_growth = 0, from_random = 0;
  size_t from_meander = 0;  ///< GraphOptions::meander_candidates' views in the graph
  std::string normals;  ///< what the incidence factors came from, for the output
  ScoringStats scoring;
  GraphStats motions;
  size_t memory_bytes = 0;  ///< graph + grid + surface
};

/// The safe-space and motion checkers of a job's map, kept together (the planner and the plan
/// check use the same ones as the graph).
struct FreeSpace {
  VoxelGrid grid;
  std::unique_ptr<PositionValidator> validator;
  std::unique_ptr<MotionChecker> checker;
  FreeSpace(const OccupancyMap& map, const Job& job, const DroneModel& drone, double check_step_m);
};

/// The mesh whose normals give the incidence factors, and what it came from (for the output).
struct NormalsMesh {
  std::unique_ptr<MeshRaycaster> mesh;  ///< null: normals from the occupancy map
  std::string source;
};
/// Whether GraphOptions::normals names a source (initial-scan, scene, map) rather than a mesh
/// file: what a request from the network may give (a file would be opened on the service's machine).
bool isNormalsKeyword(const std::string& normals);
/// The normals of GraphOptions::normals; `scan` is asked for only with "initial-scan".
NormalsMesh makeNormalsMesh(const GraphOptions& options, const Scene& scene,
                            const std::function<const InitialScan&()>& scan);

/// What scores views: the map's observable surface, the normals mesh and the scorer with its
/// information parameters. The pipeline and a DDS scoring worker build the same one, so they
/// score alike. Kept after the graph is built, to score more views (patterns, requests).
struct ScoringContext {
  using ScoreFunction = std::function<std::vector<ViewObservations>(const std::vector<ViewPose>&, ScoringStats*)>;
  const ObservableSurface& surface;
  std::unique_ptr<MeshRaycaster> mesh;
  std::unique_ptr<RaycastScorer> scorer;
  InfoParams params;
  /// If set, scores the candidates instead of `scorer` (the DDS services share the work among
  /// scoring workers this way); it must give what scorer->scoreAll would.
  ScoreFunction remote;
  std::string normals;  ///< what the incidence factors come from, for the output
  ScoringContext(const ObservableSurface& surface, NormalsMesh normals, const InfoParams& params);
};

/// progress(stage, done, total): "candidates", "scoring" and "motions" stages. `seeds`: where growth
/// starts. Throws Stopped (naming the stage) when `stop` says so.
ViewpointGraph buildCandidateGraph(const Job& job, const std::vector<ViewPose>& seeds, const OccupancyMap& map,
                                   const FreeSpace& space, const ScoringContext& scoring, const GraphOptions& options,
                                   GraphBuildStats* stats,
                                   const std::function<void(const std::string&, size_t, size_t)>& progress = {},
                                   const StopToken& stop = {});

}  // namespace plan3d
