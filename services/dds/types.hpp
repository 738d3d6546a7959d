#pragma once
/// The idlc-generated message types, registered with the C++ layer.

#include "builtin_interfaces.h"
#include "geographic_msgs.h"
#include "services/dds/dds.hpp"
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "octomap_msgs.h"
#include "plan3d_msgs.h"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "visualization_msgs.h"

namespace plan3d::dds {

PLAN3D_DDS_TYPE(geometry_msgs_msg_dds__PoseStamped_);
PLAN3D_DDS_TYPE(nav_msgs_msg_dds__Path_);
PLAN3D_DDS_TYPE(geographic_msgs_msg_dds__GeoPath_);
PLAN3D_DDS_TYPE(octomap_msgs_msg_dds__Octomap_);
PLAN3D_DDS_TYPE(sensor_msgs_msg_dds__PointCloud2_);
PLAN3D_DDS_TYPE(sensor_msgs_msg_dds__Image_);
PLAN3D_DDS_TYPE(sensor_msgs_msg_dds__CameraInfo_);
PLAN3D_DDS_TYPE(visualization_msgs_msg_dds__MarkerArray_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__CandidateGraph_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__Plan_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__Progress_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__Cancel_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__ServiceStatus_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__OccupancyUpdate_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__ScoringJob_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__ScoringTask_);
PLAN3D_DDS_TYPE(plan3d_msgs_msg_dds__ScoringResult_);
PLAN3D_DDS_TYPE(plan3d_msgs_srv_dds__Plan_Request_);
PLAN3D_DDS_TYPE(plan3d_msgs_srv_dds__Plan_Response_);
PLAN3D_DDS_TYPE(plan3d_msgs_srv_dds__Graph_Request_);
PLAN3D_DDS_TYPE(plan3d_msgs_srv_dds__Graph_Response_);

/// Topic names (ROS 2 names: topic /x/y is DDS topic rt/x/y; service /x is rq/xRequest + rr/xReply).
namespace topics {
constexpr const char* kOctomap = "rt/plan3d/octomap";
constexpr const char* kOccupancyUpdates = "rt/plan3d/occupancy_updates";
/// Latched, beside each octomap: which update sequence it includes (an OccupancyUpdate with the
/// map's stamp, sequence_ and scans_, no runs). See docs/DDS.md, "Keeping a map in sync".
constexpr const char* kOctomapSequence = "rt/plan3d/octomap/sequence";
// The mapping service's readers of the drone's data carry USER_DATA "plan3d=mapping;": a sender
// (plan3d fly) waits until one participant's mapping readers of all of its topics have matched,
// not just any reader (the planner also reads the pose), before its first sample.
constexpr const char* kUserDataRoleKey = "plan3d";
constexpr const char* kMappingRole = "mapping";
constexpr const char* kDepthImage = "rt/plan3d/depth/image";
constexpr const char* kDepthCameraInfo = "rt/plan3d/depth/camera_info";
constexpr const char* kDepthPose = "rt/plan3d/depth/pose";
constexpr const char* kPoints = "rt/plan3d/points";
constexpr const char* kPointsOrigin = "rt/plan3d/points/origin";
constexpr const char* kGraph = "rt/plan3d/graph";
constexpr const char* kCandidateMarkers = "rt/plan3d/candidates";
constexpr const char* kPlan = "rt/plan3d/plan";
constexpr const char* kPath = "rt/plan3d/path";
constexpr const char* kPlanMarkers = "rt/plan3d/plan_markers";
/// Latched: the plan in WGS84 (geographic_msgs/GeoPath), when its site has an origin. See
/// docs/DDS.md, "The plan in WGS84".
constexpr const char* kGeoPath = "rt/plan3d/geo_path";
constexpr const char* kProgress = "rt/plan3d/progress";
constexpr const char* kCancel = "rt/plan3d/cancel";
constexpr const char* kStatus = "rt/plan3d/status";
constexpr const char* kScoringJobs = "rt/plan3d/scoring/jobs";
constexpr const char* kScoringTasks = "rt/plan3d/scoring/tasks";
constexpr const char* kScoringResults = "rt/plan3d/scoring/results";
constexpr const char* kPlanService = "plan3d/plan";  ///< rq/plan3d/planRequest, rr/plan3d/planReply
constexpr const char* kGraphService = "plan3d/graph";  ///< rq/plan3d/graphRequest, rr/plan3d/graphReply
}  // namespace topics

}  // namespace plan3d::dds
