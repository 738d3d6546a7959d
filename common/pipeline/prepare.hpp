#pragma once
/// Everything up to the candidate graph, in one call: the job, the initial scan, the map (built
/// or loaded), the free space, the scoring context and the graph (built or loaded).

#include <functional>
#include <memory>
#include <string>

#include "pipeline/graph_build.hpp"
#include "pipeline/job.hpp"

namespace plan3d {

struct PrepareOptions {
  SiteOptions site;
  ScanOptions scan;
  MapParams map;                       ///< resolution and max range if set below
  bool auto_resolution = true;         ///< ignore map.resolution_m: autoResolution(job)
  bool auto_max_range = true;          ///< ignore map.max_range_m: autoMaxRange(...)
  bool bounded_map = true;             ///< integrate only the planning volume
  GraphOptions graph;
  std::string map_file;    ///< load instead of integrating
  std::string graph_file;  ///< load instead of building
  bool build_graph = true;
  /// Optional: a scoring function for this job (e.g. remote workers), given the job so far.
  std::function<ScoringContext::ScoreFunction(const struct PreparedJob&)> make_scorer;
};

struct PreparedJob {
  Job job;
  InitialScan scan;
  std::unique_ptr<OccupancyMap> map;
  double integration_s = 0;
  std::unique_ptr<FreeSpace> space;
  std::unique_ptr<ScoringContext> scoring;
  GraphOptions graph_options;
  ViewpointGraph graph;
  GraphBuildStats stats;
  bool graph_loaded = false;
};

/// progress(stage, done, total) as buildCandidateGraph's.
PreparedJob prepareJob(const PrepareOptions& options,
                       const std::function<void(const std::string&, size_t, size_t)>& progress = {});

}  // namespace plan3d
