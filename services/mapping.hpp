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
///
/// With a snapshot file (services/map_snapshot.hpp) the map survives the service: saved
/// atomically every snapshot period while it changes and at exit, resumed from at start (and
/// published at once for late joiners). A restarted service's updates count from 1 again; its
/// maps go on from the snapshot's stamps.

#include <atomic>
#include <chrono>
#include <future>
#include <map>
#include <mutex>
#include <string>
#include <utility>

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
  /// Input limits (a larger sample is refused, named, and the service goes on): 2^23 pixels
  /// holds a 4K (3840 x 2160) depth image, 32 MiB of float depth; 2^23 points, 96 MiB.
  uint64_t max_image_pixels = uint64_t(1) << 23;
  uint64_t max_cloud_points = uint64_t(1) << 23;
  /// Parts waiting for their partners (image, camera info, pose; cloud, origin), per kind:
  /// past it the earliest arrival goes, whatever its stamp.
  size_t max_pending_parts = 64;
  /// Resume from this file if it is there, and save the map to it (atomically) every
  /// snapshot_period_s while it changes and at exit; "": no snapshots.
  std::string snapshot_file;
  /// 0: only at exit. A kill -9 loses what arrived after the last snapshot.
  double snapshot_period_s = 30.0;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"map", "", "sensor model"}, map);
    v(Field{"map_file", "map", "start from this map (.ot)"}, map_file);
    v(Field{"colmap_workspace", "colmap-workspace", "integrate this COLMAP workspace first"}, colmap_workspace);
    v(Field{"publish_period_s", "publish-period", "occupancy updates at most this often (s)"}, publish_period_s);
    v(Field{"map_period_s", "map-period", "the whole map at most this often while data arrives (s)"}, map_period_s);
    v(Field{"max_image_pixels", "max-image-pixels", "a depth image of more pixels is refused"}, max_image_pixels);
    v(Field{"max_cloud_points", "max-cloud-points", "a point cloud of more points is refused"}, max_cloud_points);
    v(Field{"max_pending_parts", "max-pending",
            "parts waiting for their partners (image, camera info, pose; cloud, origin), per kind: past it the "
            "earliest arrival is dropped"},
      max_pending_parts);
    v(Field{"snapshot_file", "snapshot",
            "resume from this map snapshot if it exists (a damaged one is refused: the service does not start), "
            "and save the map to it atomically every --snapshot-period and at exit; a kill -9 loses the images and "
            "clouds that arrived after the last snapshot"},
      snapshot_file);
    v(Field{"snapshot_period_s", "snapshot-period", "save the snapshot this often while the map changes (s; 0: only at exit)"},
      snapshot_period_s);
  }
};

/// Parts waiting for their partners, by stamp, at most `max`: past it the earliest *arrival*
/// goes, not the smallest stamp, so that a sender of future stamps cannot push out a part that
/// has just come (nor an old-stamped new part go at once).
template <typename T>
class PendingParts {
 public:
  using Stamp = std::pair<int32_t, uint32_t>;
  /// Stores (or replaces) the part of `stamp`; returns how many were dropped to make room.
  size_t put(const Stamp& stamp, T part, size_t max) {
    auto it = parts_.find(stamp);
    if (it != parts_.end()) {
      arrivals_.erase(it->second.first);
      parts_.erase(it);
    }
    parts_.emplace(stamp, std::make_pair(next_, std::move(part)));
    arrivals_.emplace(next_++, stamp);
    size_t dropped = 0;
    while (parts_.size() > max) {
      parts_.erase(arrivals_.begin()->second);
      arrivals_.erase(arrivals_.begin());
      ++dropped;
    }
    return dropped;
  }
  const T* find(const Stamp& stamp) const {
    auto it = parts_.find(stamp);
    return it == parts_.end() ? nullptr : &it->second.second;
  }
  /// Removes and returns the part of `stamp` (which must be there: find() first).
  T take(const Stamp& stamp) {
    auto it = parts_.find(stamp);
    T part = std::move(it->second.second);
    arrivals_.erase(it->second.first);
    parts_.erase(it);
    return part;
  }
  size_t size() const { return parts_.size(); }

 private:
  std::map<Stamp, std::pair<uint64_t, T>> parts_;  // stamp -> (arrival, part)
  std::map<uint64_t, Stamp> arrivals_;             // arrival -> stamp, earliest first
  uint64_t next_ = 0;
};

class MappingService {
 public:
  MappingService(const dds::Participant& p, StatusPublisher& status, const MappingOptions& options);
  void run(const std::atomic<bool>& stop);
  /// The map as it is now, copied: safe while run() integrates on another thread.
  OccupancyMap copyOfMap() const {
    std::lock_guard<std::mutex> lock(map_mutex_);
    return map_.clone();
  }

 private:
  using Stamp = std::pair<int32_t, uint32_t>;
  void integrate(const ScanPoints& scan, const Stamp& stamp);
  void publishUpdate();
  void publishMap();
  /// Publishes what is due: an update each publish period, the map each map period or when idle.
  void publishDue();
  std::chrono::steady_clock::time_point last_update_{}, last_map_{};
  void tryDepth(const Stamp& s);
  /// Stores a part; logs what room for it dropped.
  template <typename T>
  void keep(PendingParts<T>& parts, const Stamp& s, T part, const char* what);
  /// Saves the snapshot if it is due (or, with `at_exit`, if anything is not in it yet): the map
  /// is serialised here, written and synced on another thread (at exit: here, waited for).
  void snapshotDue(bool at_exit);

  StatusPublisher& status_;
  MappingOptions options_;
  OccupancyMap map_;
  mutable std::mutex map_mutex_;  // held where run() changes map_ (copyOfMap reads it from other threads)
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
  PendingParts<DepthImage> depth_;
  PendingParts<CameraIntrinsics> info_;
  PendingParts<Eigen::Isometry3d> pose_;
  PendingParts<ScanPoints> clouds_;
  PendingParts<Vec3> origin_;
  size_t dropped_parts_ = 0, next_drop_log_ = 1;
  VoxelChangeSet changed_;  // since the last update
  uint32_t update_sequence_ = 0;  // the last update published (0: none yet)
  bool map_dirty_ = true;  // scans not yet in a published map
  // Maps' stamps strictly increase: a reader pairs a map with its sequence sample by stamp.
  builtin_interfaces_msg_dds__Time_ last_map_stamp_{0, 0};
  // The newest stamp of the images and clouds integrated (the sensor's clock; 0 before any):
  // updates and maps carry it, so a client knows which of the drone's images its map holds.
  builtin_interfaces_msg_dds__Time_ newest_data_stamp_{0, 0};
  std::chrono::steady_clock::time_point last_data_{};
  // Snapshots: scans not yet in a snapshot, when the last was taken, the save under way.
  bool snapshot_dirty_ = false;
  std::chrono::steady_clock::time_point last_snapshot_{};
  std::string snapshot_bytes_;  // the last snapshot encoded (being written while saving_ runs)
  std::future<void> saving_;    // (last: waited for before the buffer goes)
};

}  // namespace plan3d::services
