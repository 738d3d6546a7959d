#include "services/map_sync.hpp"

#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "mapping/voxel_changes.hpp"
#include "pipeline/job.hpp"
#include "services/dds/convert.hpp"
#include "services/status.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

namespace {

using UpdateMsg = plan3d_msgs_msg_dds__OccupancyUpdate_;
using OctomapMsg = octomap_msgs_msg_dds__Octomap_;
using PoseMsg = geometry_msgs_msg_dds__PoseStamped_;
using Clock = std::chrono::steady_clock;

/// Updates the reader holds before the thread takes them: at the service's 1 Hz, minutes. A
/// deeper backlog loses the oldest, which is a gap like any other (a resync).
constexpr int kUpdateHistory = 256;
/// One update of more voxels than this is rejected: a few bytes of runs can claim billions, and
/// every voxel is set one by one. 2^28 is far above a city block's 0.4 m map (~90 M in all).
constexpr uint64_t kMaxUpdateVoxels = uint64_t(1) << 28;
/// Decoded updates kept while waiting for a map, in voxels (8 bytes each): the oldest go first.
constexpr uint64_t kMaxPendingVoxels = uint64_t(1) << 26;
/// How long a latched map newer than the updates applied may wait for those updates before it
/// replaces the map (the updates were written before it, so they are normally taken first).
constexpr auto kGrace = 1s;

bool sameStamp(const dds::Time& a, const dds::Time& b) { return a.sec_ == b.sec_ && a.nanosec_ == b.nanosec_; }
bool before(const dds::Time& a, const dds::Time& b) {
  return a.sec_ < b.sec_ || (a.sec_ == b.sec_ && a.nanosec_ < b.nanosec_);
}
double seconds(const dds::Time& t) { return t.sec_ + 1e-9 * t.nanosec_; }
bool sameResolution(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b)); }

/// A validated update, decoded: index << 2 | state per voxel, in index order.
struct Received {
  dds::Time stamp{};  // the newest data it holds (the sensor's clock)
  uint32_t sequence = 0;
  uint32_t scans = 0;
  double resolution = 0;
  std::vector<uint64_t> voxels;
};

/// The latest sample of each latched topic (the map is kept as its bytes until it is used).
struct LatchedMap {
  dds::Time stamp{};
  bool binary = false;
  std::string id;  // OctoMap's tree type (a full map is read only as an OcTree)
  double resolution = 0;
  std::string data;
};
struct MapSequence {
  dds::Time stamp{};
  uint32_t sequence = 0;
  uint32_t scans = 0;
  double resolution = 0;
  dds_instance_handle_t writer = 0;  // another writer: another mapping service (or a restart)
};

}  // namespace

struct OccupancyMapSync::Impl {
  Impl(const dds::Participant& p, const MapParams& params);
  ~Impl();
  void run();
  void step();
  void receive(const UpdateMsg& u);
  void reject(const std::string& what);
  /// Applies the pending updates that continue the map; notes a hole (a resync) if one is left.
  void applyPending(bool adopted_in_resync);
  void apply(const Received& r);
  /// Pairs the latest map with its sequence sample and adopts it if it is due.
  void considerLatched();
  bool adopt(const LatchedMap& m, const MapSequence& s);

  MapParams params;
  dds::Topic<OctomapMsg> map_topic;
  dds::Topic<UpdateMsg> sequence_topic;
  dds::Topic<UpdateMsg> update_topic;
  dds::Reader<OctomapMsg> maps;
  dds::Reader<UpdateMsg> sequences;
  dds::Reader<UpdateMsg> updates;
  dds::Topic<PoseMsg> pose_topic, origin_topic;
  dds::Reader<PoseMsg> pose_reader, origin_reader;
  dds::Entity waitset, guard;
  // Data not taken yet, per reader (a status check: reading it from a caller's thread while the
  // sync's thread holds the reader's loan fails).
  std::vector<dds_entity_t> conditions;

  // Shared with the callers (under mutex).
  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::unique_ptr<OccupancyMap> map;
  uint32_t sequence = 0;
  uint32_t scans = 0;
  std::deque<ViewPose> poses;  // newest last, at most kMaxPoses
  dds::Time newest_pose{};     // of the drone's images and clouds sent (0: none seen)
  dds::Time newest_in_map{};   // of those the mapping service reports in `map`
  Clock::time_point last_sample = Clock::now();  // when the thread last took a sample
  std::atomic<size_t> resyncs{0}, rejected{0};

  // The thread's own.
  std::optional<LatchedMap> latest_map;
  std::optional<MapSequence> latest_sequence;
  std::optional<dds::Time> used_stamp;  // the latched pair last used (adopted or confirmed)
  dds_instance_handle_t used_writer = 0;  // the writer of the sequence sample the map came from
  std::optional<Clock::time_point> pair_since;  // when the latest unused pair formed
  std::map<uint32_t, Received> pending;  // updates beyond `sequence`, not yet applied
  uint64_t pending_voxels = 0;
  bool resyncing = false;  // a hole in the sequence: waiting for a newer latched map
  std::atomic<bool> stop{false};
  std::thread thread;
};

OccupancyMapSync::Impl::Impl(const dds::Participant& p, const MapParams& map_params)
    : params(map_params),
      map_topic(p, dds::topics::kOctomap),
      sequence_topic(p, dds::topics::kOctomapSequence),
      update_topic(p, dds::topics::kOccupancyUpdates),
      maps(p, map_topic, dds::Qos(dds::Profile::kLatched)),
      sequences(p, sequence_topic, dds::Qos(dds::Profile::kLatched)),
      updates(p, update_topic, dds::Qos(dds::Profile::kDefault).history(kUpdateHistory)),
      pose_topic(p, dds::topics::kDepthPose),
      origin_topic(p, dds::topics::kPointsOrigin),
      pose_reader(p, pose_topic, dds::Qos(dds::Profile::kDefault).history(kUpdateHistory)),
      origin_reader(p, origin_topic, dds::Qos(dds::Profile::kDefault).history(kUpdateHistory)) {
  params.check();
  waitset = dds::Entity(dds::check(dds_create_waitset(p.get()), "create waitset"));
  guard = dds::Entity(dds::check(dds_create_guardcondition(p.get()), "create guard condition"));
  dds::check(dds_waitset_attach(waitset.get(), guard.get(), 0), "attach guard condition");
  for (dds_entity_t r : {maps.get(), sequences.get(), updates.get(), pose_reader.get(), origin_reader.get()}) {
    // Read conditions are the readers' children: deleted with them.
    const dds_entity_t c = dds::check(dds_create_readcondition(r, DDS_ANY_STATE), "create read condition");
    dds::check(dds_waitset_attach(waitset.get(), c, 0), "attach read condition");
    conditions.push_back(c);
  }
  thread = std::thread([this] { run(); });
}

OccupancyMapSync::Impl::~Impl() {
  stop = true;
  dds_set_guardcondition(guard.get(), true);
  thread.join();
}

void OccupancyMapSync::Impl::run() {
  while (!stop) {
    try {
      dds::check(dds_waitset_wait(waitset.get(), nullptr, 0, DDS_MSECS(100)), "waitset wait");
      if (stop) break;
      step();
    } catch (const std::exception& e) {
      // Never ends the thread: the next samples may be fine.
      log("map_sync", std::string("error: ") + e.what());
    }
  }
}

void OccupancyMapSync::Impl::reject(const std::string& what) {
  ++rejected;
  log("map_sync", "rejected " + what);
}

void OccupancyMapSync::Impl::step() {
  size_t taken = 0;
  auto pose = [&](const char* field) {
    return [&, field](const PoseMsg& m, const dds_sample_info_t&) {
      ++taken;
      try {
        const ViewPose v = viewPoseOf(dds::poseFromMsg(m.pose_, field));
        std::lock_guard<std::mutex> lock(mutex);
        if (before(newest_pose, m.header_.stamp_)) newest_pose = m.header_.stamp_;
        poses.push_back(v);
        while (poses.size() > kMaxPoses) poses.pop_front();
      } catch (const std::exception& e) {
        reject(std::string(field) + ": " + e.what());
      }
    };
  };
  pose_reader.take(pose("depth pose"), kUpdateHistory);
  origin_reader.take(pose("points origin"), kUpdateHistory);
  maps.take([&](const OctomapMsg& m, const dds_sample_info_t&) {
    ++taken;
    LatchedMap l;
    l.stamp = m.header_.stamp_;
    l.binary = m.binary_;
    l.id = dds::str(m.id_);
    l.resolution = m.resolution_;
    l.data = dds::toString(m.data_);
    latest_map = std::move(l);
    pair_since.reset();
  });
  sequences.take([&](const UpdateMsg& s, const dds_sample_info_t& info) {
    ++taken;
    if (!(s.resolution_ > 0) || !std::isfinite(s.resolution_)) {
      reject("octomap sequence sample: resolution " + toText(s.resolution_) + " must be positive");
      return;
    }
    latest_sequence = MapSequence{s.header_.stamp_, s.sequence_, s.scans_, s.resolution_, info.publication_handle};
    pair_since.reset();
  });
  // Every update there is, then the latched pair: updates written before a map are applied
  // before the map is considered.
  while (updates.take([&](const UpdateMsg& u, const dds_sample_info_t&) { receive(u); }, 16) > 0) ++taken;
  considerLatched();
  if (taken > 0) {  // after applying them: quiet means applied
    std::lock_guard<std::mutex> lock(mutex);
    last_sample = Clock::now();
  }
}

void OccupancyMapSync::Impl::receive(const UpdateMsg& u) {
  const std::string what = "occupancy update " + toText(u.sequence_);
  if (u.sequence_ == 0) return reject(what + ": sequence 0 (updates count from 1)");
  if (!(u.resolution_ > 0) || !std::isfinite(u.resolution_))
    return reject(what + ": resolution " + toText(u.resolution_) + " must be positive");
  double expected = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (map) expected = map->resolution();
  }
  if (expected == 0 && latest_map) expected = latest_map->resolution;
  if (expected > 0 && !sameResolution(u.resolution_, expected))
    return reject(what + ": resolution " + toText(u.resolution_) + " differs from the map's " + toText(expected));
  if (u.voxels_ > kMaxUpdateVoxels)
    return reject(what + ": " + toText(u.voxels_) + " voxels, more than " + toText(kMaxUpdateVoxels));
  if (u.runs_._length > 0 && u.runs_._buffer == nullptr) return reject(what + ": runs without data");
  Received r;
  r.stamp = u.header_.stamp_;
  r.sequence = u.sequence_;
  r.scans = u.scans_;
  r.resolution = u.resolution_;
  // Not all up front: a forged count would reserve gigabytes before the runs are read.
  r.voxels.reserve(std::min<uint64_t>(u.voxels_, uint64_t(1) << 20));
  try {
    const size_t n = VoxelChangeSet::decode(
        u.runs_._buffer, u.runs_._length, "occupancy_update.runs",
        [&](const octomap::OcTreeKey& k, VoxelState s) {
          r.voxels.push_back((VoxelChangeSet::index(k) << 2) | static_cast<uint64_t>(s));
        },
        u.voxels_);
    if (n != u.voxels_) return reject(what + ": voxels = " + toText(u.voxels_) + " but the runs hold " + toText(n));
  } catch (const std::exception& e) {
    return reject(what + ": " + e.what());
  }
  if (r.voxels.empty()) return reject(what + ": no voxels (the mapping service never sends an empty update)");
  if (pending.count(r.sequence)) return reject(what + ": a second update with this sequence");
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (map && r.sequence <= sequence) return;  // already in the map (it came with a newer latched map)
  }
  pending_voxels += r.voxels.size();
  pending.emplace(r.sequence, std::move(r));
  while (pending_voxels > kMaxPendingVoxels && pending.size() > 1) {  // the oldest first
    pending_voxels -= pending.begin()->second.voxels.size();
    pending.erase(pending.begin());
  }
  bool have_map;
  {
    std::lock_guard<std::mutex> lock(mutex);
    have_map = map != nullptr;
  }
  if (have_map) applyPending(false);
}

void OccupancyMapSync::Impl::apply(const Received& r) {
  // Called with the mutex held.
  for (uint64_t v : r.voxels) map->setState(VoxelChangeSet::key(v >> 2), static_cast<VoxelState>(v & 3));
  sequence = r.sequence;
  scans = r.scans;
  map->setScans(scans);
  if (before(newest_in_map, r.stamp)) newest_in_map = r.stamp;
}

void OccupancyMapSync::Impl::applyPending(bool adopted_in_resync) {
  std::unique_lock<std::mutex> lock(mutex);
  while (!pending.empty() && pending.begin()->first <= sequence) {  // in the map already
    pending_voxels -= pending.begin()->second.voxels.size();
    pending.erase(pending.begin());
  }
  bool progressed = false;
  while (!pending.empty() && pending.begin()->first == sequence + 1) {
    const Received& r = pending.begin()->second;
    if (!sameResolution(r.resolution, map->resolution())) {
      // Cannot be applied: rejected, and it leaves a hole (a resync below).
      ++rejected;
      log("map_sync", "rejected occupancy update " + toText(r.sequence) + ": resolution " + toText(r.resolution) +
                          " differs from the map's " + toText(map->resolution()));
      pending_voxels -= r.voxels.size();
      pending.erase(pending.begin());
      break;
    }
    apply(r);
    progressed = true;
    pending_voxels -= r.voxels.size();
    pending.erase(pending.begin());
  }
  const uint32_t at = sequence;
  lock.unlock();
  if (progressed) changed.notify_all();
  if (pending.empty()) {
    resyncing = false;
    return;
  }
  // A hole: updates (at, first pending) never came.
  if (adopted_in_resync) {
    // The map adopted to close a hole left one: drop what lies beyond it (it may be a stray
    // sample far ahead); a real loss shows again with the next update.
    log("map_sync", "dropped " + toText(pending.size()) + " updates from " + toText(pending.begin()->first) +
                        " on: update " + toText(at + 1) + " never came");
    pending.clear();
    pending_voxels = 0;
    resyncing = false;
    return;
  }
  if (!resyncing) {
    resyncing = true;
    ++resyncs;
    log("map_sync", "gap: at update " + toText(at) + ", next received " + toText(pending.begin()->first) +
                        "; re-reading the latched map");
  }
}

void OccupancyMapSync::Impl::considerLatched() {
  if (!latest_map || !latest_sequence || !sameStamp(latest_map->stamp, latest_sequence->stamp)) return;
  if (used_stamp && sameStamp(*used_stamp, latest_map->stamp) && latest_sequence->writer == used_writer) return;
  const MapSequence s = *latest_sequence;
  if (!sameResolution(s.resolution, latest_map->resolution)) {
    reject("latched map: its sequence sample's resolution " + toText(s.resolution) + " differs from the map's " +
           toText(latest_map->resolution));
    used_stamp = s.stamp;
    return;
  }
  const auto now = Clock::now();
  if (!pair_since) pair_since = now;
  const bool aged = now - *pair_since >= kGrace;
  bool have_map;
  uint32_t at, at_scans;
  {
    std::lock_guard<std::mutex> lock(mutex);
    have_map = map != nullptr;
    at = sequence;
    at_scans = scans;
  }
  bool take = false, counts = false;
  if (!have_map) {
    take = true;
  } else if (resyncing) {
    // Closes the hole if it reaches the first pending update; an older map only after a while.
    take = pending.empty() || s.sequence + 1 >= pending.begin()->first || aged;
  } else if (s.writer != used_writer) {
    take = counts = true;  // the mapping service started again (its sequence restarted)
    log("map_sync", "latched map at update " + toText(s.sequence) + " (ours " + toText(at) +
                        ") from another writer: the mapping service restarted; re-reading it");
  } else if (s.sequence < at) {
    // A map of the same service that its later updates overtook (a map is megabytes, an update
    // kilobytes): ours is newer already.
    used_stamp = s.stamp;
    return;
  } else if (s.sequence == at) {
    // The same map as ours (maps are exactly updates 1..N), perhaps with more scans that
    // changed nothing.
    // Its stamp says the scans up to it are in, those that changed nothing included.
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (s.scans > at_scans) {
        scans = s.scans;
        map->setScans(scans);
      }
      if (before(newest_in_map, s.stamp)) newest_in_map = s.stamp;
    }
    changed.notify_all();
    used_stamp = s.stamp;
    return;
  } else if (aged) {
    take = counts = true;  // its updates did not come: lost
    log("map_sync", "latched map at update " + toText(s.sequence) + ", ours at " + toText(at) +
                        " and no update since " + toText(kGrace.count()) + " s; re-reading it");
  }
  if (!take) return;
  const bool in_resync = resyncing;
  if (!adopt(*latest_map, s)) return;
  if (counts) ++resyncs;
  applyPending(in_resync);
}

bool OccupancyMapSync::Impl::adopt(const LatchedMap& l, const MapSequence& s) {
  const dds_instance_handle_t previous_writer = used_writer;
  used_stamp = s.stamp;
  used_writer = s.writer;
  pair_since.reset();
  OctomapMsg msg;
  std::memset(&msg, 0, sizeof msg);
  msg.header_.stamp_ = l.stamp;
  msg.binary_ = l.binary;
  msg.id_ = const_cast<char*>(l.id.c_str());  // a view, as the data below
  msg.resolution_ = l.resolution;
  // A view of the bytes (not released: they are l.data's).
  msg.data_._buffer = reinterpret_cast<uint8_t*>(const_cast<char*>(l.data.data()));
  msg.data_._length = msg.data_._maximum = static_cast<uint32_t>(l.data.size());
  msg.data_._release = false;
  std::unique_ptr<OccupancyMap> fresh;
  try {
    fresh = std::make_unique<OccupancyMap>(dds::fromMsg(msg, params));
  } catch (const std::exception& e) {
    reject(std::string("latched map: ") + e.what());
    return false;
  }
  fresh->setScans(s.scans);
  {
    std::lock_guard<std::mutex> lock(mutex);
    // Another writer (a restart) counts its own data: its stamps only.
    if (s.writer != previous_writer || before(newest_in_map, s.stamp)) newest_in_map = s.stamp;
    if (previous_writer != 0 && s.writer != previous_writer && before(newest_in_map, newest_pose)) {
      // The drone's images after the restarted service's map (after its snapshot, or all of
      // them without one) were lost with the service that had them: none will come, so a
      // caught-up map is one at the restarted service's stamp (caughtUp).
      log("map_sync", "the mapping service restarted with data up to stamp " + toText(seconds(newest_in_map)) +
                          " s: the drone's images up to " + toText(seconds(newest_pose)) + " s were lost with it");
      newest_pose = newest_in_map;
    }
    map = std::move(fresh);
    sequence = s.sequence;
    scans = s.scans;
  }
  changed.notify_all();
  return true;
}

OccupancyMapSync::OccupancyMapSync(const dds::Participant& p, const MapParams& params)
    : impl_(std::make_unique<Impl>(p, params)) {}

OccupancyMapSync::~OccupancyMapSync() = default;

bool OccupancyMapSync::hasMap() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->map != nullptr;
}

bool OccupancyMapSync::waitForService(std::chrono::milliseconds timeout) const {
  const auto deadline = Clock::now() + timeout;
  auto left = [&] {
    return std::max(0ms, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  };
  return impl_->updates.waitForMatch(1, left()) && impl_->maps.waitForMatch(1, left()) &&
         impl_->sequences.waitForMatch(1, left());
}

bool OccupancyMapSync::waitForMap(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout, [&] { return impl_->map != nullptr; });
}

bool OccupancyMapSync::waitForScans(uint32_t scans, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout, [&] { return impl_->map != nullptr && impl_->scans >= scans; });
}

bool OccupancyMapSync::waitForSequence(uint32_t sequence, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout,
                                 [&] { return impl_->map != nullptr && impl_->sequence >= sequence; });
}

bool OccupancyMapSync::waitForQuiet(std::chrono::milliseconds quiet, std::chrono::milliseconds at_most,
                                    const StopToken& stop) const {
  const auto until = Clock::now() + at_most;
  while (true) {
    stop.check("the wait for the live map");
    Clock::time_point last;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      last = impl_->last_sample;
    }
    const auto now = Clock::now();
    // Samples the thread has not taken yet count as not quiet.
    bool waiting = false;
    for (dds_entity_t c : impl_->conditions) waiting = waiting || dds::check(dds_triggered(c), "triggered") > 0;
    if (!waiting && now - last >= quiet && caughtUp()) return true;
    if (now >= until) return false;
    std::this_thread::sleep_for(std::min<Clock::duration>(20ms, until - now));
  }
}

bool OccupancyMapSync::caughtUp(double* newest_sent_s, double* newest_in_map_s) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (newest_sent_s) *newest_sent_s = seconds(impl_->newest_pose);
  if (newest_in_map_s) *newest_in_map_s = seconds(impl_->newest_in_map);
  return impl_->map == nullptr || !before(impl_->newest_in_map, impl_->newest_pose);
}

std::vector<ViewPose> OccupancyMapSync::poses() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return {impl_->poses.begin(), impl_->poses.end()};
}

OccupancyMapSync::Snapshot OccupancyMapSync::snapshot() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Snapshot s;
  if (impl_->map) s.map = std::make_unique<OccupancyMap>(impl_->map->clone());
  s.sequence = impl_->sequence;
  s.scans = impl_->scans;
  return s;
}

bool OccupancyMapSync::withMap(const std::function<void(const OccupancyMap&, uint32_t, uint32_t)>& f) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (!impl_->map) return false;
  f(*impl_->map, impl_->sequence, impl_->scans);
  return true;
}

size_t OccupancyMapSync::resyncs() const { return impl_->resyncs; }
size_t OccupancyMapSync::rejected() const { return impl_->rejected; }

}  // namespace plan3d::services
