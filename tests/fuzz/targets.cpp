#include "targets.hpp"

#include <cstring>
#include <stdexcept>

#include "core/error.hpp"
#include "io/graph_file.hpp"
#include "io/json_io.hpp"
#include "io/plan_json.hpp"
#include "mapping/occupancy_map.hpp"
#include "mapping/voxel_changes.hpp"
#include "scoring/observations.hpp"

namespace plan3d::fuzz {

namespace {
bool strict_mode = false;
}
void setStrict(bool s) { strict_mode = s; }
bool strict() { return strict_mode; }

void fail(const std::string& target, const std::string& why) {
  throw std::logic_error("fuzz target " + target + ": " + why);
}

namespace {

std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// graph.bin. The input's last 8 bytes are replaced by the checksum of the rest, so that mutations
// reach the parser instead of stopping at the checksum (whose check is one comparison).
void graphFile(const uint8_t* data, size_t size) {
  std::string bytes = text(data, size);
  if (bytes.size() >= 8) {
    const uint64_t sum = graphFileChecksum(bytes.data(), bytes.size() - 8);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  }
  try {
    const ViewpointGraph g = graphFromBytes(bytes, "fuzz.bin");
    // What the loader promises: every edge joins views that exist, every observation names a
    // stored voxel (the optimisers index arrays with them).
    for (const GraphEdge& e : g.edges)
      if (e.a >= g.views.size() || e.b >= g.views.size()) fail("graph_file", "an edge names a missing view");
    for (const ViewObservations& o : g.observations)
      o.forEachVoxel([&](uint32_t id, float) {
        if (id >= g.voxel_centers_m.size()) fail("graph_file", "an observation names a missing voxel");
      });
  } catch (const InputError&) {
    if (strict()) throw;
  }
}

void planJson(const uint8_t* data, size_t size) {
  try {
    const Plan plan = planFromJson(parseJson(text(data, size), "fuzz plan"), "plan");
    // What was read must write again and read back the same viewpoints.
    const Plan again = planFromJson(planToJson(plan, {}), "plan");
    if (again.viewpoints.size() != plan.viewpoints.size() || again.segments.size() != plan.segments.size())
      fail("plan_json", "a written plan reads back differently");
  } catch (const InputError&) {
    if (strict()) throw;
  }
}

void siteJson(const uint8_t* data, size_t size) {
  try {
    const Site site = siteFromJson(parseJson(text(data, size), "fuzz site"), "site");
    if (site.has_roi) site.roi.check("site.roi");
    for (const Region& z : site.no_fly) z.check("site.no_fly");
  } catch (const InputError&) {
    if (strict()) throw;
  }
}

// VoxelChangeSet runs. A decoded stream re-encoded must decode to the same voxels.
void voxelChanges(const uint8_t* data, size_t size) {
  constexpr uint64_t kMaxVoxels = 4096;  // a sanitized run per input stays in microseconds
  try {
    VoxelChangeSet again;
    std::vector<uint64_t> first;
    VoxelChangeSet::decode(data, size, "occupancy_update.runs",
                           [&](const octomap::OcTreeKey& k, VoxelState s) {
                             first.push_back((VoxelChangeSet::index(k) << 2) | uint64_t(s));
                             again.add(k, s);
                           },
                           kMaxVoxels);
    const std::vector<uint8_t> encoded = again.encode();
    std::vector<uint64_t> second;
    VoxelChangeSet::decode(encoded.data(), encoded.size(), "re-encoded",
                           [&](const octomap::OcTreeKey& k, VoxelState s) {
                             second.push_back((VoxelChangeSet::index(k) << 2) | uint64_t(s));
                           });
    // decode yields index order; runs from outside may overlap only if gaps were negative, which
    // the format cannot express, so the two lists are equal.
    if (first != second) fail("voxel_changes", "a decoded stream re-encodes to other voxels");
  } catch (const InputError&) {
    if (strict()) throw;
  }
}

// A view's encoded observations (graph.bin, ScoredView): discount (float), the voxel stream's
// length (u32), the voxel stream, the coarse stream.
void viewObservations(const uint8_t* data, size_t size) {
  if (size < 8) {
    if (strict()) fail("view_observations", "shorter than its 8-byte header");
    return;
  }
  float discount;
  uint32_t n;
  std::memcpy(&discount, data, 4);
  std::memcpy(&n, data + 4, 4);
  data += 8;
  size -= 8;
  n = static_cast<uint32_t>(std::min<size_t>(n, size));
  std::vector<uint8_t> voxels(data, data + n), coarse(data + n, data + size);
  try {
    const ViewObservations o = ViewObservations::fromEncoded(voxels, coarse, discount);
    size_t count = 0;
    o.forEachVoxel([&](uint32_t, float) { ++count; });
    if (o.encodedVoxels() != voxels) fail("view_observations", "the stream changed while being read");
  } catch (const std::runtime_error&) {
    // fromEncoded's documented rejection (fail() throws a std::logic_error, which passes).
    if (strict()) throw;
  }
}

void octomapFile(const uint8_t* data, size_t size, bool binary) {
  try {
    const OccupancyMap map = OccupancyMap::fromFileBytes(text(data, size), "fuzz map", binary);
    // Use the tree as the planner would: walk its leaves, look voxels up.
    size_t leaves = 0;
    for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it) {
      if (map.state(it.getKey()) == VoxelState::kUnknown) fail("octomap", "a leaf reads back unknown");
      if (++leaves > 4096) break;
    }
  } catch (const InputError&) {
    if (strict()) throw;
  }
}
void octomapOt(const uint8_t* data, size_t size) { octomapFile(data, size, false); }
void octomapBt(const uint8_t* data, size_t size) { octomapFile(data, size, true); }

std::vector<Target> makeTargets() {
  std::vector<Target> t = {
      {"graph_file", "graph.bin: graphFromBytes (io/graph_file)", graphFile},
      {"plan_json", "plan.json: planFromJson (io/plan_json)", planJson},
      {"site_json", "site file: siteFromJson (io/json_io, as loadSite)", siteJson},
      {"voxel_changes", "VoxelChangeSet::decode (mapping/voxel_changes)", voxelChanges},
      {"view_observations", "ViewObservations::fromEncoded (scoring/observations)", viewObservations},
      {"octomap_ot", ".ot file: OccupancyMap::fromFileBytes (mapping/occupancy_map)", octomapOt},
      {"octomap_bt", ".bt file: OccupancyMap::fromFileBytes (mapping/occupancy_map)", octomapBt},
  };
  addDdsTargets(t);
  return t;
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> all = makeTargets();
  return all;
}

const Target* findTarget(const std::string& name) {
  for (const Target& t : targets())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace plan3d::fuzz
