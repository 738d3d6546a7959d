#include "services/map_snapshot.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/error.hpp"
#include "core/files.hpp"
#include "io/json_io.hpp"

namespace plan3d::services {

namespace {

constexpr const char* kFirstLine = "plan3d mapping snapshot 1";
// The description line: JSON padded with spaces, and its newline.
constexpr size_t kInfoSlot = 256;

// FNV-1a, 64 bits: catches damage, not forgery (a snapshot is the service's own file).
uint64_t fnv1a64(const char* data, size_t size) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<uint8_t>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

Json stampJson(const builtin_interfaces_msg_dds__Time_& t) { return Json::array({t.sec_, t.nanosec_}); }

builtin_interfaces_msg_dds__Time_ stampFromJson(const Json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer())
    throw InputError(field, j.dump(), "must be [sec, nanosec] (integers)");
  const int64_t sec = j[0].get<int64_t>(), nsec = j[1].get<int64_t>();
  if (sec < INT32_MIN || sec > INT32_MAX || nsec < 0 || nsec >= 1000000000)
    throw InputError(field, j.dump(), "must be [sec, nanosec] with nanosec in [0, 1e9)");
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(nsec)};
}

}  // namespace

void encodeMapSnapshot(const OccupancyMap& map, const builtin_interfaces_msg_dds__Time_& newest_data_stamp,
                       const builtin_interfaces_msg_dds__Time_& last_map_stamp, std::string* out) {
  // The description's line is a fixed slot, filled once the map's length and checksum are
  // known: the map is serialised straight into its place, with no copy.
  out->clear();
  out->reserve(kInfoSlot + 64 + map.tree().size() * (sizeof(float) + sizeof(uint16_t) + 1) + 256);
  *out += std::string(kFirstLine) + "\n";
  const size_t slot = out->size();
  out->append(kInfoSlot, ' ');
  (*out)[slot + kInfoSlot - 1] = '\n';
  const size_t at = out->size();
  map.appendFileBytes(out);
  const size_t size = out->size() - at;
  const std::string info = Json{{"scans", map.scans()},
                                {"newest_data_stamp", stampJson(newest_data_stamp)},
                                {"last_map_stamp", stampJson(last_map_stamp)},
                                {"map_bytes", size},
                                {"map_fnv1a64", hex64(fnv1a64(out->data() + at, size))}}
                               .dump();
  if (info.size() >= kInfoSlot) throw std::logic_error("snapshot description longer than its slot: " + info);
  out->replace(slot, info.size(), info);
}

std::string encodeMapSnapshot(const OccupancyMap& map, const builtin_interfaces_msg_dds__Time_& newest_data_stamp,
                              const builtin_interfaces_msg_dds__Time_& last_map_stamp) {
  std::string out;
  encodeMapSnapshot(map, newest_data_stamp, last_map_stamp, &out);
  return out;
}

MapSnapshot decodeMapSnapshot(const std::string& bytes, const std::string& name, const MapParams& params) {
  const std::string field = "snapshot " + name;
  const size_t first_end = bytes.find('\n');
  if (first_end == std::string::npos || bytes.compare(0, first_end, kFirstLine) != 0)
    throw InputError(field, toText(bytes.size()) + " bytes",
                     "not a plan3d mapping snapshot (its first line is not \"" + std::string(kFirstLine) + "\")");
  const size_t info_end = bytes.find('\n', first_end + 1);
  if (info_end == std::string::npos || info_end - first_end > kInfoSlot)
    throw InputError(field, toText(bytes.size()) + " bytes", "truncated or damaged: no description line");
  const Json info = parseJson(bytes.substr(first_end + 1, info_end - first_end - 1), field + " description");
  if (!info.is_object()) throw InputError(field + ".description", info.dump(), "must be a JSON object");
  for (const char* key : {"scans", "newest_data_stamp", "last_map_stamp", "map_bytes", "map_fnv1a64"})
    if (!info.contains(key)) throw InputError(field + "." + key, "missing", "every snapshot has it");
  const Json& scans = info["scans"];
  const Json& map_bytes = info["map_bytes"];
  if (!scans.is_number_unsigned()) throw InputError(field + ".scans", scans.dump(), "must be a count");
  if (!map_bytes.is_number_unsigned()) throw InputError(field + ".map_bytes", map_bytes.dump(), "must be a count");
  if (!info["map_fnv1a64"].is_string()) throw InputError(field + ".map_fnv1a64", info["map_fnv1a64"].dump(), "must be a string");
  MapSnapshot s;
  s.newest_data_stamp = stampFromJson(info["newest_data_stamp"], field + ".newest_data_stamp");
  s.last_map_stamp = stampFromJson(info["last_map_stamp"], field + ".last_map_stamp");
  const size_t at = info_end + 1;
  const uint64_t expected = map_bytes.get<uint64_t>(), held = bytes.size() - at;
  if (held != expected)
    throw InputError(field, toText(held) + " map bytes",
                     held < expected ? "truncated: the description says " + toText(expected)
                                     : "damaged: " + toText(held - expected) + " bytes more than the description's " +
                                           toText(expected));
  const std::string sum = hex64(fnv1a64(bytes.data() + at, held));
  if (sum != info["map_fnv1a64"].get<std::string>())
    throw InputError(field + ".map_fnv1a64", info["map_fnv1a64"].get<std::string>(),
                     "damaged: the map's bytes sum to " + sum);
  s.map = OccupancyMap::fromFileBytes(bytes.substr(at), field, false, params);
  if (std::fabs(s.map.resolution() - params.resolution_m) > 1e-9 * params.resolution_m)
    throw InputError(field, "resolution " + toText(s.map.resolution()) + " m",
                     "differs from the service's " + toText(params.resolution_m) +
                         " m: move the snapshot away to start another map");
  s.map.setScans(scans.get<uint64_t>());
  return s;
}

MapSnapshot readMapSnapshot(const std::string& path, const MapParams& params) {
  return decodeMapSnapshot(readFile(path, "snapshot"), path, params);
}

}  // namespace plan3d::services
