#pragma once
/// The mapping service: integrates depth images (sensor_msgs Image + CameraInfo + a PoseStamped
/// of the same stamp) and point clouds (PointCloud2 + the sensor origin as a PoseStamped of the
/// same stamp) into the occupancy map; publishes the map (octomap_msgs/Octomap, latched) and the
/// voxels whose state changed (incremental updates), at most once per publish period.
///
/// Updates are numbered from 1 without gaps and never empty (a scan that changed no voxel makes
/// none). Right before each map the pending changes go out as an update, so a map is exactly
/// updates 1..N; beside it, on rt/plan3d/octomap/sequence (latched, the map's stamp), goes N and
/// the scans the map covers (services/map_sync.hpp keeps a client's copy in sync from these).

#include <atomic>
#include <chrono>
#include <map>
#include <string>

#include "services/dds/types.hpp"
#include "mapping/occupancy_map.hpp"
#include "mapping/voxel_changes.hpp"
#include "services/status.hpp"

namespace plan3d::services {

struct MappingOptions {
  MapParams map;                ///< sensor model and bounds
  std::string map_file;         ///< start from a saved map
  std::string colmap_workspace; ///< or integrate a COLMAP workspace first
  double publish_period_s = 1.0;  ///< incremental updates at most this often
  /// The whole map (latched, for late joiners and RViz) at most this often while data arrives,
  /// and once more when it stops: on a city block it is megabytes, an update kilobytes.
  double map_period_s = 5.0;
  template <class V>
  void fields(V&& v) {
    v(Field{"map", "", "sensor model"}, map);
    v(Field{"map_file", "map", "start from this map (.ot)"}, map_file);
    v(Field{"colmap_workspace", "colmap-workspace", "integrate this COLMAP workspace first"}, colmap_workspace);
    v(Field{"publish_period_s", "publish-period", "occupancy updates at most this often (s)"}, publish_period_s);
    v(Field{"map_period_s", "map-period", "the whole map at most this often while data arrives (s)"}, map_period_s);
  }
};

class MappingService {
 public:
  MappingService(const dds::Participant& p, StatusPublisher& status, const MappingOptions& options);
  void run(const std::atomic<bool>& stop);
  const OccupancyMap& map() const { return map_; }

 private:
  using Stamp = std::pair<int32_t, uint32_t>;
  void integrate(const ScanPoints& scan, const Stamp& stamp);
  void publishUpdate();
  void publishMap();
  /// Publishes what is due: an update each publish period, the map each map period or when idle.
  void publishDue();
  std::chrono::steady_clock::time_point last_update_{}, last_map_{};
  void tryDepth(const Stamp& s);

  StatusPublisher& status_;
  MappingOptions options_;
  OccupancyMap map_;
  dds::Topic<sensor_msgs_msg_dds__Image_> image_topic_;
  dds::Topic<sensor_msgs_msg_dds__CameraInfo_> info_topic_;
  dds::Topic<geometry_msgs_msg_dds__PoseStamped_> pose_topic_;
  dds::Topic<sensor_msgs_msg_dds__PointCloud2_> points_topic_;
  dds::Topic<geometry_msgs_msg_dds__PoseStamped_> origin_topic_;
  dds::Topic<octomap_msgs_msg_dds__Octomap_> octomap_topic_;
  dds::Topic<plan3d_msgs_msg_dds__OccupancyUpdate_> update_topic_;
  dds::Topic<plan3d_msgs_msg_dds__OccupancyUpdate_> map_sequence_topic_;
  dds::Reader<sensor_msgs_msg_dds__Image_> images_;
  dds::Reader<sensor_msgs_msg_dds__CameraInfo_> infos_;
  dds::Reader<geometry_msgs_msg_dds__PoseStamped_> poses_;
  dds::Reader<sensor_msgs_msg_dds__PointCloud2_> points_;
  dds::Reader<geometry_msgs_msg_dds__PoseStamped_> origins_;
  dds::Writer<octomap_msgs_msg_dds__Octomap_> octomaps_;
  dds::Writer<plan3d_msgs_msg_dds__OccupancyUpdate_> updates_;
  dds::Writer<plan3d_msgs_msg_dds__OccupancyUpdate_> map_sequences_;
  // Pending parts of a depth triple / point cloud pair, by stamp (bounded).
  std::map<Stamp, DepthImage> depth_;
  std::map<Stamp, CameraIntrinsics> info_;
  std::map<Stamp, Eigen::Isometry3d> pose_;
  std::map<Stamp, ScanPoints> clouds_;
  std::map<Stamp, Vec3> origin_;
  VoxelChangeSet changed_;  // since the last update
  uint32_t update_sequence_ = 0;  // the last update published (0: none yet)
  bool map_dirty_ = true;  // scans not yet in a published map
  // Maps' stamps strictly increase: a reader pairs a map with its sequence sample by stamp.
  builtin_interfaces_msg_dds__Time_ last_map_stamp_{0, 0};
  // The newest stamp of the images and clouds integrated (the sensor's clock; 0 before any):
  // updates and maps carry it, so a client knows which of the drone's images its map holds.
  builtin_interfaces_msg_dds__Time_ newest_data_stamp_{0, 0};
  std::chrono::steady_clock::time_point last_data_{};
};

}  // namespace plan3d::services
