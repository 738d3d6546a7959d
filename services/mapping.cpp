#include "services/mapping.hpp"

#include <chrono>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/timer.hpp"
#include "services/dds/convert.hpp"
#include "services/map_snapshot.hpp"
#include "io/colmap.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

namespace {
// Log text of a stamp (s since the epoch, the sensor's clock).
std::string stampText(const builtin_interfaces_msg_dds__Time_& t) { return toText(t.sec_ + 1e-9 * t.nanosec_); }
}  // namespace

void MappingOptions::check() const {
  map.check();
  requireNonNegative(publish_period_s, "publish_period");
  requireNonNegative(map_period_s, "map_period");
  requireNonNegative(snapshot_period_s, "snapshot_period");
  // The camera model's largest side (16384 px) squared is the most an image can have anyway.
  if (max_image_pixels < 1 || max_image_pixels > uint64_t(16384) * 16384)
    throw InputError("max_image_pixels", toText(max_image_pixels), "must be within [1, 16384^2]");
  if (max_cloud_points < 1 || max_cloud_points > uint64_t(1) << 32)
    throw InputError("max_cloud_points", toText(max_cloud_points), "must be within [1, 2^32]");
  if (max_pending_parts < 1 || max_pending_parts > 100000)
    throw InputError("max_pending_parts", toText(max_pending_parts), "must be within [1, 100000]");
}

namespace {
const MappingOptions& checked(const MappingOptions& o) {
  o.check();
  return o;
}
/// The drone's data is read with ROS's default QoS, tagged as the mapping service's (types.hpp).
const std::string kMappingUserData = std::string(dds::topics::kUserDataRoleKey) + "=" + dds::topics::kMappingRole + ";";
}  // namespace

MappingService::MappingService(const dds::Participant& p, StatusPublisher& status, const MappingOptions& o)
    : status_(status),
      options_(checked(o)),
      map_(o.map),
      image_topic_(p, dds::topics::kDepthImage),
      info_topic_(p, dds::topics::kDepthCameraInfo),
      pose_topic_(p, dds::topics::kDepthPose),
      points_topic_(p, dds::topics::kPoints),
      origin_topic_(p, dds::topics::kPointsOrigin),
      octomap_topic_(p, dds::topics::kOctomap),
      update_topic_(p, dds::topics::kOccupancyUpdates),
      map_sequence_topic_(p, dds::topics::kOctomapSequence),
      images_(p, image_topic_, dds::Qos(dds::Profile::kDefault).userData(kMappingUserData)),
      infos_(p, info_topic_, dds::Qos(dds::Profile::kDefault).userData(kMappingUserData)),
      poses_(p, pose_topic_, dds::Qos(dds::Profile::kDefault).userData(kMappingUserData)),
      points_(p, points_topic_, dds::Qos(dds::Profile::kDefault).userData(kMappingUserData)),
      origins_(p, origin_topic_, dds::Qos(dds::Profile::kDefault).userData(kMappingUserData)),
      octomaps_(p, octomap_topic_, dds::Qos(dds::Profile::kLatched)),
      updates_(p, update_topic_, dds::Qos(dds::Profile::kDefault)),
      map_sequences_(p, map_sequence_topic_, dds::Qos(dds::Profile::kLatched)) {
  const std::string& snapshot = o.snapshot_file;
  std::error_code ec;
  if (!snapshot.empty() && std::filesystem::exists(snapshot, ec)) {
    // A damaged snapshot is refused (InputError: the service does not start), as databases
    // refuse a damaged log: starting empty would publish an empty map over the one every
    // client holds, and the next snapshot would overwrite the only copy of what was mapped.
    Stopwatch w;
    MapSnapshot s = readMapSnapshot(snapshot, o.map);
    map_ = std::move(s.map);
    newest_data_stamp_ = s.newest_data_stamp;
    last_map_stamp_ = s.last_map_stamp;
    log("mapping", "resumed from snapshot " + snapshot + " in " + toText(w.seconds()) + " s: " + toText(map_.scans()) +
                       " scans, data up to stamp " + stampText(newest_data_stamp_) +
                       " s (what arrived after it is lost)" +
                       (o.map_file.empty() && o.colmap_workspace.empty() ? ""
                                                                          : "; --map / --colmap-workspace not read: "
                                                                            "the snapshot holds them"));
    return;
  }
  if (!o.map_file.empty()) map_ = OccupancyMap::load(o.map_file, o.map);
  if (!o.colmap_workspace.empty()) {
    const ColmapWorkspace ws = readColmapWorkspace(o.colmap_workspace);
    for (const PosedDepth& im : ws.images) map_.integrate(im);
    log("mapping", "integrated " + toText(ws.images.size()) + " COLMAP depth maps");
  }
  if (!snapshot.empty()) {
    // The first snapshot now: a folder it cannot be written to is an error at start, not at
    // the first save, and a crash from here on resumes with the map started from.
    encodeMapSnapshot(map_, newest_data_stamp_, last_map_stamp_, &snapshot_bytes_);
    writeFileDurably(snapshot, snapshot_bytes_, "snapshot");
    log("mapping", "no snapshot at " + snapshot + " yet: started a new one (" + toText(map_.scans()) + " scans)");
  }
}

void MappingService::integrate(const ScanPoints& scan, const Stamp& stamp) {
  std::vector<OccupancyMap::VoxelChange> changes;
  {
    std::lock_guard<std::mutex> lock(map_mutex_);
    map_.integrate(scan, nullptr, &changes);
  }
  for (const auto& c : changes) changed_.add(c.key, c.after);
  map_dirty_ = true;  // even with no change: the map's sequence sample carries the scan count
  snapshot_dirty_ = true;
  if (stamp > Stamp{newest_data_stamp_.sec_, newest_data_stamp_.nanosec_})
    newest_data_stamp_ = {stamp.first, stamp.second};
  last_data_ = std::chrono::steady_clock::now();
  status_.handled();
  publishDue();  // between images too: a burst of images must not make one giant update
}

void MappingService::tryDepth(const Stamp& s) {
  const DepthImage* d = depth_.find(s);
  const CameraIntrinsics* k = info_.find(s);
  const Eigen::Isometry3d* t = pose_.find(s);
  if (d == nullptr || k == nullptr || t == nullptr) return;
  PosedDepth pd;
  pd.depth = depth_.take(s);
  pd.intrinsics = info_.take(s);
  pd.world_from_camera = pose_.take(s);
  if (pd.intrinsics.width_px != pd.depth.width_px || pd.intrinsics.height_px != pd.depth.height_px)
    throw InputError("camera_info.width", toText(pd.intrinsics.width_px), "differs from the image's width");
  integrate(pointsFromDepth(pd), s);
}

template <typename T>
void MappingService::keep(PendingParts<T>& parts, const Stamp& s, T part, const char* what) {
  const size_t dropped = parts.put(s, std::move(part), options_.max_pending_parts);
  if (dropped == 0) return;
  dropped_parts_ += dropped;
  // A log line at the first drop and at each doubling: a flood cannot flood the log.
  if (dropped_parts_ < next_drop_log_) return;
  next_drop_log_ = 2 * dropped_parts_;
  log("mapping", std::string("dropped the earliest waiting ") + what + ": more than max_pending_parts = " +
                     toText(options_.max_pending_parts) + " waiting for their partners (dropped so far: " +
                     toText(dropped_parts_) + ")");
}

void MappingService::publishMap() {
  // The pending changes first, so that this map is exactly updates 1..update_sequence_.
  if (!changed_.empty()) publishUpdate();
  dds::Owned<octomap_msgs_msg_dds__Octomap_> m;
  dds::toMsg(map_, &*m);
  // The map and its sequence sample share a stamp: the newest data's (as octomap_server stamps a
  // map with its cloud's), made strictly increasing from map to map (1 ns on), so that a reader
  // pairs them (they travel on two latched topics) and knows the drone's images up to it are in.
  builtin_interfaces_msg_dds__Time_& t = m->header_.stamp_;
  t = newest_data_stamp_;
  if (t.sec_ < last_map_stamp_.sec_ || (t.sec_ == last_map_stamp_.sec_ && t.nanosec_ <= last_map_stamp_.nanosec_)) {
    t = last_map_stamp_;
    if (++t.nanosec_ >= 1000000000u) {
      t.nanosec_ = 0;
      ++t.sec_;
    }
  }
  last_map_stamp_ = t;
  dds::Owned<plan3d_msgs_msg_dds__OccupancyUpdate_> s;
  dds::setHeader(&s->header_, "world");
  s->header_.stamp_ = t;
  s->resolution_ = map_.resolution();
  s->scans_ = static_cast<uint32_t>(map_.scans());
  s->sequence_ = update_sequence_;
  s->voxels_ = 0;
  dds::allocSequence<dds_sequence_octet, uint8_t>(s->runs_, 0);
  octomaps_.write(*m);
  map_sequences_.write(*s);
  map_dirty_ = false;
}

void MappingService::publishUpdate() {
  // Never an empty update: a scan that changed no voxel (an image of known space, the same image
  // twice) makes none, and the sequence numbers of those published stay contiguous.
  if (changed_.empty()) return;
  dds::Owned<plan3d_msgs_msg_dds__OccupancyUpdate_> u;
  dds::setHeader(&u->header_, "world");
  u->header_.stamp_ = newest_data_stamp_;  // the data's time: what of the drone's it holds
  u->resolution_ = map_.resolution();
  u->scans_ = static_cast<uint32_t>(map_.scans());
  size_t voxels = 0;
  const std::vector<uint8_t> runs = changed_.encode(&voxels);
  changed_.clear();
  if (voxels == 0) return;  // (cannot happen: every entry is a voxel)
  u->sequence_ = ++update_sequence_;
  u->voxels_ = static_cast<uint32_t>(voxels);
  dds::allocSequence<dds_sequence_octet, uint8_t>(u->runs_, runs.size());
  if (!runs.empty()) std::memcpy(u->runs_._buffer, runs.data(), runs.size());
  updates_.write(*u);
  last_update_ = std::chrono::steady_clock::now();
}

void MappingService::publishDue() {
  const auto now = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(options_.publish_period_s);
  if (!changed_.empty() && now - last_update_ >= period) publishUpdate();
  const bool idle = now - last_data_ >= period;
  if (map_dirty_ && (idle || now - last_map_ >= std::chrono::duration<double>(options_.map_period_s))) {
    publishMap();
    last_map_ = now;
  }
}

void MappingService::snapshotDue(bool at_exit) {
  if (options_.snapshot_file.empty()) return;
  if (saving_.valid()) {  // the save under way: its outcome once it is done (at exit: wait)
    if (!at_exit && saving_.wait_for(0s) != std::future_status::ready) return;
    try {
      saving_.get();
    } catch (const std::exception& e) {
      snapshot_dirty_ = true;  // again at the next period
      status_.error(std::string("snapshot: ") + e.what());
      log("mapping", std::string("snapshot not saved: ") + e.what());
    }
  }
  const auto now = std::chrono::steady_clock::now();
  if (!snapshot_dirty_) return;
  if (!at_exit && (options_.snapshot_period_s <= 0 ||
                   now - last_snapshot_ < std::chrono::duration<double>(options_.snapshot_period_s)))
    return;
  // Serialised here (a consistent copy; the map changes as soon as the loop goes on), written
  // and synced beside the loop: the disk's time is not the integration's.
  Stopwatch encoding;
  encodeMapSnapshot(map_, newest_data_stamp_, last_map_stamp_, &snapshot_bytes_);
  const double encode_s = encoding.seconds();
  snapshot_dirty_ = false;
  last_snapshot_ = now;
  const std::string path = options_.snapshot_file, scans = toText(map_.scans()), stamp = stampText(newest_data_stamp_);
  // The buffer is the loop's again once the save is reaped (it keeps its capacity).
  const std::string* bytes = &snapshot_bytes_;
  auto save = [bytes, path, scans, stamp, encode_s] {
    Stopwatch writing;
    writeFileDurably(path, *bytes, "snapshot");
    log("mapping", "snapshot of " + scans + " scans (data up to stamp " + stamp + " s) saved to " + path + ": " +
                       toText(bytes->size()) + " bytes, encoded in " + toText(encode_s) + " s, written and synced in " +
                       toText(writing.seconds()) + " s");
  };
  if (!at_exit) {
    saving_ = std::async(std::launch::async, save);
    return;
  }
  try {
    save();
  } catch (const std::exception& e) {
    log("mapping", std::string("snapshot not saved at exit: ") + e.what());
  }
}

void MappingService::run(const std::atomic<bool>& stop) {
  log("mapping", "integrating depth (" + std::string(dds::topics::kDepthImage) + ") and points (" +
                     dds::topics::kPoints + ")" +
                     (options_.snapshot_file.empty() ? std::string(", no snapshots")
                                                      : ", snapshots to " + options_.snapshot_file + " every " +
                                                            toText(options_.snapshot_period_s) + " s"));
  last_update_ = last_map_ = std::chrono::steady_clock::now() - 1h;
  last_snapshot_ = std::chrono::steady_clock::now();
  auto guard = [&](const char* what, const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      status_.error(std::string(what) + ": " + e.what());
      log("mapping", std::string("dropped ") + what + ": " + e.what());
    }
  };
  auto stampOf = [](const std_msgs_msg_dds__Header_& h) { return Stamp{h.stamp_.sec_, h.stamp_.nanosec_}; };
  while (!stop) {
    images_.take([&](const sensor_msgs_msg_dds__Image_& m, const dds_sample_info_t&) {
      guard("image", [&] {
        const Stamp s = stampOf(m.header_);
        keep(depth_, s, dds::depthFromMsg(m, options_.max_image_pixels), "depth image");
        tryDepth(s);
      });
    });
    infos_.take([&](const sensor_msgs_msg_dds__CameraInfo_& m, const dds_sample_info_t&) {
      guard("camera info", [&] {
        const Stamp s = stampOf(m.header_);
        keep(info_, s, dds::intrinsicsFromMsg(m), "camera info");
        tryDepth(s);
      });
    });
    poses_.take([&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
      guard("pose", [&] {
        const Stamp s = stampOf(m.header_);
        keep(pose_, s, dds::poseFromMsg(m.pose_, "pose"), "depth pose");
        tryDepth(s);
      });
    });
    origins_.take([&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
      guard("points origin", [&] {
        const Stamp s = stampOf(m.header_);
        const Vec3 origin = dds::poseFromMsg(m.pose_, "points_origin").translation();
        if (clouds_.find(s) == nullptr) return keep(origin_, s, origin, "points origin");
        ScanPoints scan = clouds_.take(s);
        scan.origins_m = {origin.cast<float>()};
        integrate(scan, s);
      });
    });
    points_.take([&](const sensor_msgs_msg_dds__PointCloud2_& m, const dds_sample_info_t&) {
      guard("points", [&] {
        const Stamp s = stampOf(m.header_);
        const Vec3* o = origin_.find(s);
        ScanPoints scan = dds::fromMsg(m, o != nullptr ? *o : Vec3::Zero(), options_.max_cloud_points);
        if (o == nullptr) return keep(clouds_, s, std::move(scan), "point cloud");
        origin_.take(s);
        integrate(scan, s);
      });
    });
    guard("publish", [&] { publishDue(); });
    guard("snapshot", [&] { snapshotDue(false); });
    images_.waitForData(50ms);
  }
  snapshotDue(true);
}

}  // namespace plan3d::services
