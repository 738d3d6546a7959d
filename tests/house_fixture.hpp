#pragma once
// builtin:house prepared by the pipeline's own stages (pipeline/prepare.hpp), with low-resolution
// cameras so the tests stay fast: a 200 x 150 initial scan, 120 x 90 scoring rays. Each stage is
// built when a test first asks for it, once per test process and candidate count.
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "io/json_io.hpp"
#include "pipeline/prepare.hpp"

namespace plan3d::test {

/// A site file of a job (its ROI and flight space, no mesh): what a real site's planner reads.
inline void writeSiteFile(const Job& job, const std::filesystem::path& file) {
  std::ofstream site(file);
  site << Json{{"roi", toJson(job.roi)},
               {"flight_space",
                {{"box", toJson(job.space.bounds)},
                 {"ground_z_m", job.space.ground_z_m},
                 {"min_altitude_m", job.space.min_altitude_m}}}}
              .dump();
}

inline PrepareOptions smallHouseOptions(int max_candidates, int scan_views = CirclePattern::kDefaultViews) {
  PrepareOptions o;
  o.scan.camera = {200, 150, 115};
  o.scan.views = scan_views;
  o.scoring_camera = CameraSettings{120, 90, 69};
  o.graph.candidates.max_count = max_candidates;
  // The planning volume's default voxels (0.2 m) and max range: as `plan3d plan` makes them.
  return o;
}

struct House {
  mutable Preparation prep;  // lazy: its stages are built on first use
  explicit House(PrepareOptions o) : prep(std::move(o)) {}
  const Job& job() const { return prep.job(); }
  const InitialScan& scan() const { return prep.scan(); }
  const OccupancyMap& map() const { return prep.map(); }
  const VoxelGrid& grid() const { return prep.space().grid; }
  const FreeSpace& space() const { return prep.space(); }
  const ScoringContext& scoring() const { return prep.scoring(); }
  const GraphOptions& options() const { return prep.graphOptions(); }
  const ViewpointGraph& graph() const { return prep.graph(); }
  const GraphBuildStats& stats() const { return prep.stats(); }
};

inline const House& house(int max_candidates = 800, int scan_views = CirclePattern::kDefaultViews) {
  static std::map<std::pair<int, int>, std::unique_ptr<House>> built;
  auto& h = built[{max_candidates, scan_views}];
  if (!h) h = std::make_unique<House>(smallHouseOptions(max_candidates, scan_views));
  return *h;
}

}  // namespace plan3d::test
