#pragma once
/// Voxels whose state changed, as a compact byte stream for incremental map updates.
///
/// A scan turns millions of unknown voxels free, in solid frusta: sorted by their linear key
/// index (x fastest, then y, then z; 16 bits each, as OctoMap's keys) they form long runs of one
/// state. The stream is a list of runs, each three fields: varint gap (first index minus the end
/// of the previous run), varint length - 1, state byte (VoxelState). On the Munich scene this is
/// ~0.1-0.3 bytes per changed voxel instead of 7 for key + state (bench_dds).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <octomap/OcTreeKey.h>  // needs <cstdint> and <cstddef> first

#include "mapping/occupancy_map.hpp"

namespace plan3d {

class VoxelChangeSet {
 public:
  void add(const octomap::OcTreeKey& key, VoxelState state) {
    entries_.push_back((index(key) << 2) | static_cast<uint64_t>(state));
  }
  /// Changes added since the last clear (a voxel changed twice counts twice until encode()).
  size_t pending() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  void clear() { entries_.clear(); }
  /// The distinct voxels' last states as runs; `voxels` receives their count.
  std::vector<uint8_t> encode(size_t* voxels = nullptr);
  /// Calls f(key, state) for every voxel of an encoded stream, in index order; returns the count.
  /// Throws InputError naming `field` for a truncated or inconsistent stream, or one of more
  /// than `max_voxels` voxels (a few bytes must not make a receiver loop for hours).
  static size_t decode(const uint8_t* data, size_t size, const std::string& field,
                       const std::function<void(const octomap::OcTreeKey&, VoxelState)>& f,
                       uint64_t max_voxels = uint64_t(1) << 32);

  static uint64_t index(const octomap::OcTreeKey& k) {
    return uint64_t(k[0]) | (uint64_t(k[1]) << 16) | (uint64_t(k[2]) << 32);
  }
  static octomap::OcTreeKey key(uint64_t index) {
    return octomap::OcTreeKey(static_cast<uint16_t>(index), static_cast<uint16_t>(index >> 16),
                              static_cast<uint16_t>(index >> 32));
  }

 private:
  std::vector<uint64_t> entries_;  // index << 2 | state, in the order added
};

}  // namespace plan3d
