#pragma once
/// Conversions between plan3d's core types and the IDL messages (the services' adapter layer).
/// Writing functions fill an Owned<T> sample (its strings and sequences are freed with it);
/// reading functions throw InputError naming the message field for malformed samples.

#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "services/dds/dds.hpp"
#include "services/dds/types.hpp"
#include "mapping/occupancy_map.hpp"
#include "motion/graph.hpp"
#include "planning/plan.hpp"
#include "scene/mesh.hpp"
#include "scoring/information.hpp"

namespace plan3d::dds {

using Time = builtin_interfaces_msg_dds__Time_;
Time now();

void toMsg(const Vec3& v, geometry_msgs_msg_dds__Point_* out);
Vec3 fromMsg(const geometry_msgs_msg_dds__Point_& p);
void toMsg(const ViewPose& v, plan3d_msgs_msg_dds__ViewPose_* out);
ViewPose fromMsg(const plan3d_msgs_msg_dds__ViewPose_& v, const std::string& field);
void toMsg(const Region& r, plan3d_msgs_msg_dds__Region_* out);
Region fromMsg(const plan3d_msgs_msg_dds__Region_& r, const std::string& field);
void setHeader(std_msgs_msg_dds__Header_* h, const std::string& frame);

/// The view pose as a ROS body pose (x forward, z up): yaw about z, then the pitch (ROS pitch is
/// positive nose-down, so it is minus plan3d's).
void toMsg(const ViewPose& v, geometry_msgs_msg_dds__Pose_* out);

/// @param options_json the settings it was planned with (plan.json's "options"), or ""
void toMsg(const Plan& plan, const std::vector<std::string>& check_errors, plan3d_msgs_msg_dds__Plan_* out,
           const std::string& options_json = "");
/// The plan, and its recheck's errors if asked (a plan whose check failed without a reason gets one).
Plan fromMsg(const plan3d_msgs_msg_dds__Plan_& p, std::vector<std::string>* check_errors = nullptr);
void toPath(const Plan& plan, nav_msgs_msg_dds__Path_* out);
/// frame_id of a GeoPath's header: the poses are WGS84 latitude, longitude, ellipsoidal height.
constexpr const char* kGeoPathFrame = "wgs84";
/// The plan in WGS84 (rt/plan3d/geo_path), for a plan with an origin (else a logic_error): one
/// pose per vertex of the flown path in flight order, every viewpoint and every inner vertex of
/// every checked segment (geo/mission.hpp flownPath, what the exports fly), each pose's
/// header.frame_id saying what it is: "capture", "matching", "home" or "path" (a vertex between
/// viewpoints). Orientation in East-North-Up, as geographic_msgs/GeoPose defines it, of the body
/// frame x forward, y left, z up (ROS REP 103): captures and matching views the camera's (x along
/// its optical axis: yaw from east counter-clockwise, pitch below the horizon, no roll); the
/// others face where the drone flies next, level. Every stamp is `stamp` (the plan's).
void toGeoPath(const Plan& plan, const Time& stamp, geographic_msgs_msg_dds__GeoPath_* out);
/// RViz: the path (line strip), capture views (red spheres), matching views (orange).
void toMarkers(const Plan& plan, visualization_msgs_msg_dds__MarkerArray_* out);
/// RViz: candidates as points coloured by their information.
void toMarkers(const ViewpointGraph& graph, visualization_msgs_msg_dds__MarkerArray_* out);
void toMsg(const ViewpointGraph& graph, double scoring_s, double motions_s, plan3d_msgs_msg_dds__CandidateGraph_* out);

/// The map for ROS consumers (rt/plan3d/octomap): octomap_msgs/Octomap in OctoMap's full form
/// (binary_ = false, id "OcTree", every node's log-odds, as octomap_msgs' fullMapToMsg writes
/// it). A ROS reader (octomap_msgs::msgToMap: an OcTree with OctoMap's default occupancy
/// threshold 0.5) then sees occupied / free as OctoMap defines them, and plan3d's fromMsg gets
/// the log-odds back and classifies them with the planner's free_below (0.25). See docs/DDS.md.
void toMsg(const OccupancyMap& map, octomap_msgs_msg_dds__Octomap_* out);
/// The map in OctoMap's binary form (2 bits per child: free / occupied as the map's own
/// free_below decides, so the planner's states exactly; 17 times smaller than the full form on the
/// house map).
/// For plan3d's own messages (scoring jobs): a ROS reader would take every voxel at or above
/// free_below, e.g. one at 0.3, for occupied.
void toBinaryMsg(const OccupancyMap& map, octomap_msgs_msg_dds__Octomap_* out);
/// An octomap message back into a map (observation counts 1): the full form (id OcTree) keeps the
/// log-odds, classified with params.free_below; the binary form keeps the writer's free/occupied.
/// Throws InputError naming the field for malformed messages.
OccupancyMap fromMsg(const octomap_msgs_msg_dds__Octomap_& msg, const MapParams& params);

/// The parts of a posed depth image, each checked: depth (32FC1 metres or 16UC1 millimetres) of
/// at most `max_pixels` pixels (the reader's limit: services::MappingOptions::max_image_pixels),
/// camera (K; pixel centres at integers as in ROS), pose (world from camera, unit quaternion).
DepthImage depthFromMsg(const sensor_msgs_msg_dds__Image_& image, uint64_t max_pixels);
CameraIntrinsics intrinsicsFromMsg(const sensor_msgs_msg_dds__CameraInfo_& info);
Eigen::Isometry3d poseFromMsg(const geometry_msgs_msg_dds__Pose_& pose, const std::string& field);
/// A depth image (at most `max_pixels`) with its camera and pose.
PosedDepth fromMsgs(const sensor_msgs_msg_dds__Image_& image, const sensor_msgs_msg_dds__CameraInfo_& info,
                    const geometry_msgs_msg_dds__PoseStamped_& world_from_camera, uint64_t max_pixels);
void toMsgs(const PosedDepth& d, sensor_msgs_msg_dds__Image_* image, sensor_msgs_msg_dds__CameraInfo_* info,
            geometry_msgs_msg_dds__PoseStamped_* pose);
/// A point cloud (float32 x, y, z fields, world frame) of at most `max_points` points (the
/// reader's limit: services::MappingOptions::max_cloud_points) with its sensor origin.
ScanPoints fromMsg(const sensor_msgs_msg_dds__PointCloud2_& cloud, const Vec3& origin, uint64_t max_points);
void toMsg(const std::vector<Eigen::Vector3f>& points, sensor_msgs_msg_dds__PointCloud2_* out);

void toMsg(const ViewObservations& o, plan3d_msgs_msg_dds__ScoredView_* out);
/// A view's observations from a scoring worker, checked against the job: every voxel id below
/// `surface_voxels`, the discount the job's (InputError naming `field` otherwise).
ViewObservations fromMsg(const plan3d_msgs_msg_dds__ScoredView_& v, size_t surface_voxels, double discount,
                         const std::string& field);
void toMsg(const TriangleMesh& mesh, plan3d_msgs_msg_dds__ScoringJob_* out);
/// The scoring camera and every information parameter (the JSON form of InfoParams).
void toMsg(const InfoParams& params, plan3d_msgs_msg_dds__ScoringJob_* out);
/// Throws InputError naming "scoring_job.params..." for a bad or unknown parameter.
InfoParams infoParamsFromMsg(const plan3d_msgs_msg_dds__ScoringJob_& job);
TriangleMesh meshFromMsg(const plan3d_msgs_msg_dds__ScoringJob_& job);

std::string toString(const dds_sequence_octet& s);
void toMsg(const std::string& bytes, dds_sequence_octet* out);

}  // namespace plan3d::dds
