#include "services/mapping.hpp"

#include <chrono>
#include <cstring>

#include "core/error.hpp"
#include "services/dds/convert.hpp"
#include "io/colmap.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

namespace {
constexpr size_t kMaxPending = 64;  // parts waiting for their partners, per kind
template <typename M>
void bound(M& m) {
  while (m.size() > kMaxPending) m.erase(m.begin());  // oldest stamps first
}
}  // namespace

MappingService::MappingService(const dds::Participant& p, StatusPublisher& status, const MappingOptions& o)
    : status_(status),
      options_(o),
      map_(o.map_file.empty() ? OccupancyMap(o.map) : OccupancyMap::load(o.map_file, o.map)),
      image_topic_(p, dds::topics::kDepthImage),
      info_topic_(p, dds::topics::kDepthCameraInfo),
      pose_topic_(p, dds::topics::kDepthPose),
      points_topic_(p, dds::topics::kPoints),
      origin_topic_(p, dds::topics::kPointsOrigin),
      octomap_topic_(p, dds::topics::kOctomap),
      update_topic_(p, dds::topics::kOccupancyUpdates),
      map_sequence_topic_(p, dds::topics::kOctomapSequence),
      images_(p, image_topic_, dds::Qos(dds::Profile::kDefault)),
      infos_(p, info_topic_, dds::Qos(dds::Profile::kDefault)),
      poses_(p, pose_topic_, dds::Qos(dds::Profile::kDefault)),
      points_(p, points_topic_, dds::Qos(dds::Profile::kDefault)),
      origins_(p, origin_topic_, dds::Qos(dds::Profile::kDefault)),
      octomaps_(p, octomap_topic_, dds::Qos(dds::Profile::kLatched)),
      updates_(p, update_topic_, dds::Qos(dds::Profile::kDefault)),
      map_sequences_(p, map_sequence_topic_, dds::Qos(dds::Profile::kLatched)) {
  requireNonNegative(o.publish_period_s, "publish_period");
  requireNonNegative(o.map_period_s, "map_period");
  if (!o.colmap_workspace.empty()) {
    const ColmapWorkspace ws = readColmapWorkspace(o.colmap_workspace);
    for (const PosedDepth& im : ws.images) map_.integrate(im);
    log("mapping", "integrated " + toText(ws.images.size()) + " COLMAP depth maps");
  }
}

void MappingService::integrate(const ScanPoints& scan, const Stamp& stamp) {
  std::vector<OccupancyMap::VoxelChange> changes;
  map_.integrate(scan, nullptr, &changes);
  for (const auto& c : changes) changed_.add(c.key, c.after);
  map_dirty_ = true;  // even with no change: the map's sequence sample carries the scan count
  if (stamp > Stamp{newest_data_stamp_.sec_, newest_data_stamp_.nanosec_})
    newest_data_stamp_ = {stamp.first, stamp.second};
  last_data_ = std::chrono::steady_clock::now();
  status_.handled();
  publishDue();  // between images too: a burst of images must not make one giant update
}

void MappingService::tryDepth(const Stamp& s) {
  auto d = depth_.find(s);
  auto k = info_.find(s);
  auto t = pose_.find(s);
  if (d == depth_.end() || k == info_.end() || t == pose_.end()) return;
  PosedDepth pd;
  pd.depth = std::move(d->second);
  pd.intrinsics = k->second;
  pd.world_from_camera = t->second;
  depth_.erase(d);
  info_.erase(k);
  pose_.erase(t);
  if (pd.intrinsics.width_px != pd.depth.width_px || pd.intrinsics.height_px != pd.depth.height_px)
    throw InputError("camera_info.width", toText(pd.intrinsics.width_px), "differs from the image's width");
  integrate(pointsFromDepth(pd), s);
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

void MappingService::run(const std::atomic<bool>& stop) {
  log("mapping", "integrating depth (" + std::string(dds::topics::kDepthImage) + ") and points (" +
                     dds::topics::kPoints + ")");
  last_update_ = last_map_ = std::chrono::steady_clock::now() - 1h;
  auto guard = [&](const char* what, const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      status_.error(std::string(what) + ": " + e.what());
      log("mapping", std::string("dropped ") + what + ": " + e.what());
    }
  };
  while (!stop) {
    images_.take([&](const sensor_msgs_msg_dds__Image_& m, const dds_sample_info_t&) {
      guard("image", [&] {
        const Stamp s{m.header_.stamp_.sec_, m.header_.stamp_.nanosec_};
        depth_[s] = dds::depthFromMsg(m);
        bound(depth_);
        tryDepth(s);
      });
    });
    infos_.take([&](const sensor_msgs_msg_dds__CameraInfo_& m, const dds_sample_info_t&) {
      guard("camera info", [&] {
        const Stamp s{m.header_.stamp_.sec_, m.header_.stamp_.nanosec_};
        info_[s] = dds::intrinsicsFromMsg(m);
        bound(info_);
        tryDepth(s);
      });
    });
    poses_.take([&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
      guard("pose", [&] {
        const Stamp s{m.header_.stamp_.sec_, m.header_.stamp_.nanosec_};
        pose_[s] = dds::poseFromMsg(m.pose_, "pose");
        bound(pose_);
        tryDepth(s);
      });
    });
    origins_.take([&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
      guard("points origin", [&] {
        const Stamp s{m.header_.stamp_.sec_, m.header_.stamp_.nanosec_};
        origin_[s] = dds::poseFromMsg(m.pose_, "points_origin").translation();
        bound(origin_);
        auto c = clouds_.find(s);
        if (c != clouds_.end()) {
          ScanPoints scan = std::move(c->second);
          scan.origins_m = {origin_[s].cast<float>()};
          clouds_.erase(c);
          origin_.erase(s);
          integrate(scan, s);
        }
      });
    });
    points_.take([&](const sensor_msgs_msg_dds__PointCloud2_& m, const dds_sample_info_t&) {
      guard("points", [&] {
        const Stamp s{m.header_.stamp_.sec_, m.header_.stamp_.nanosec_};
        auto o = origin_.find(s);
        ScanPoints scan = dds::fromMsg(m, o != origin_.end() ? o->second : Vec3::Zero());
        if (o != origin_.end()) {
          origin_.erase(o);
          integrate(scan, s);
        } else {
          clouds_[s] = std::move(scan);
          bound(clouds_);
        }
      });
    });
    guard("publish", [&] { publishDue(); });
    images_.waitForData(50ms);
  }
}

}  // namespace plan3d::services
