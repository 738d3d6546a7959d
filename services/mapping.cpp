#include "services/mapping.hpp"

#include <chrono>

#include "core/error.hpp"
#include "dds/convert.hpp"
#include "io/colmap.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

namespace {
constexpr size_t kMaxPending = 64;  // parts waiting for their partners, per kind
template <typename M>
void bound(M& m) {
  while (m.size() > kMaxPending) m.erase(m.begin());  // oldest stamps first
}
uint64_t pack(const octomap::OcTreeKey& k) { return uint64_t(k[0]) | (uint64_t(k[1]) << 16) | (uint64_t(k[2]) << 32); }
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
      images_(p, image_topic_, dds::Qos(dds::Profile::kDefault)),
      infos_(p, info_topic_, dds::Qos(dds::Profile::kDefault)),
      poses_(p, pose_topic_, dds::Qos(dds::Profile::kDefault)),
      points_(p, points_topic_, dds::Qos(dds::Profile::kDefault)),
      origins_(p, origin_topic_, dds::Qos(dds::Profile::kDefault)),
      octomaps_(p, octomap_topic_, dds::Qos(dds::Profile::kLatched)),
      updates_(p, update_topic_, dds::Qos(dds::Profile::kDefault)) {
  if (!o.colmap_workspace.empty()) {
    const ColmapWorkspace ws = readColmapWorkspace(o.colmap_workspace);
    for (const PosedDepth& im : ws.images) map_.integrate(im);
    log("mapping", "integrated " + toText(ws.images.size()) + " COLMAP depth maps");
  }
}

void MappingService::integrate(const ScanPoints& scan) {
  std::vector<OccupancyMap::VoxelChange> changes;
  map_.integrate(scan, nullptr, &changes);
  for (const auto& c : changes) changed_[pack(c.key)] = c.after;
  dirty_ = true;
  status_.handled();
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
  integrate(pointsFromDepth(pd));
}

void MappingService::publish() {
  dds::Owned<octomap_msgs_msg_dds__Octomap_> m;
  dds::toMsg(map_, &*m);
  octomaps_.write(*m);
  dds::Owned<plan3d_msgs_msg_dds__OccupancyUpdate_> u;
  dds::setHeader(&u->header_, "world");
  u->resolution_ = map_.resolution();
  u->scans_ = static_cast<uint32_t>(map_.scans());
  dds::allocSequence<dds_sequence_uint16, uint16_t>(u->keys_, 3 * changed_.size());
  dds::allocSequence<dds_sequence_octet, uint8_t>(u->states_, changed_.size());
  size_t i = 0;
  for (const auto& [key, state] : changed_) {
    for (int a = 0; a < 3; ++a) u->keys_._buffer[3 * i + a] = static_cast<uint16_t>(key >> (16 * a));
    u->states_._buffer[i++] = static_cast<uint8_t>(state);
  }
  updates_.write(*u);
  changed_.clear();
  dirty_ = false;
}

void MappingService::run(const std::atomic<bool>& stop) {
  log("mapping", "integrating depth (" + std::string(dds::topics::kDepthImage) + ") and points (" +
                     dds::topics::kPoints + ")");
  auto last = std::chrono::steady_clock::now() - 1h;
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
          integrate(scan);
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
          integrate(scan);
        } else {
          clouds_[s] = std::move(scan);
          bound(clouds_);
        }
      });
    });
    const auto now = std::chrono::steady_clock::now();
    if (dirty_ && now - last >= std::chrono::duration<double>(options_.publish_period_s)) {
      guard("publish", [&] { publish(); });
      last = now;
    }
    images_.waitForData(50ms);
  }
}

}  // namespace plan3d::services
