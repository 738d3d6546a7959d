#pragma once
/// A client-side copy of the mapping service's map, kept in sync from its topics: the latched
/// octomap (rt/plan3d/octomap) first, then the occupancy updates (rt/plan3d/occupancy_updates) in
/// sequence. On a gap (an update lost, or one older than the map) it re-reads the latched map and
/// goes on from the next update. Voxel states equal the service's map (log-odds are those of the
/// states: an update carries states only). A background thread takes the samples as they come.
///
/// How a latched map is tied to the update sequence: the mapping service publishes, beside each
/// map and with the same stamp, a sample on rt/plan3d/octomap/sequence (latched) naming N, the
/// last update the map includes, and the scans it covers; it sends its pending changes as an
/// update right before a map, so the map is exactly updates 1..N. The sync starts from such a
/// pair, drops updates <= N and applies N+1, N+2, ... as they come. A hole (an update that never
/// came, one rejected as it was applied, or a map whose updates did not follow within a second)
/// is a resync: the next latched map that reaches the first update held (or any newer one after
/// a second) replaces the map. A latched map behind ours, or one from another writer, means the
/// service restarted: it replaces ours too (one mapping service per domain is assumed: updates of
/// two would interleave). Malformed samples (sequence 0, a resolution other than the map's, runs
/// that do not decode or do not hold `voxels_` voxels, a repeated sequence) are dropped, counted
/// in rejected() and logged; nothing a sample holds makes the thread stop.
///
/// Voxels are set with OccupancyMap::setState (occupied / free at the clamping bounds' log-odds,
/// unknown removed), so observation counts in a synced map are 1 for every observed voxel.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/stop.hpp"
#include "mapping/occupancy_map.hpp"
#include "services/dds/types.hpp"

namespace plan3d::services {

class OccupancyMapSync {
 public:
  struct Snapshot {
    std::unique_ptr<OccupancyMap> map;  ///< null before the first map arrived
    uint32_t sequence = 0;  ///< the last update applied (0: the latched map only)
                            ///< (the latched map's own N if no update followed it: the map
                            ///< always equals the service's after update `sequence`)
    uint32_t scans = 0;     ///< scans integrated into it, as the mapping service counts them
  };

  explicit OccupancyMapSync(const dds::Participant& p, const MapParams& params = {});
  ~OccupancyMapSync();
  OccupancyMapSync(const OccupancyMapSync&) = delete;
  OccupancyMapSync& operator=(const OccupancyMapSync&) = delete;

  bool hasMap() const;
  /// Blocks until the mapping service's writers (map, its sequence, updates) have matched this
  /// sync's readers (or the timeout); true if they have. Updates written before that are not
  /// received (the topic is volatile): the next latched map covers them.
  bool waitForService(std::chrono::milliseconds timeout) const;
  /// Blocks until a map is there (or the timeout); true if there is one.
  bool waitForMap(std::chrono::milliseconds timeout) const;
  /// Blocks until the map has integrated at least `scans` scans (or the timeout).
  bool waitForScans(uint32_t scans, std::chrono::milliseconds timeout) const;
  /// Blocks until the map has applied update `sequence` or a later one (or the timeout).
  bool waitForSequence(uint32_t sequence, std::chrono::milliseconds timeout) const;
  /// Blocks until the map holds every image and cloud the drone sent that this sync saw (see
  /// caughtUp) and no sample has come for `quiet` (what the mapping service had to send is in),
  /// or for at most `at_most`; true if it got there. Throws Stopped when `stop` says so.
  bool waitForQuiet(std::chrono::milliseconds quiet, std::chrono::milliseconds at_most,
                    const StopToken& stop = {}) const;
  /// True if the map holds the drone's images and clouds up to the newest whose pose this sync
  /// received (rt/plan3d/depth/pose, points/origin): the mapping service stamps every update and
  /// map with the newest data it integrated (the sensor's clock), so a map at or past a pose's
  /// stamp holds that image, even one that changed no voxel. True before a map (there is nothing
  /// to wait for: whether a map will come is waitForMap's question). Optionally
  /// gives both stamps (s). An image the mapping service dropped (malformed) keeps it false
  /// until a later one is in. When the service restarts (another writer's map), the images
  /// whose poses came before it and are not in its map are lost for good: not waited for.
  bool caughtUp(double* newest_sent_s = nullptr, double* newest_in_map_s = nullptr) const;
  /// A copy of the current map, its update sequence and scan count.
  Snapshot snapshot() const;
  /// Where the sensor was for the images and point clouds the mapping service was sent
  /// (rt/plan3d/depth/pose, rt/plan3d/points/origin), oldest first, at most kMaxPoses (the
  /// newest). Known-free places the drone has flown: where a live map's candidates grow from.
  std::vector<ViewPose> poses() const;
  static constexpr size_t kMaxPoses = 4096;
  /// Runs f on the current map under the lock (no copy); false if there is no map yet.
  bool withMap(const std::function<void(const OccupancyMap&, uint32_t sequence, uint32_t scans)>& f) const;
  /// Latched-map re-reads after a gap, and updates rejected as malformed (both counted).
  size_t resyncs() const;
  size_t rejected() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace plan3d::services
