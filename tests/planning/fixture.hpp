#pragma once
// A small candidate graph of builtin:house (low-resolution cameras), shared by the planning tests.
#include <memory>

#include "pipeline/graph_build.hpp"
#include "pipeline/job.hpp"

namespace plan3d::test {

struct HouseGraph {
  Job job;
  InitialScan scan;
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<FreeSpace> space;
  std::unique_ptr<ScoringContext> scoring;
  GraphOptions options;
  ViewpointGraph graph;
  HouseGraph() : job(loadJob(SiteOptions())) {
    ScanOptions so;
    so.camera = CameraIntrinsics::make(200, 150, 115);
    scan = runInitialScan(job, so);
    map = std::make_unique<OccupancyMap>(buildMap(scan, mapParamsFor(job, scan, MapParams(), true)));
    options.candidates.max_count = 800;
    options.scoring.camera = CameraIntrinsics::make(120, 90, 69);
    space = std::make_unique<FreeSpace>(*map, job, options.candidates.drone, options.graph.motion.check_step_m);
    scoring = std::make_unique<ScoringContext>(job, scan, *space, options);
    graph = buildCandidateGraph(job, scan, *map, *space, *scoring, options, nullptr);
  }
};

inline const HouseGraph& house() {
  static const HouseGraph h;
  return h;
}

}  // namespace plan3d::test
