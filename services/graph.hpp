#pragma once
/// The graph service: builds the candidate graph from the live map (the mapping service's
/// latched octomap) and the site's ROI (--site or --roi: required, no scene is loaded) when the
/// map changed enough, and publishes it (latched) with RViz markers.

#include <atomic>
#include <memory>

#include "services/dds/types.hpp"
#include "pipeline/prepare.hpp"
#include "services/status.hpp"

namespace plan3d::services {

struct GraphServiceOptions {
  SiteOptions site;
  GraphOptions graph;
  CameraSettings camera;  ///< the flight camera: one scoring ray per pixel
  /// Rebuild when this share of the ROI's voxels changed state since the last build.
  double rebuild_fraction = 0.01;
  template <class V>
  void fields(V&& v) {
    v(Field{"site", "", "the site"}, site);
    v(Field{"graph", "", "candidate graph"}, graph);
    v(Field{"camera", "", "camera"}, camera);
    v(Field{"rebuild_fraction", "rebuild-fraction", "rebuild when this share of the ROI's voxels changed"},
      rebuild_fraction);
  }
};

class GraphService {
 public:
  GraphService(const dds::Participant& p, StatusPublisher& status, const GraphServiceOptions& options);
  void run(const std::atomic<bool>& stop);
  size_t builds() const { return builds_; }

 private:
  void build(std::unique_ptr<OccupancyMap> map);

  StatusPublisher& status_;
  GraphServiceOptions options_;
  Job job_;
  dds::Topic<octomap_msgs_msg_dds__Octomap_> octomap_topic_;
  dds::Topic<plan3d_msgs_msg_dds__CandidateGraph_> graph_topic_;
  dds::Topic<visualization_msgs_msg_dds__MarkerArray_> markers_topic_;
  dds::Reader<octomap_msgs_msg_dds__Octomap_> octomaps_;
  dds::Writer<plan3d_msgs_msg_dds__CandidateGraph_> graphs_;
  dds::Writer<visualization_msgs_msg_dds__MarkerArray_> markers_;
  std::vector<VoxelState> last_states_;  // ROI voxel states at the last build
  size_t builds_ = 0;
};

}  // namespace plan3d::services
