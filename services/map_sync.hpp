#pragma once
/// A client-side copy of the mapping service's map, kept in sync from its topics: the latched
/// octomap (rt/plan3d/octomap) first, then the occupancy updates (rt/plan3d/occupancy_updates) in
/// sequence. On a gap (an update lost, or one older than the map) it re-reads the latched map and
/// goes on from the next update. Voxel states equal the service's map (log-odds are those of the
/// states: an update carries states only). A background thread takes the samples as they come.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "mapping/occupancy_map.hpp"
#include "services/dds/types.hpp"

namespace plan3d::services {

class OccupancyMapSync {
 public:
  struct Snapshot {
    std::unique_ptr<OccupancyMap> map;  ///< null before the first map arrived
    uint32_t sequence = 0;  ///< the last update applied (0: the latched map only)
    uint32_t scans = 0;     ///< scans integrated into it, as the mapping service counts them
  };

  explicit OccupancyMapSync(const dds::Participant& p, const MapParams& params = {});
  ~OccupancyMapSync();
  OccupancyMapSync(const OccupancyMapSync&) = delete;
  OccupancyMapSync& operator=(const OccupancyMapSync&) = delete;

  bool hasMap() const;
  /// Blocks until a map is there (or the timeout); true if there is one.
  bool waitForMap(std::chrono::milliseconds timeout) const;
  /// Blocks until the map has integrated at least `scans` scans (or the timeout).
  bool waitForScans(uint32_t scans, std::chrono::milliseconds timeout) const;
  /// A copy of the current map, its update sequence and scan count.
  Snapshot snapshot() const;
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
