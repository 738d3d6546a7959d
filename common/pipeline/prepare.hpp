#pragma once
/// The stages of a job before planning: the job (scene and site), the initial scan, the
/// occupancy map, the free space, the observable surface, the scoring context and the candidate
/// graph. Each is built once, when first asked for, from what the caller already has (a saved
/// map or graph, or one given in memory), so nothing is built that the caller does not need:
/// with a saved map and graph, planning renders no initial scan.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/stop.hpp"
#include "pipeline/graph_build.hpp"
#include "pipeline/job.hpp"

namespace plan3d {

struct PrepareOptions {
  SiteOptions site;
  ScanOptions scan;
  /// Map voxel size (m); default: the paper's 0.2 m, doubled for very large volumes (autoResolution).
  std::optional<double> resolution_m;
  /// Depth beyond this only clears space up to it (m); default: reaches the whole ROI from the scan's views.
  std::optional<double> max_range_m;
  bool bounded_map = true;  ///< integrate only the planning volume
  GraphOptions graph;
  std::string map_file;    ///< load instead of integrating
  std::string graph_file;  ///< load instead of building (checked against the map)
  /// The scoring camera; default: the scan's (one scoring ray per pixel of the flight camera).
  /// Tests score with smaller cameras. Not a setting.
  std::optional<CameraSettings> scoring_camera;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"site", "", "scene and site"}, site);
    v(Field{"scan", "", "initial scan"}, scan);
    v(Field{"resolution_m", "resolution",
            "map voxel size (m); default 0.2 (the paper's), doubled for very large volumes"},
      resolution_m);
    v(Field{"max_range_m", "max-range", "depth beyond this only clears space up to it (m); default: reaches the whole ROI"},
      max_range_m);
    v(Field{"bounded_map", "unbounded-map",
            "integrate everything the scan sees (default: only the flight space and the ROI)"},
      bounded_map);
    v(Field{"graph", "", "candidate graph"}, graph);
    v(Field{"map_file", "map", "reuse a saved map (.ot)"}, map_file);
    v(Field{"graph_file", "graph", "reuse a saved graph (from plan3d graph; checked against the map)"}, graph_file);
  }
};

class Preparation {
 public:
  /// progress(stage, done, total) as buildCandidateGraph's.
  using Progress = std::function<void(const std::string&, size_t, size_t)>;
  /// Checks the options (throws InputError) and builds nothing yet.
  explicit Preparation(PrepareOptions options, Progress progress = {});
  ~Preparation();

  const PrepareOptions& options() const { return options_; }
  /// The graph options as used: the scoring camera and the RRT* seed resolved.
  const GraphOptions& graphOptions() const { return graph_options_; }

  const Job& job();
  const InitialScan& scan();
  const MapParams& mapParams();
  const OccupancyMap& map();
  const FreeSpace& space();
  const ObservableSurface& surface();
  ScoringContext& scoring();
  const ViewpointGraph& graph();

  /// Uses this job instead of loading one (before job() is first called): a site without a scene.
  void useJob(Job job);
  /// Uses this scan instead of simulating or reading one (before scan() is first called); an
  /// empty one for a live map that no initial scan of ours built.
  void useScan(InitialScan scan);
  /// Uses this map instead of loading or integrating one (before map() is first called).
  void useMap(std::unique_ptr<OccupancyMap> map);
  /// Uses this graph instead of loading or building one; checked against the map like a loaded one.
  void useGraph(ViewpointGraph graph, const std::string& source = "graph");
  /// Cancel flag and deadline for every stage still to be built (scan, map, candidates, scoring,
  /// motions): a stage stopped throws Stopped naming it, and the stages built so far stay valid.
  void setStop(const StopToken& stop) { stop_ = stop; }
  const StopToken& stopToken() const { return stop_; }
  /// A scoring function for this job (e.g. remote workers), made when the scoring context is.
  std::function<ScoringContext::ScoreFunction(Preparation&)> make_scorer;

  bool hasScan() const { return scan_.has_value(); }
  bool hasGraph() const { return graph_.has_value(); }
  bool graphLoaded() const { return graph_loaded_; }
  double integrationSeconds() const { return integration_s_; }
  const GraphBuildStats& stats() const { return stats_; }

 private:
  PrepareOptions options_;
  GraphOptions graph_options_;
  Progress progress_;
  StopToken stop_;
  std::optional<Job> job_;
  std::optional<InitialScan> scan_;
  std::optional<MapParams> map_params_;
  std::unique_ptr<OccupancyMap> map_;
  std::unique_ptr<FreeSpace> space_;
  std::unique_ptr<ObservableSurface> surface_;
  std::unique_ptr<ScoringContext> scoring_;
  std::optional<ViewpointGraph> graph_;
  bool graph_loaded_ = false;
  double integration_s_ = 0;
  GraphBuildStats stats_;
};

/// Throws InputError (field `source`) unless the graph was built on this map's surface: the same
/// voxel size, the same surface voxels (count and centres) and its views inside the planning volume.
void checkGraphMatchesMap(const ViewpointGraph& graph, const VoxelGrid& grid, const ObservableSurface& surface,
                          const Box3& planning_bounds, const std::string& source);

}  // namespace plan3d
