#include "services/graph.hpp"

#include <chrono>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "services/dds/convert.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

GraphService::GraphService(const dds::Participant& p, StatusPublisher& status, const GraphServiceOptions& o)
    : status_(status),
      options_(o),
      job_(loadSiteJob(o.site, "live map")),  // a bad or missing site fails here, at start: no scene is loaded
      octomap_topic_(p, dds::topics::kOctomap),
      graph_topic_(p, dds::topics::kGraph),
      markers_topic_(p, dds::topics::kCandidateMarkers),
      octomaps_(p, octomap_topic_, dds::Qos(dds::Profile::kLatched)),
      graphs_(p, graph_topic_, dds::Qos(dds::Profile::kLatched)),
      markers_(p, markers_topic_, dds::Qos(dds::Profile::kLatched)) {
  options_.graph.check();
}

void GraphService::build(std::unique_ptr<OccupancyMap> live) {
  const OccupancyMap& map = *live;
  if (map.tree().size() == 0) return;  // nothing observed yet: wait for data
  // Enough change since the last build? Compare the ROI's voxel states.
  const VoxelGrid roi_grid = VoxelGrid::fromMap(map, job_.roi.bounds());
  std::vector<VoxelState> states(roi_grid.voxelCount());
  const Eigen::Vector3i n = roi_grid.dims();
  for (int z = 0; z < n.z(); ++z)
    for (int y = 0; y < n.y(); ++y)
      for (int x = 0; x < n.x(); ++x) states[roi_grid.index(x, y, z)] = roi_grid.at(x, y, z);
  if (!last_states_.empty() && last_states_.size() == states.size()) {
    size_t changed = 0;
    for (size_t i = 0; i < states.size(); ++i) changed += states[i] != last_states_[i];
    if (changed < options_.rebuild_fraction * static_cast<double>(states.size())) return;
  }
  Stopwatch w;
  PrepareOptions po;
  po.site = options_.site;
  po.graph = options_.graph;
  po.scan.camera = options_.camera;
  // A live map: no initial scan, so map normals unless a mesh file is set.
  if (po.graph.normals == "initial-scan") po.graph.normals = "map";
  Preparation prep(po);
  prep.useJob(job_);
  prep.useScan(InitialScan{"live map", {}, {}, {}});
  prep.useMap(std::move(live));
  const ViewpointGraph& g = prep.graph();
  const GraphBuildStats& stats = prep.stats();
  dds::Owned<plan3d_msgs_msg_dds__CandidateGraph_> msg;
  dds::toMsg(g, stats.scoring.seconds, stats.motions_s, &*msg);
  graphs_.write(*msg);
  dds::Owned<visualization_msgs_msg_dds__MarkerArray_> markers;
  dds::toMarkers(g, &*markers);
  markers_.write(*markers);
  last_states_ = std::move(states);
  ++builds_;
  status_.handled();
  log("graph", "graph of " + toText(g.nodeCount()) + " candidates, " + toText(g.edges.size()) + " edges in " +
                   toText(w.seconds()) + " s");
}

void GraphService::run(const std::atomic<bool>& stop) {
  log("graph", "waiting for maps on " + std::string(dds::topics::kOctomap));
  while (!stop) {
    std::unique_ptr<OccupancyMap> latest;
    octomaps_.take([&](const octomap_msgs_msg_dds__Octomap_& m, const dds_sample_info_t&) {
      try {
        latest = std::make_unique<OccupancyMap>(dds::fromMsg(m, MapParams()));
      } catch (const std::exception& e) {
        status_.error(e.what());
        log("graph", std::string("bad map: ") + e.what());
      }
    });
    if (latest) {
      status_.setLoad(1.0);
      try {
        build(std::move(latest));
      } catch (const std::exception& e) {
        status_.error(e.what());
        log("graph", std::string("graph failed: ") + e.what());
      }
      status_.setLoad(0.0);
    }
    octomaps_.waitForData(200ms);
  }
}

}  // namespace plan3d::services
