#pragma once
/// The mapping service's snapshot: its map on disk, to resume from after a crash (--snapshot).
///
/// One file, written whole (writeFileDurably: a temporary file, fsync, rename, fsync of the
/// folder), so that a kill at any moment leaves the previous snapshot or the new one:
///
///   plan3d mapping snapshot 1\n
///   {"scans": N, "newest_data_stamp": [sec, nanosec], "last_map_stamp": [sec, nanosec],
///    "map_bytes": B, "map_fnv1a64": "16 hex digits"}  (one line, padded with spaces to 255
///    bytes and a newline: written after the map, into its place before it)
///   B bytes: the map as OccupancyMap::save writes it (.ot, log-odds and observation counts)
///
/// The stamps let a resumed service go on stamping its maps with the sensor's clock (a client's
/// map sync knows by them which of the drone's images the map holds). The checksum catches a
/// file damaged after it was written (a disk error, a partial copy): the reader refuses it.

#include <cstdint>
#include <string>

#include "mapping/occupancy_map.hpp"
#include "services/dds/types.hpp"

namespace plan3d::services {

struct MapSnapshot {
  OccupancyMap map;  ///< its scans() are the scans the service had integrated
  builtin_interfaces_msg_dds__Time_ newest_data_stamp{0, 0};  ///< of the newest image or cloud in it
  builtin_interfaces_msg_dds__Time_ last_map_stamp{0, 0};     ///< of the last map published
};

/// The snapshot's bytes, in `out` (replaced; its capacity is reused: a buffer kept from one
/// snapshot to the next costs no fresh memory). The map is serialised in memory: a consistent
/// copy of a map that goes on changing, to be written elsewhere.
void encodeMapSnapshot(const OccupancyMap& map, const builtin_interfaces_msg_dds__Time_& newest_data_stamp,
                       const builtin_interfaces_msg_dds__Time_& last_map_stamp, std::string* out);
std::string encodeMapSnapshot(const OccupancyMap& map, const builtin_interfaces_msg_dds__Time_& newest_data_stamp,
                              const builtin_interfaces_msg_dds__Time_& last_map_stamp);

/// Reads a snapshot back; `name` is named in errors. Everything is checked before the map is
/// read (its header, the length, the checksum, then the tree as OccupancyMap::fromFileBytes
/// checks it); the map must have `params`' resolution (a snapshot of another map is not
/// resumed under other settings). Throws InputError naming the snapshot and what is wrong.
MapSnapshot decodeMapSnapshot(const std::string& bytes, const std::string& name, const MapParams& params);
MapSnapshot readMapSnapshot(const std::string& path, const MapParams& params);

}  // namespace plan3d::services
