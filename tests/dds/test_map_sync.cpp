// OccupancyMapSync (services/map_sync.hpp) against an in-process MappingService fed depth images of
// builtin:house (80x60 px, few views, 0.4 m map): early and late joiners end with the service's
// voxel states, a lost update is recovered from the latched map, malformed updates are rejected,
// the service publishes no empty update, the sync is caught up only once the drone's images are
// in, a restarted service's map replaces the sync's, and a live plan equals the offline plan on
// the same images; the service's input limits and its snapshots (a restart resumes from one).
// Each DDS test case has its own domain (181-185, 49, 56, 57), away from the other
// tests' (a mapping service of another test on the same domain would be a second source of
// updates). Maps are compared voxel by voxel over all of space (both trees walked together).
#include <catch2/catch.hpp>

#include "statuses.hpp"
#include "running.hpp"
#include "../house_fixture.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "core/error.hpp"
#include "core/files.hpp"
#include "mapping/voxel_changes.hpp"
#include "pipeline/job.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/types.hpp"
#include "services/map_snapshot.hpp"
#include "services/map_sync.hpp"
#include "services/mapping.hpp"
#include "services/planner.hpp"
#include "services/requests.hpp"
#include "services/dds/service.hpp"
#include "io/options_json.hpp"
#include "pipeline/plan_job.hpp"

using namespace plan3d;
using namespace std::chrono_literals;

namespace {

using UpdateMsg = plan3d_msgs_msg_dds__OccupancyUpdate_;

using test::Running;

const InitialScan& houseScan() {
  static const InitialScan scan = [] {
    ScanOptions so;
    so.views = 6;
    so.camera = {80, 60, 46};
    return runInitialScan(loadJob(SiteOptions()), so);
  }();
  return scan;
}

/// A coarse map, so that copies and comparisons stay quick (0.2 m and 120 m: 5 M nodes).
MapParams smallMap() {
  MapParams m;
  m.resolution_m = 0.4;
  m.max_range_m = 60;
  return m;
}

services::MappingOptions mappingOptions(double publish_period_s) {
  services::MappingOptions mo;
  mo.map = smallMap();
  mo.publish_period_s = publish_period_s;
  return mo;
}

/// Voxels (depth-16 cells) whose states differ between two maps, and the voxels each knows.
struct Diff {
  uint64_t differing = 0;
  uint64_t known_a = 0, known_b = 0;
  uint64_t occupied_a = 0;
  size_t leaves_a = 0, leaves_b = 0;
};

void compareRecurs(const OccupancyMap& ma, const ObservedNode* a, bool a_leaf_above, const OccupancyMap& mb,
                   const ObservedNode* b, bool b_leaf_above, unsigned depth, Diff& d) {
  const ObservedOcTree& ta = ma.tree();
  const ObservedOcTree& tb = mb.tree();
  const bool a_leaf = !a || !ta.nodeHasChildren(a);
  const bool b_leaf = !b || !tb.nodeHasChildren(b);
  // Each real leaf counted once (not again as it stands in for its cube's parts below).
  if (a && a_leaf && !a_leaf_above) ++d.leaves_a;
  if (b && b_leaf && !b_leaf_above) ++d.leaves_b;
  if (a_leaf && b_leaf) {
    const uint64_t voxels = uint64_t(1) << (3 * (16 - depth));
    const VoxelState sa = a ? ma.classify(*a) : VoxelState::kUnknown;
    const VoxelState sb = b ? mb.classify(*b) : VoxelState::kUnknown;
    if (sa != VoxelState::kUnknown) d.known_a += voxels;
    if (sb != VoxelState::kUnknown) d.known_b += voxels;
    if (sa == VoxelState::kOccupied) d.occupied_a += voxels;
    if (sa != sb) d.differing += voxels;
    return;
  }
  for (unsigned k = 0; k < 8; ++k) {
    // A leaf stands for all of its cube: it is compared with each part of the other side's.
    const ObservedNode* ca = a_leaf ? a : (ta.nodeChildExists(a, k) ? ta.getNodeChild(a, k) : nullptr);
    const ObservedNode* cb = b_leaf ? b : (tb.nodeChildExists(b, k) ? tb.getNodeChild(b, k) : nullptr);
    compareRecurs(ma, ca, a_leaf, mb, cb, b_leaf, depth + 1, d);
  }
}

Diff compare(const OccupancyMap& a, const OccupancyMap& b) {
  Diff d;
  compareRecurs(a, a.tree().getRoot(), false, b, b.tree().getRoot(), false, 0, d);
  return d;
}

/// Every voxel of two maps has the same state (and there is something to compare).
void requireSameStates(const OccupancyMap& service, const OccupancyMap& synced, const std::string& who) {
  INFO(who);
  const Diff d = compare(service, synced);
  CHECK(d.differing == 0);
  CHECK(d.known_a == d.known_b);
  CHECK(d.known_a > 10000);
  CHECK(d.occupied_a > 100);
  CHECK(d.leaves_a > 100);
  CHECK(d.leaves_b > 100);
}

/// Writes posed depth images to the mapping service (the three parts share a stamp).
class Camera {
 public:
  /// @param stamp_s the stamp before the first image's (s)
  explicit Camera(const dds::Participant& p, int32_t stamp_s = 0)
      : stamp_(stamp_s),
        image_topic_(p, dds::topics::kDepthImage),
        info_topic_(p, dds::topics::kDepthCameraInfo),
        pose_topic_(p, dds::topics::kDepthPose),
        images_(p, image_topic_, dds::Qos()),
        infos_(p, info_topic_, dds::Qos()),
        poses_(p, pose_topic_, dds::Qos()) {
    REQUIRE(images_.waitForMatch(1, 10s));
    REQUIRE(infos_.waitForMatch(1, 10s));
    REQUIRE(poses_.waitForMatch(1, 10s));
  }
  void send(const PosedDepth& image) {
    sendPoseOnly(image);
    sendRest(image);
  }
  /// The pose of the next image alone (a new stamp); sendRest sends its image and camera info.
  void sendPoseOnly(const PosedDepth& image) {
    ++stamp_;
    write(image, false);
  }
  void sendRest(const PosedDepth& image) { write(image, true); }
  int32_t stampS() const { return stamp_; }
  /// Some of an image's parts, at a stamp of the caller's (s).
  enum Part { kImage = 1, kInfo = 2, kPose = 4 };
  void sendParts(const PosedDepth& image, int32_t stamp_s, int parts) {
    dds::Owned<sensor_msgs_msg_dds__Image_> im;
    dds::Owned<sensor_msgs_msg_dds__CameraInfo_> info;
    dds::Owned<geometry_msgs_msg_dds__PoseStamped_> pose;
    dds::toMsgs(image, &*im, &*info, &*pose);
    for (auto* h : {&im->header_, &info->header_, &pose->header_}) h->stamp_ = {stamp_s, 0};
    if (parts & kImage) images_.write(*im);
    if (parts & kInfo) infos_.write(*info);
    if (parts & kPose) poses_.write(*pose);
  }

 private:
  void write(const PosedDepth& image, bool image_parts) { sendParts(image, stamp_, image_parts ? kImage | kInfo : kPose); }

  int32_t stamp_ = 0;
  dds::Topic<sensor_msgs_msg_dds__Image_> image_topic_;
  dds::Topic<sensor_msgs_msg_dds__CameraInfo_> info_topic_;
  dds::Topic<geometry_msgs_msg_dds__PoseStamped_> pose_topic_;
  dds::Writer<sensor_msgs_msg_dds__Image_> images_;
  dds::Writer<sensor_msgs_msg_dds__CameraInfo_> infos_;
  dds::Writer<geometry_msgs_msg_dds__PoseStamped_> poses_;
};

/// The snapshot once it covers `scans` scans.
services::OccupancyMapSync::Snapshot synced(const services::OccupancyMapSync& sync, uint32_t scans) {
  REQUIRE(sync.waitForScans(scans, 60s));
  services::OccupancyMapSync::Snapshot s = sync.snapshot();
  REQUIRE(s.map);
  CHECK(s.scans == scans);
  CHECK(s.map->scans() == scans);
  return s;
}

/// An update sample from a test writer: the given runs (one occupied voxel by default).
void writeUpdate(const dds::Writer<UpdateMsg>& w, uint32_t sequence, double resolution, std::vector<uint8_t> runs,
                 uint32_t voxels) {
  dds::Owned<UpdateMsg> u;
  dds::setHeader(&u->header_, "world");
  u->sequence_ = sequence;
  u->resolution_ = resolution;
  u->scans_ = 1000;
  u->voxels_ = voxels;
  dds::allocSequence<dds_sequence_octet, uint8_t>(u->runs_, runs.size());
  if (!runs.empty()) std::memcpy(u->runs_._buffer, runs.data(), runs.size());
  w.write(*u);
}

/// Runs of one voxel (at the key of a point far from the house) with the given state.
std::vector<uint8_t> oneVoxel(const OccupancyMap& map, VoxelState state) {
  VoxelChangeSet c;
  c.add(map.tree().coordToKey(octomap::point3d(300.f, 300.f, 50.f)), state);
  return c.encode();
}

}  // namespace

TEST_CASE("setState and clone: voxel states set one by one, deep copies, checked map messages", "[mapping][sync]") {
  OccupancyMap map{smallMap()};
  for (const PosedDepth& im : houseScan().images) map.integrate(im);  // free needs three misses
  const OccupancyMap copy = map.clone();
  CHECK(copy.scans() == map.scans());
  CHECK(compare(map, copy).differing == 0);
  CHECK(compare(map, copy).known_a > 10000);

  // A free voxel inside a pruned block, an occupied one.
  octomap::OcTreeKey in_block, occupied;
  bool found_block = false, found_occupied = false;
  for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it) {
    if (!found_block && it.getDepth() <= 15 && map.classify(*it) == VoxelState::kFree) {
      in_block = it.getIndexKey();
      found_block = true;
    }
    if (!found_occupied && it.getDepth() == 16 && map.classify(*it) == VoxelState::kOccupied) {
      occupied = it.getKey();
      found_occupied = true;
    }
  }
  REQUIRE(found_block);
  REQUIRE(found_occupied);

  OccupancyMap edited = map.clone();
  edited.setState(in_block, VoxelState::kUnknown);
  CHECK(edited.state(in_block) == VoxelState::kUnknown);
  CHECK(edited.observations(in_block) == 0);
  CHECK(compare(map, edited).differing == 1);  // the rest of its block is still free
  CHECK(map.state(in_block) == VoxelState::kFree);  // the clone was deep
  edited.setState(in_block, VoxelState::kOccupied);
  CHECK(edited.state(in_block) == VoxelState::kOccupied);
  CHECK(edited.observations(in_block) == 1);
  CHECK(compare(map, edited).differing == 1);
  edited.setState(in_block, VoxelState::kFree);
  CHECK(compare(map, edited).differing == 0);

  edited.setState(occupied, VoxelState::kFree);
  CHECK(edited.state(occupied) == VoxelState::kFree);
  CHECK(edited.observations(occupied) == map.observations(occupied));  // kept
  CHECK(compare(map, edited).differing == 1);
  edited.setState(occupied, VoxelState::kOccupied);
  CHECK(compare(map, edited).differing == 0);

  // Every known voxel made unknown, one by one: an empty tree, not a root that still says "known".
  OccupancyMap small{MapParams()};
  const octomap::OcTreeKey k(32768, 32768, 32768);
  small.setState(k, VoxelState::kOccupied);
  CHECK(small.state(k) == VoxelState::kOccupied);
  small.setState(k, VoxelState::kUnknown);
  CHECK(small.tree().getRoot() == nullptr);
  CHECK(small.tree().size() == 0);

  // A map message round trip keeps every state; a malformed one is an InputError, not a crash.
  dds::Owned<octomap_msgs_msg_dds__Octomap_> msg;
  dds::toMsg(map, &*msg);
  CHECK(compare(map, dds::fromMsg(*msg, smallMap())).differing == 0);
  auto withData = [&](std::vector<uint8_t> data) {
    dds::Owned<octomap_msgs_msg_dds__Octomap_> m;
    dds::toBinaryMsg(map, &*m);
    dds_free(m->data_._buffer);
    dds::allocSequence<dds_sequence_octet, uint8_t>(m->data_, data.size());
    if (!data.empty()) std::memcpy(m->data_._buffer, data.data(), data.size());
    return dds::fromMsg(*m, smallMap());
  };
  CHECK_THROWS_AS(withData({0xFF, 0xFF}), InputError);        // eight inner children, no bytes for them
  CHECK_THROWS_AS(withData(std::vector<uint8_t>(64, 0x03)), InputError);  // a chain deeper than 16 levels
  CHECK_THROWS_AS(withData({0x01, 0x00, 0x00}), InputError);  // a byte after the tree
  CHECK(withData({0x02, 0x00}).tree().size() == 2);           // one occupied child of the root
}

TEST_CASE("map sync: early and late joiners end with the service's voxel states", "[dds][sync]") {
  constexpr dds_domainid_t kDomain = 181;
  const InitialScan& scan = houseScan();
  REQUIRE(scan.images.size() == 6);
  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  // An update after every image (and, as the service is then always idle, a map).
  const services::MappingOptions mo = mappingOptions(0);
  services::MappingService mapping(service_side, status, mo);
  const Running running(mapping);

  const dds::Participant client(kDomain);
  const services::OccupancyMapSync early(client);
  REQUIRE(early.waitForService(10s));
  REQUIRE(early.waitForMap(10s));  // the service's first map: nothing observed yet
  CHECK(early.snapshot().sequence == 0);
  Camera camera(client);
  for (size_t i = 0; i < 3; ++i) camera.send(scan.images[i]);
  {
    const auto s = synced(early, 3);
    requireSameStates(mapping.copyOfMap(), *s.map, "early, 3 images");
    CHECK(s.sequence == 3);
  }

  const dds::Participant later(kDomain);
  const services::OccupancyMapSync late(later);
  REQUIRE(late.waitForService(10s));
  {
    const auto s = synced(late, 3);  // from the latched map alone
    requireSameStates(mapping.copyOfMap(), *s.map, "late, 3 images");
    CHECK(s.sequence == 3);
  }
  for (size_t i = 3; i < 6; ++i) camera.send(scan.images[i]);
  for (const services::OccupancyMapSync* sync : {&early, &late}) {
    const auto s = synced(*sync, 6);
    requireSameStates(mapping.copyOfMap(), *s.map, sync == &early ? "early, 6 images" : "late, 6 images");
    CHECK(s.sequence == 6);
    CHECK(sync->rejected() == 0);
    // The comparison sees one voxel: a map with one voxel changed is not the same.
    OccupancyMap changed = s.map->clone();
    changed.setState(changed.tree().coordToKey(octomap::point3d(300.f, 300.f, 50.f)), VoxelState::kOccupied);
    CHECK(compare(mapping.copyOfMap(), changed).differing == 1);
  }
  CHECK(early.resyncs() == 0);  // it saw every update
  // withMap: no copy, under the lock.
  uint32_t seen = 0;
  CHECK(early.withMap([&](const OccupancyMap& m, uint32_t sequence, uint32_t scans) {
    seen = scans;
    CHECK(sequence == 6);
    CHECK(compare(mapping.copyOfMap(), m).differing == 0);
  }));
  CHECK(seen == 6);
}

TEST_CASE("map sync: a lost update is a resync from the latched map", "[dds][sync]") {
  constexpr dds_domainid_t kDomain = 182;
  const InitialScan& scan = houseScan();
  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  // Update 1 at the first image, the next 4 s later (the window for the sync to join in), maps
  // only when the images have stopped for as long.
  services::MappingOptions mo = mappingOptions(4);
  mo.map_period_s = 100;
  services::MappingService mapping(service_side, status, mo);
  const Running running(mapping);

  const dds::Participant client(kDomain);
  const dds::Topic<UpdateMsg> update_topic(client, dds::topics::kOccupancyUpdates);
  const dds::Reader<UpdateMsg> updates(client, update_topic, dds::Qos().history(100));
  REQUIRE(updates.waitForMatch(1, 10s));
  // The service's first map (update 0) before the first image: else that map may come with it.
  const dds::Topic<octomap_msgs_msg_dds__Octomap_> map_topic(client, dds::topics::kOctomap);
  const dds::Reader<octomap_msgs_msg_dds__Octomap_> maps(client, map_topic, dds::Qos(dds::Profile::kLatched));
  REQUIRE(maps.waitForData(10s));
  Camera camera(client);
  camera.send(scan.images[0]);
  uint32_t first = 0;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!first && std::chrono::steady_clock::now() < deadline) {
    updates.waitForData(100ms);
    updates.take([&](const UpdateMsg& u, const dds_sample_info_t&) { first = u.sequence_; });
  }
  REQUIRE(first == 1);

  // Joins after update 1 and before the next update and map: it starts from the latched map of
  // the service's start (update 0), never receives update 1, and sees update 2 first.
  const dds::Participant later(kDomain);
  const services::OccupancyMapSync sync(later);
  REQUIRE(sync.waitForService(3s));
  REQUIRE(sync.waitForMap(1s));
  INFO("the sync must join before the service's next map (4 s after update 1)");
  REQUIRE(sync.snapshot().sequence == 0);
  camera.send(scan.images[1]);
  camera.send(scan.images[2]);
  {
    const auto s = synced(sync, 3);
    CHECK(sync.resyncs() >= 1);
    CHECK(s.sequence == 2);
    requireSameStates(mapping.copyOfMap(), *s.map, "after the resync");
  }
  // And it goes on from there with the updates.
  camera.send(scan.images[3]);
  {
    const auto s = synced(sync, 4);
    CHECK(s.sequence == 3);
    requireSameStates(mapping.copyOfMap(), *s.map, "after the resync, one more image");
  }

  CHECK(sync.rejected() == 0);
}

TEST_CASE("map sync: malformed updates are rejected, a stray one far ahead is dropped, the map stays the service's", "[dds][sync]") {
  constexpr dds_domainid_t kDomain = 183;
  const InitialScan& scan = houseScan();
  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  const services::MappingOptions mo = mappingOptions(0);
  services::MappingService mapping(service_side, status, mo);
  const Running running(mapping);

  const dds::Participant client(kDomain);
  const services::OccupancyMapSync sync(client);
  REQUIRE(sync.waitForService(10s));
  Camera camera(client);
  camera.send(scan.images[0]);
  camera.send(scan.images[1]);
  const uint32_t at = synced(sync, 2).sequence;
  REQUIRE(at == 2);

  const dds::Topic<UpdateMsg> update_topic(client, dds::topics::kOccupancyUpdates);
  const dds::Writer<UpdateMsg> rogue(client, update_topic, dds::Qos());
  REQUIRE(rogue.waitForMatch(1, 10s));
  const double res = mapping.copyOfMap().resolution();
  const std::vector<uint8_t> one = oneVoxel(mapping.copyOfMap(), VoxelState::kOccupied);
  REQUIRE(one.size() >= 3);  // one run: gap, length - 1, state
  std::vector<uint8_t> bad_state(one.begin(), one.end() - 1);
  bad_state.push_back(7);
  writeUpdate(rogue, 0, res, one, 1);                    // sequence 0
  writeUpdate(rogue, at + 1, 2 * res, one, 1);           // another resolution
  writeUpdate(rogue, at + 1, std::nan(""), one, 1);      // no resolution
  writeUpdate(rogue, at + 1, res, {0x85}, 1);            // truncated runs (a varint's first byte)
  writeUpdate(rogue, at + 1, res, std::vector<uint8_t>(one.begin(), one.end() - 1), 1);  // a run without its state
  writeUpdate(rogue, at + 1, res, one, 3);               // says 3 voxels, holds 1
  writeUpdate(rogue, at + 1, res, bad_state, 1);         // state 7
  writeUpdate(rogue, at + 1, res, {}, 0);                // empty
  writeUpdate(rogue, at + 1, res, {0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F, 0x02}, 1u << 31);  // too many voxels
  constexpr size_t kRogue = 9;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (sync.rejected() < kRogue && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  CHECK(sync.rejected() == kRogue);
  CHECK(sync.resyncs() == 0);
  {
    const auto s = sync.snapshot();
    CHECK(s.sequence == at);
    requireSameStates(mapping.copyOfMap(), *s.map, "after the rogue updates");
  }
  camera.send(scan.images[2]);
  camera.send(scan.images[3]);
  const auto s = synced(sync, 4);
  CHECK(s.sequence == 4);
  requireSameStates(mapping.copyOfMap(), *s.map, "two images later");
  CHECK(sync.rejected() == kRogue);
  CHECK(sync.resyncs() == 0);

  // A stray update far ahead in the sequence (a valid sample from another writer): a hole, never
  // applied; the next latched map ends the resync and the sync goes on.
  const size_t resyncs = sync.resyncs();
  writeUpdate(rogue, 1000, mapping.copyOfMap().resolution(), oneVoxel(mapping.copyOfMap(), VoxelState::kOccupied), 1);
  const auto until_hole = std::chrono::steady_clock::now() + 10s;
  while (sync.resyncs() == resyncs && std::chrono::steady_clock::now() < until_hole)
    std::this_thread::sleep_for(10ms);
  CHECK(sync.resyncs() == resyncs + 1);
  camera.send(scan.images[4]);
  {
    const auto s5 = synced(sync, 5);
    CHECK(s5.sequence == 5);
    requireSameStates(mapping.copyOfMap(), *s5.map, "after a stray update");
  }
  camera.send(scan.images[5]);
  {
    const auto s6 = synced(sync, 6);
    CHECK(s6.sequence == 6);
    requireSameStates(mapping.copyOfMap(), *s6.map, "after a stray update, one more image");
  }
  CHECK(sync.rejected() == kRogue);
  CHECK(sync.resyncs() == resyncs + 1);  // one hole, one resync
}

TEST_CASE("mapping service: no occupancy update without a change, sequences contiguous", "[dds][sync]") {
  constexpr dds_domainid_t kDomain = 184;
  const InitialScan& scan = houseScan();
  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  const services::MappingOptions mo = mappingOptions(0);
  services::MappingService mapping(service_side, status, mo);
  const Running running(mapping);

  const dds::Participant client(kDomain);
  const dds::Topic<UpdateMsg> update_topic(client, dds::topics::kOccupancyUpdates);
  const dds::Reader<UpdateMsg> updates(client, update_topic, dds::Qos().history(100));
  REQUIRE(updates.waitForMatch(1, 10s));
  const services::OccupancyMapSync sync(client);
  REQUIRE(sync.waitForService(10s));
  std::vector<UpdateMsg> got;  // header strings and runs not kept
  auto drain = [&] {
    updates.take([&](const UpdateMsg& u, const dds_sample_info_t&) {
      UpdateMsg copy = u;
      copy.header_.frame_id_ = nullptr;
      copy.runs_ = {};
      got.push_back(copy);
    });
  };
  Camera camera(client);
  // Caught up means the drone's images are in: the pose of an image whose other parts have not
  // come yet makes the sync wait for it.
  REQUIRE(sync.waitForMap(10s));
  CHECK(sync.caughtUp());  // no image sent yet
  double sent_s = 0, in_s = 0;
  auto poseArrived = [&] {  // the sync has the camera's latest pose (it is on its way)
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < until) {
      sync.caughtUp(&sent_s, &in_s);
      if (sent_s == camera.stampS()) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  };
  camera.sendPoseOnly(scan.images[0]);
  REQUIRE(poseArrived());
  CHECK_FALSE(sync.caughtUp());
  CHECK_FALSE(sync.waitForQuiet(100ms, 1s));  // quiet, but the image is not in
  camera.sendRest(scan.images[0]);
  CHECK(sync.waitForQuiet(100ms, 30s));
  CHECK(sync.caughtUp(&sent_s, &in_s));
  CHECK(in_s == camera.stampS());
  // The same image twice: the second changes no voxel's state (one more miss keeps a voxel that
  // one miss made non-free non-free, one more hit keeps an occupied one occupied). Caught up all
  // the same: the map after it carries its stamp.
  camera.send(scan.images[0]);
  REQUIRE(poseArrived());
  CHECK(sync.waitForQuiet(100ms, 30s));
  CHECK(sync.caughtUp(&sent_s, &in_s));
  CHECK(in_s == camera.stampS());
  synced(sync, 2);  // the second scan's count comes with the latched map's sequence sample
  drain();
  camera.send(scan.images[1]);
  const auto s = synced(sync, 3);
  requireSameStates(mapping.copyOfMap(), *s.map, "synced");
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (got.size() < 2 && std::chrono::steady_clock::now() < until) {
    updates.waitForData(100ms);
    drain();
  }
  REQUIRE(got.size() == 2);
  for (size_t i = 0; i < got.size(); ++i) {
    CHECK(got[i].sequence_ == i + 1);
    CHECK(got[i].voxels_ > 0);
  }
  CHECK(got[0].scans_ == 1);
  CHECK(got[1].scans_ == 3);  // scan 2 made none
  // Stamped with the newest image in them (the sensor's clock, here 1, 2, 3 s).
  CHECK(got[0].header_.stamp_.sec_ == 1);
  CHECK(got[1].header_.stamp_.sec_ == 3);
  CHECK(got[1].header_.stamp_.nanosec_ == 0);
  CHECK(s.sequence == 2);
  CHECK(sync.resyncs() == 0);
}

TEST_CASE("map sync: a restarted mapping service's map replaces the sync's", "[dds][sync]") {
  constexpr dds_domainid_t kDomain = 185;
  const InitialScan& scan = houseScan();
  const dds::Participant client(kDomain);
  const services::OccupancyMapSync sync(client);
  const services::MappingOptions mo = mappingOptions(0);
  {
    const dds::Participant service_side(kDomain);
    services::StatusPublisher status(service_side, "mapping");
    services::MappingService first(service_side, status, mo);
    const Running running(first);
    REQUIRE(sync.waitForService(10s));
    Camera camera(client);
    for (size_t i = 0; i < 3; ++i) camera.send(scan.images[i]);
    CHECK(synced(sync, 3).sequence == 3);
  }
  // Another service (its sequence starts again at 0) on the same topics.
  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  services::MappingService second(service_side, status, mo);
  const Running running(second);
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (sync.resyncs() == 0 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  REQUIRE(sync.resyncs() == 1);
  CHECK(sync.snapshot().sequence == 0);
  Camera camera(client);
  camera.send(scan.images[3]);
  camera.send(scan.images[4]);
  const auto s = synced(sync, 2);
  CHECK(s.sequence == 2);
  requireSameStates(second.copyOfMap(), *s.map, "the second service's");
  CHECK(sync.resyncs() == 1);
  CHECK(sync.rejected() == 0);
}

TEST_CASE("a live plan equals the plan on the map the same images built offline: same map, same graph, same plan",
          "[dds][sync][planner]") {
  // The images of the house's initial scan go to a mapping service over DDS; a planner with the
  // house's site plans on its live map. The same images, with their poses as the wire gives them
  // (a pose travels as a quaternion: R -> q -> R'), integrated offline, saved, and planned on as
  // a file map with the same site and seeds must give the same map, graph and plan.
  constexpr dds_domainid_t kDomain = 49;
  PrepareOptions o = test::smallHouseOptions(400);
  o.graph.normals = "map";  // what a map without a mesh gives
  o.scoring_camera.reset();  // a request scores with its flight camera: one ray per pixel
  Preparation scene(o);
  const std::vector<PosedDepth>& images = scene.scan().images;
  REQUIRE(images.size() >= 6);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "plan3d_test_live_equals_offline";
  std::filesystem::create_directories(dir);
  const Job& job = scene.job();
  test::writeSiteFile(job, dir / "site.json");
  services::MappingOptions mo;  // the service's defaults: 0.2 m, 120 m
  mo.publish_period_s = 0;
  OccupancyMap offline(mo.map);
  std::vector<ViewPose> seeds;
  for (const PosedDepth& im : images) {
    dds::Owned<sensor_msgs_msg_dds__Image_> m;
    dds::Owned<sensor_msgs_msg_dds__CameraInfo_> info;
    dds::Owned<geometry_msgs_msg_dds__PoseStamped_> pose;
    dds::toMsgs(im, &*m, &*info, &*pose);
    const PosedDepth wire = dds::fromMsgs(*m, *info, *pose, services::MappingOptions{}.max_image_pixels);
    offline.integrate(wire);
    seeds.push_back(viewPoseOf(wire.world_from_camera));
  }
  offline.save((dir / "map.ot").string());

  const dds::Participant service_side(kDomain);
  services::StatusPublisher mapping_status(service_side, "mapping"), planner_status(service_side, "planner");
  services::MappingService mapping(service_side, mapping_status, mo);
  const Running mapping_running(mapping);
  services::PlannerOptions po = services::PlannerOptions::localScoring();
  po.site.site_file = (dir / "site.json").string();
  services::PlannerService planner(service_side, planner_status, po);
  const Running planner_running(planner);

  const dds::Participant client(kDomain);
  Camera camera(client);
  const services::OccupancyMapSync sync(client);
  REQUIRE(sync.waitForService(10s));
  for (size_t i = 0; i < images.size(); ++i) {  // one at a time: the service's readers keep 10
    camera.send(images[i]);
    REQUIRE(sync.waitForScans(static_cast<uint32_t>(i + 1), 600s));  // liveness (slow under TSan)
  }
  CHECK(compare(offline, *sync.snapshot().map).differing == 0);

  services::PlanRequestOptions request;
  request.map_source = services::MapSource::kLive;
  request.prepare = o;
  request.prepare.site = SiteOptions();
  request.plan.budget = {Budget::Kind::kDistance, 120.0};
  request.plan.optimiser.local_search_moves = 20;
  dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> req;
  services::toRequest(request, req);
  dds::ServiceClient<plan3d_msgs_srv_dds__Plan_Request_, plan3d_msgs_srv_dds__Plan_Response_> plans(
      client, dds::topics::kPlanService);
  REQUIRE(plans.waitForService(10s));
  Plan live;
  std::string error;
  uint32_t scans = 0;
  REQUIRE(plans.waitForReply(plans.send(*req), 300s, [&](const plan3d_msgs_srv_dds__Plan_Response_& r) {
    error = dds::str(r.error_);
    scans = r.map_scans_;
    if (r.ok_) live = dds::fromMsg(r.plan_);
  }));
  INFO(error);
  REQUIRE(error.empty());
  CHECK(scans == images.size());

  PrepareOptions f = o;
  f.site.site_file = (dir / "site.json").string();
  f.map_file = (dir / "map.ot").string();
  f.graph.seeds = seeds;
  Preparation file(f);
  file.useJob(loadSiteJob(f.site, "map map.ot"));
  file.useScan(InitialScan{"map map.ot", {}, {}, {}});
  const PlanJobResult offline_plan = planJob(file, request.plan);
  CHECK(offline_plan.check_errors.empty());
  REQUIRE(live.viewpoints.size() == offline_plan.plan.viewpoints.size());
  REQUIRE(live.viewpoints.size() > 5);
  for (size_t i = 0; i < live.viewpoints.size(); ++i) {
    INFO("view " << i);
    CHECK(live.viewpoints[i].pose.position_m == offline_plan.plan.viewpoints[i].pose.position_m);
    CHECK(live.viewpoints[i].node == offline_plan.plan.viewpoints[i].node);
    // The plan message carries the angles in degrees: rad -> deg -> rad moves them by an ulp.
    CHECK(std::fabs(live.viewpoints[i].pose.yaw_rad - offline_plan.plan.viewpoints[i].pose.yaw_rad) < 1e-12);
    CHECK(std::fabs(live.viewpoints[i].pose.pitch_rad - offline_plan.plan.viewpoints[i].pose.pitch_rad) < 1e-12);
  }
  CHECK(live.objective == offline_plan.plan.objective);
  std::filesystem::remove_all(dir);
}

namespace {

using test::StatusMsg;
using test::statusError;

/// Writes a point cloud and its sensor origin, both at `stamp_s`.
void sendCloud(const dds::Writer<sensor_msgs_msg_dds__PointCloud2_>& clouds,
               const dds::Writer<geometry_msgs_msg_dds__PoseStamped_>& origins, const ScanPoints& scan,
               size_t points, int32_t stamp_s) {
  std::vector<Eigen::Vector3f> pts;
  for (size_t i = 0; i < points; ++i) pts.push_back(scan.points_m[i * (scan.points_m.size() / points)]);
  dds::Owned<sensor_msgs_msg_dds__PointCloud2_> c;
  dds::toMsg(pts, &*c);
  c->header_.stamp_ = {stamp_s, 0};
  dds::Owned<geometry_msgs_msg_dds__PoseStamped_> o;
  dds::setHeader(&o->header_, "world");
  o->header_.stamp_ = {stamp_s, 0};
  dds::toMsg(Vec3(scan.origins_m[0].cast<double>()), &o->pose_.position_);
  o->pose_.orientation_ = {0, 0, 0, 1};
  origins.write(*o);
  clouds.write(*c);
}

}  // namespace

TEST_CASE("mapping service input limits: an image or a cloud over its limit is refused by name and the service "
          "maps on, and parts with future stamps do not push out a new part's partner",
          "[dds][sync][limits]") {
  constexpr dds_domainid_t kDomain = 56;
  const InitialScan& scan = houseScan();
  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  services::MappingOptions mo = mappingOptions(0);
  mo.max_image_pixels = 80 * 60;  // the scan's images, not a pixel more
  mo.max_cloud_points = 1000;
  mo.max_pending_parts = 4;
  services::MappingService mapping(service_side, status, mo);
  const Running running(mapping);

  const dds::Participant client(kDomain);
  const services::OccupancyMapSync sync(client);
  const dds::Topic<StatusMsg> status_topic(client, dds::topics::kStatus);
  const dds::Reader<StatusMsg> statuses(client, status_topic, dds::Qos());
  const dds::Topic<sensor_msgs_msg_dds__PointCloud2_> cloud_topic(client, dds::topics::kPoints);
  const dds::Topic<geometry_msgs_msg_dds__PoseStamped_> origin_topic(client, dds::topics::kPointsOrigin);
  const dds::Writer<sensor_msgs_msg_dds__PointCloud2_> clouds(client, cloud_topic, dds::Qos());
  const dds::Writer<geometry_msgs_msg_dds__PoseStamped_> origins(client, origin_topic, dds::Qos());
  REQUIRE(sync.waitForService(10s));
  REQUIRE(clouds.waitForMatch(1, 10s));
  REQUIRE(origins.waitForMatch(1, 10s));
  REQUIRE(statuses.waitForMatch(1, 10s));
  Camera camera(client);
  using Part = Camera::Part;
  constexpr int kAll = Part::kImage | Part::kInfo | Part::kPose;

  PosedDepth big = scan.images[0];
  big.depth = DepthImage(81, 60);
  big.intrinsics = CameraIntrinsics::make(81, 60, 46);
  camera.sendParts(big, 1, kAll);
  {
    const std::string e = statusError(statuses, "max_image_pixels");
    INFO(e);
    CHECK(e.find("image.width = 81x60 = 4860 pixels: more than max_image_pixels = 4800") != std::string::npos);
  }
  camera.sendParts(scan.images[0], 2, kAll);
  CHECK(synced(sync, 1).sequence == 1);

  const ScanPoints cloud = pointsFromDepth(scan.images[1]);
  REQUIRE(cloud.points_m.size() > 2000);
  sendCloud(clouds, origins, cloud, 1001, 3);
  {
    const std::string e = statusError(statuses, "max_cloud_points");
    INFO(e);
    CHECK(e.find("points.width = 1001x1 = 1001 points: more than max_cloud_points = 1000") != std::string::npos);
  }
  sendCloud(clouds, origins, cloud, 1000, 4);
  synced(sync, 2);

  // Images with stamps far ahead, none of them ever completed, then an image of now with its
  // partners: the earliest arrivals make room, not the smallest stamps (which would drop the
  // new image at once).
  constexpr int32_t kFuture = 2000000000;
  PosedDepth tiny = scan.images[0];
  tiny.depth = DepthImage(2, 2);
  tiny.intrinsics = CameraIntrinsics::make(2, 2, 2);
  for (int32_t i = 0; i < 8; ++i) camera.sendParts(tiny, kFuture + i, Part::kImage);
  camera.sendParts(scan.images[2], 5, Part::kImage);
  camera.sendParts(scan.images[2], 5, Part::kInfo | Part::kPose);
  synced(sync, 3);
  // The same with poses: the flood first, then a pose of now, then its image.
  for (int32_t i = 0; i < 8; ++i) camera.sendParts(tiny, kFuture + 100 + i, Part::kPose);
  camera.sendParts(scan.images[3], 6, Part::kPose);
  camera.sendParts(scan.images[3], 6, Part::kImage | Part::kInfo);
  synced(sync, 4);
  CHECK(sync.rejected() == 0);
}

TEST_CASE("mapping service snapshots: saved atomically while it maps, resumed by a new service with the same tree "
          "and published again, followed by a client's sync, and a damaged snapshot is refused by name",
          "[dds][sync][snapshot]") {
  constexpr dds_domainid_t kDomain = 57;
  const InitialScan& scan = houseScan();
  const std::filesystem::path dir = std::filesystem::path(PLAN3D_BINARY_DIR) / "test_out" / "mapping_snapshot";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "map.snapshot").string();
  services::MappingOptions mo = mappingOptions(0);
  mo.snapshot_file = file;
  mo.snapshot_period_s = 0.2;

  const dds::Participant client(kDomain);
  const services::OccupancyMapSync sync(client);
  std::unique_ptr<OccupancyMap> before;
  std::string kept;  // the snapshot of three images
  {
    const dds::Participant service_side(kDomain);
    services::StatusPublisher status(service_side, "mapping");
    services::MappingService first(service_side, status, mo);
    CHECK(services::readMapSnapshot(file, mo.map).map.scans() == 0);  // the first, at start
    const Running running(first);
    REQUIRE(sync.waitForService(10s));
    Camera camera(client);
    for (size_t i = 0; i < 3; ++i) camera.send(scan.images[i]);
    synced(sync, 3);
    // Saved within its period of the last image (read as the service renames it: whole).
    size_t saved = 0;
    const auto until = std::chrono::steady_clock::now() + 30s;
    while (saved < 3 && std::chrono::steady_clock::now() < until) {
      kept = readFile(file);
      saved = services::decodeMapSnapshot(kept, file, mo.map).map.scans();
      std::this_thread::sleep_for(20ms);
    }
    REQUIRE(saved == 3);
    before = std::make_unique<OccupancyMap>(first.copyOfMap());  // (idle: all three are in)
    // A fourth image the client sees in the map: the one a kill before the next snapshot loses.
    camera.send(scan.images[3]);
    synced(sync, 4);
    CHECK(sync.caughtUp());
  }
  // Killed after the snapshot of three (this one stopped cleanly and saved all four: put the
  // three back). A crash in a save leaves its temporary file: it is not what is resumed.
  { std::ofstream(file, std::ios::binary | std::ios::trunc) << kept; }
  { std::ofstream(file + ".tmp") << "half a snapshot"; }

  {
    const dds::Participant service_side(kDomain);
    services::StatusPublisher status(service_side, "mapping");
    services::MappingService second(service_side, status, mo);
    // The very tree: log-odds and observation counts, not only the states.
    CHECK(second.copyOfMap().scans() == 3);
    CHECK(second.copyOfMap().fileBytes() == before->fileBytes());
    const Running running(second);
    // The sync that followed the first service takes the restarted one's map ...
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (sync.resyncs() == 0 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
    CHECK(sync.resyncs() == 1);
    CHECK(sync.snapshot().scans == 3);
    requireSameStates(*before, *sync.snapshot().map, "the sync after the restart");
    // ... and knows the fourth image is lost: a live plan does not wait for it.
    CHECK(sync.caughtUp());
    // A late joiner gets the map from the latched topic ...
    const dds::Participant later(kDomain);
    const services::OccupancyMapSync late(later);
    REQUIRE(late.waitForService(10s));
    requireSameStates(*before, *synced(late, 3).map, "a late joiner after the restart");
    // ... and both go on with the restarted service's updates.
    Camera camera(client, 4);
    camera.send(scan.images[4]);
    requireSameStates(second.copyOfMap(), *synced(sync, 4).map, "the sync, one image after the restart");
    requireSameStates(second.copyOfMap(), *synced(late, 4).map, "the late joiner, one image after the restart");
    CHECK(sync.caughtUp());
  }
  // Stopped: the snapshot at exit holds the image after the restart.
  const std::string good = readFile(file);
  CHECK(services::decodeMapSnapshot(good, "good", mo.map).map.scans() == 4);

  const dds::Participant service_side(kDomain);
  services::StatusPublisher status(service_side, "mapping");
  auto refused = [&](const std::string& bytes, const services::MappingOptions& o, const std::string& why) {
    INFO(why);
    { std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes; }
    CHECK_THROWS_WITH(services::MappingService(service_side, status, o),
                      Catch::Contains("snapshot " + file) && Catch::Contains(why));
    CHECK(readFile(file) == bytes);  // left as it was, for the operator to look at
  };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  refused(flipped, mo, "damaged: the map's bytes sum to");
  refused(good.substr(0, good.size() - 100), mo, "truncated: the description says");
  refused("not a snapshot at all\n", mo, "not a plan3d mapping snapshot");
  refused(good.substr(0, good.find('\n') + 10), mo, "truncated or damaged: no description line");
  services::MappingOptions finer = mo;
  finer.map.resolution_m = 0.2;
  refused(good, finer, "resolution 0.4 m: differs from the service's 0.2 m");
  std::filesystem::remove_all(dir);
}
