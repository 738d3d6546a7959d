// The DDS targets: raw CDR bytes -> Cyclone's stream functions -> the sample -> plan3d's
// conversion and validation, as the service that reads the topic calls them.
#include "cdr.hpp"
#include "core/error.hpp"
#include "mapping/voxel_changes.hpp"
#include "services/dds/convert.hpp"
#include "services/graph.hpp"
#include "services/map_snapshot.hpp"
#include "services/mapping.hpp"
#include "services/requests.hpp"
#include "seeds.hpp"
#include "targets.hpp"

namespace plan3d::fuzz {
namespace {

// Runs `use` on the decoded sample; an InputError is the boundary's rejection.
template <typename T, typename F>
void withSample(const uint8_t* data, size_t size, F&& use) {
  CdrSample<T> s;
  if (!s.decode(data, size)) {
    if (strict()) fail("dds", "Cyclone's reader would drop these CDR bytes");
    return;
  }
  try {
    use(s.get());
  } catch (const InputError&) {
    if (strict()) throw;
  }
}

// rt/plan3d/octomap (graph service, map sync) and a scoring job's map.
void octomapMsg(const uint8_t* d, size_t n) {
  withSample<octomap_msgs_msg_dds__Octomap_>(d, n, [](const auto& m) {
    const OccupancyMap map = dds::fromMsg(m, MapParams());
    (void)map.tree().size();
  });
}

// The mapping service's depth input.
void imageMsg(const uint8_t* d, size_t n) {
  withSample<sensor_msgs_msg_dds__Image_>(
      d, n, [](const auto& m) { (void)dds::depthFromMsg(m, services::MappingOptions{}.max_image_pixels); });
}
void cameraInfoMsg(const uint8_t* d, size_t n) {
  withSample<sensor_msgs_msg_dds__CameraInfo_>(d, n, [](const auto& m) { (void)dds::intrinsicsFromMsg(m); });
}
void poseMsg(const uint8_t* d, size_t n) {
  withSample<geometry_msgs_msg_dds__PoseStamped_>(d, n, [](const auto& m) { (void)dds::poseFromMsg(m.pose_, "pose"); });
}
void pointCloudMsg(const uint8_t* d, size_t n) {
  withSample<sensor_msgs_msg_dds__PointCloud2_>(d, n, [](const auto& m) {
    const ScanPoints s = dds::fromMsg(m, Vec3::Zero(), services::MappingOptions{}.max_cloud_points);
    s.check("points");
  });
}

// The scoring worker's job: every conversion ScoringWorker::handleJob makes from the sample.
void scoringJobMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_msg_dds__ScoringJob_>(d, n, [](const auto& job) {
    (void)dds::fromMsg(job.map_, MapParams());
    (void)dds::fromMsg(job.roi_, "scoring_job.roi");
    Box3 bounds(dds::fromMsg(job.bounds_min_), dds::fromMsg(job.bounds_max_));
    bounds.check("scoring_job.bounds");
    if (job.use_mesh_) (void)dds::meshFromMsg(job);
    (void)dds::infoParamsFromMsg(job);
  });
}
void scoringTaskMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_msg_dds__ScoringTask_>(d, n, [](const auto& t) {
    for (uint32_t i = 0; i < t.views_._length; ++i)
      (void)dds::fromMsg(t.views_._buffer[i], "scoring_task.views[" + toText(i) + "]");
  });
}
// The coordinator's results: each view's observations (the coordinator catches std::exception).
void scoringResultMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_msg_dds__ScoringResult_>(d, n, [](const auto& r) {
    for (uint32_t i = 0; i < r.views_._length; ++i) {
      try {
        const ViewObservations o = dds::fromMsg(r.views_._buffer[i], 1 << 20, 3.0, "scoring_result.views[i]");
        o.forEachVoxel([](uint32_t, float) {});
      } catch (const InputError&) {
        if (strict()) throw;
      }
    }
  });
}

// The client's reply (plan3d call): the plan and its recheck's errors.
void planResponseMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_srv_dds__Plan_Response_>(d, n, [](const auto& r) {
    std::vector<std::string> errors;
    const Plan p = dds::fromMsg(r.plan_, &errors);
    if (!r.plan_.check_ok_ && errors.empty()) fail("dds_plan_response", "a failed recheck without errors");
    (void)p;
  });
}
// rt/plan3d/plan (latched; plan3d echo, a flight bridge).
void planMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_msg_dds__Plan_>(d, n, [](const auto& m) { (void)dds::fromMsg(m); });
}

// rq/plan3d/planRequest: the planner's request.
void planRequestMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_srv_dds__Plan_Request_>(d, n, [](const auto& r) { (void)services::fromRequest(r); });
}

// plan3d/graph's request: its settings (JSON), then the check of the files they name against a
// graph service with the default settings, as GraphService::answer does before any wait.
void graphRequestMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_srv_dds__Graph_Request_>(d, n, [](const auto& r) {
    const services::GraphSettings s = services::GraphSettings::fromKey(dds::str(r.params_), "request.params");
    services::GraphSettings own;
    own.forLiveMap();
    s.checkFilesAgainst(own, "request.params");
    services::checkGraphWork(s.graph, s.camera, "request.params.graph", "request.params.camera");
    services::checkSiteSize(s.site.inline_site, "request.params.site.inline_site");
  });
}

// rt/plan3d/occupancy_updates: the runs, bounded by the voxel count the update claims.
void occupancyUpdateMsg(const uint8_t* d, size_t n) {
  withSample<plan3d_msgs_msg_dds__OccupancyUpdate_>(d, n, [](const auto& u) {
    constexpr uint64_t kMaxVoxels = 4096;  // a sanitized run per input stays in microseconds
    size_t seen = 0;
    const size_t count = VoxelChangeSet::decode(
        u.runs_._buffer, u.runs_._length, "occupancy_update.runs",
        [&](const octomap::OcTreeKey&, VoxelState) { ++seen; }, std::min<uint64_t>(u.voxels_, kMaxVoxels));
    if (count != seen) fail("dds_occupancy_update", "decode's count differs from the voxels it gave");
  });
}

// The mapping service's snapshot file (--snapshot), as it reads it at start.
void mappingSnapshot(const uint8_t* d, size_t n) {
  MapParams params;
  params.resolution_m = kSeedMapResolution_m;
  try {
    const services::MapSnapshot s =
        services::decodeMapSnapshot(std::string(reinterpret_cast<const char*>(d), n), "fuzz", params);
    (void)s.map.tree().size();
  } catch (const InputError&) {
    if (strict()) throw;
  }
}

}  // namespace

void addDdsTargets(std::vector<Target>& out) {
  const std::vector<Target> dds = {
      {"dds_octomap", "octomap_msgs/Octomap -> dds::fromMsg (map)", octomapMsg},
      {"dds_image", "sensor_msgs/Image -> dds::depthFromMsg", imageMsg},
      {"dds_camera_info", "sensor_msgs/CameraInfo -> dds::intrinsicsFromMsg", cameraInfoMsg},
      {"dds_pose", "geometry_msgs/PoseStamped -> dds::poseFromMsg", poseMsg},
      {"dds_point_cloud", "sensor_msgs/PointCloud2 -> dds::fromMsg (ScanPoints)", pointCloudMsg},
      {"dds_scoring_job", "plan3d_msgs/ScoringJob -> map, roi, bounds, mesh, InfoParams", scoringJobMsg},
      {"dds_scoring_task", "plan3d_msgs/ScoringTask -> view poses", scoringTaskMsg},
      {"dds_scoring_result", "plan3d_msgs/ScoringResult -> ViewObservations", scoringResultMsg},
      {"dds_plan", "plan3d_msgs/Plan -> dds::fromMsg (Plan)", planMsg},
      {"dds_plan_response", "plan3d_msgs/srv/Plan reply -> Plan + recheck errors", planResponseMsg},
      {"dds_plan_request", "plan3d_msgs/srv/Plan request -> services::fromRequest", planRequestMsg},
      {"dds_graph_request", "plan3d_msgs/srv/Graph request -> GraphSettings::fromKey, its files", graphRequestMsg},
      {"dds_occupancy_update", "plan3d_msgs/OccupancyUpdate -> VoxelChangeSet::decode", occupancyUpdateMsg},
      {"mapping_snapshot", "mapping service snapshot file -> services::decodeMapSnapshot", mappingSnapshot},
  };
  out.insert(out.end(), dds.begin(), dds.end());
}

}  // namespace plan3d::fuzz
