#include "mapping/occupancy_map.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/timer.hpp"
#include "mapping/octree_data.hpp"
#include "mapping/voxel_grid.hpp"

namespace plan3d {
namespace {

// Local Morton code of a 4-bit coordinate (bit i -> bit 3i).
constexpr uint32_t kSpread4[16] = {0x000, 0x001, 0x008, 0x009, 0x040, 0x041, 0x048, 0x049,
                                   0x200, 0x201, 0x208, 0x209, 0x240, 0x241, 0x248, 0x249};

// The bricks one thread marked while walking its share of the rays. Bricks are found through a
// dense table over the scan's key bounds (a hash map only for scans too large for a table).
struct ThreadBricks {
  // Set once per scan, shared by all threads.
  const octomap::OcTreeKey* table_min = nullptr;  // brick coordinates of the table's corner
  Eigen::Vector3i table_dims{0, 0, 0};
  std::vector<VoxelBrick*> table;
  std::unordered_map<uint64_t, VoxelBrick*> index;
  std::deque<VoxelBrick> bricks;  // stable addresses
  uint64_t last_code = ~0ull;
  VoxelBrick* last = nullptr;

  VoxelBrick* create(uint64_t code) {
    VoxelBrick& b = bricks.emplace_back();
    b.brick_key = {static_cast<uint16_t>(code & 0xFFFF), static_cast<uint16_t>((code >> 16) & 0xFFFF),
                   static_cast<uint16_t>(code >> 32)};
    b.morton = morton3(b.brick_key[0], b.brick_key[1], b.brick_key[2]);
    return &b;
  }
  VoxelBrick* brickOf(const octomap::OcTreeKey& key) {
    const uint64_t code = (uint64_t(key[0] >> 4)) | (uint64_t(key[1] >> 4) << 16) |
                          (uint64_t(key[2] >> 4) << 32);
    if (code == last_code) return last;  // consecutive voxels of a ray share bricks
    VoxelBrick** slot;
    if (!table.empty()) {
      const int bx = (key[0] >> 4) - (*table_min)[0], by = (key[1] >> 4) - (*table_min)[1],
                bz = (key[2] >> 4) - (*table_min)[2];
      slot = &table[(static_cast<size_t>(bz) * table_dims.y() + by) * table_dims.x() + bx];
    } else {
      slot = &index[code];
    }
    if (*slot == nullptr) *slot = create(code);
    last_code = code;
    last = *slot;
    return last;
  }
  static unsigned bitOf(const octomap::OcTreeKey& key) {
    return kSpread4[key[0] & 15] | (kSpread4[key[1] & 15] << 1) | (kSpread4[key[2] & 15] << 2);
  }
  void mark(const octomap::OcTreeKey& key, bool hit) {
    VoxelBrick* b = brickOf(key);
    const unsigned bit = bitOf(key);
    (hit ? b->hit : b->miss)[bit / 64] |= 1ull << (bit % 64);
  }
};

// Calls free_voxel(key) for the voxels a ray passes from origin up to (not including) the end
// voxel, until it returns false. The same traversal, with the same float/double arithmetic, as OctoMap's computeRayKeys
// (Amanatides & Woo), so that the voxels are exactly OctoMap's; inlined to skip its key buffer.
template <typename F>
bool walkRay(const ObservedOcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
             F&& free_voxel) {
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return true;
  if (!free_voxel(key_origin)) return true;
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  octomap::OcTreeKey current = key_origin;
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double border = tree.keyToCoord(current[i]);
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  while (true) {
    unsigned dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    current[dim] += step[dim];
    t_max[dim] += t_delta[dim];
    if (current == key_end) break;
    // Past the end point without meeting its voxel (rounding): stop as OctoMap does.
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) break;
    if (!free_voxel(current)) break;
  }
  return true;
}

}  // namespace

const char* toString(VoxelState s) {
  switch (s) {
    case VoxelState::kUnknown: return "unknown";
    case VoxelState::kFree: return "free";
    case VoxelState::kOccupied: return "occupied";
  }
  return "?";
}

void MapParams::check() const {
  requireInRange(resolution_m, 0.01, 10.0, "map.resolution");
  requireInRange(prob_hit, 0.5 + 1e-9, 1.0 - 1e-9, "map.prob_hit");
  requireInRange(prob_miss, 1e-9, 0.5 - 1e-9, "map.prob_miss");
  requireInRange(clamp_min, 1e-9, 0.5, "map.clamp_min");
  requireInRange(clamp_max, 0.5, 1.0 - 1e-9, "map.clamp_max");
  requireInRange(free_below, clamp_min, 0.5, "map.free_below");
  requirePositive(max_range_m, "map.max_range");
  if (bounded) bounds.check("map.bounds");
}

void ScanPoints::check(const std::string& field) const {
  if (origins_m.size() != 1 && origins_m.size() != points_m.size()) {
    throw InputError(field + ".origins", toText(origins_m.size()),
                     "need one origin or one per point (" + toText(points_m.size()) + " points)");
  }
  for (size_t i = 0; i < origins_m.size(); ++i) {
    if (!origins_m[i].allFinite())
      throw InputError(field + ".origins[" + toText(i) + "]", "non-finite", "must be finite");
  }
  for (size_t i = 0; i < points_m.size(); ++i) {
    if (!points_m[i].allFinite())
      throw InputError(field + ".points[" + toText(i) + "]", "non-finite", "must be finite");
  }
}

ScanPoints pointsFromDepth(const PosedDepth& image) {
  ScanPoints scan;
  const Eigen::Matrix3d rot = image.world_from_camera.linear();
  const Vec3 t = image.world_from_camera.translation();
  scan.origins_m.push_back(t.cast<float>());
  scan.points_m.reserve(image.depth.depth_m.size());
  for (int v = 0; v < image.depth.height_px; ++v) {
    for (int u = 0; u < image.depth.width_px; ++u) {
      const float z = image.depth.at(u, v);
      if (!(z > 0.f) || !std::isfinite(z)) continue;
      scan.points_m.push_back((rot * (image.intrinsics.rayCamera(u, v) * z) + t).cast<float>());
    }
  }
  return scan;
}

void configureTree(octomap::OcTree& tree, const MapParams& p) {
  tree.setProbHit(p.prob_hit);
  tree.setProbMiss(p.prob_miss);
  tree.setClampingThresMin(p.clamp_min);
  tree.setClampingThresMax(p.clamp_max);
  tree.setOccupancyThres(p.free_below);
}

namespace {
void configureObserved(ObservedOcTree& tree, const MapParams& p) {
  tree.setProbHit(p.prob_hit);
  tree.setProbMiss(p.prob_miss);
  tree.setClampingThresMin(p.clamp_min);
  tree.setClampingThresMax(p.clamp_max);
  // "Occupied" in OctoMap's sense = not free in Plan3D's: anything at or above free_below.
  tree.setOccupancyThres(p.free_below);
}
}  // namespace

OccupancyMap::OccupancyMap(const MapParams& params) : params_(params) {
  params_.check();
  tree_ = std::make_unique<ObservedOcTree>(params_.resolution_m);
  configureObserved(*tree_, params_);
}

void OccupancyMap::integrate(const ScanPoints& scan, IntegrationTimes* times, std::vector<VoxelChange>* changes) {
  scan.check("scan");
  Stopwatch watch;
  const ObservedOcTree& tree = *tree_;
  const float max_range = static_cast<float>(params_.max_range_m);
  // Optional integration bounds, as an inclusive key box.
  const bool bounded = params_.bounded;
  octomap::OcTreeKey bmin(0, 0, 0), bmax(UINT16_MAX, UINT16_MAX, UINT16_MAX);
  if (bounded) {
    tree.coordToKeyChecked(octomap::point3d(params_.bounds.min_m.x(), params_.bounds.min_m.y(), params_.bounds.min_m.z()), bmin);
    tree.coordToKeyChecked(octomap::point3d(params_.bounds.max_m.x(), params_.bounds.max_m.y(), params_.bounds.max_m.z()), bmax);
  }
  auto inBounds = [&](const octomap::OcTreeKey& k) {
    return k[0] >= bmin[0] && k[0] <= bmax[0] && k[1] >= bmin[1] && k[1] <= bmax[1] && k[2] >= bmin[2] && k[2] <= bmax[2];
  };

  // The scan's key bounds: a dense brick table per thread when they are small enough.
  octomap::OcTreeKey kmin(UINT16_MAX, UINT16_MAX, UINT16_MAX), kmax(0, 0, 0);
  auto extend = [&](const Eigen::Vector3f& p) {
    octomap::OcTreeKey k;
    if (!tree.coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), k)) return;
    for (int i = 0; i < 3; ++i) {
      kmin[i] = std::min(kmin[i], k[i]);
      kmax[i] = std::max(kmax[i], k[i]);
    }
  };
  for (const auto& o : scan.origins_m) {
    extend(o - Eigen::Vector3f::Constant(max_range));
    extend(o + Eigen::Vector3f::Constant(max_range));
  }
  if (bounded) {
    for (int i = 0; i < 3; ++i) {
      kmin[i] = std::max(kmin[i], bmin[i]);
      kmax[i] = std::min(kmax[i], bmax[i]);
    }
  }
  octomap::OcTreeKey table_min;
  Eigen::Vector3i table_dims(0, 0, 0);
  for (int i = 0; i < 3; ++i) {
    table_min[i] = kmin[i] >> 4;
    table_dims[i] = kmin[i] <= kmax[i] ? (kmax[i] >> 4) - table_min[i] + 1 : 0;
  }
  const double table_size = double(table_dims.x()) * table_dims.y() * table_dims.z();
  const bool use_table = scan.origins_m.size() == 1 && table_size > 0 && table_size <= (1 << 22);
  tbb::enumerable_thread_specific<ThreadBricks> locals([&] {
    ThreadBricks t;
    if (use_table) {
      t.table_min = &table_min;
      t.table_dims = table_dims;
      t.table.assign(static_cast<size_t>(table_size), nullptr);
    }
    return t;
  });

  // 1. Ray keys, in parallel; each thread marks its own bricks. The arithmetic mirrors
  //    OccupancyOcTreeBase::computeUpdate (float point3d, the same range test) so that the
  //    result equals insertPointCloud's.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, scan.points_m.size(), 2048), [&](const auto& r) {
    ThreadBricks& local = locals.local();
    bool was_inside = false;
    auto free_voxel = [&](const octomap::OcTreeKey& k) {
      if (!bounded) {
        local.mark(k, false);
        return true;
      }
      const bool inside = inBounds(k);
      if (inside) {
        local.mark(k, false);
      } else if (was_inside) {
        return false;  // left the (convex) bounds: the rest of the ray is outside too
      }
      was_inside = inside;
      return true;
    };
    for (size_t i = r.begin(); i < r.end(); ++i) {
      was_inside = false;
      const Eigen::Vector3f& o = scan.originOf(i);
      const Eigen::Vector3f& q = scan.points_m[i];
      const octomap::point3d origin(o.x(), o.y(), o.z());
      const octomap::point3d p(q.x(), q.y(), q.z());
      if ((p - origin).norm() <= max_range) {
        walkRay(tree, origin, p, free_voxel);
        octomap::OcTreeKey key;
        if (tree.coordToKeyChecked(p, key) && (!bounded || inBounds(key))) local.mark(key, true);
      } else {
        const octomap::point3d new_end = origin + (p - origin).normalized() * max_range;
        walkRay(tree, origin, new_end, free_voxel);
      }
    }
  });

  if (times) times->rays_s += watch.seconds();
  watch.reset();
  // 2. Merge the threads' bricks in Morton order; a hit wins over a miss.
  std::vector<VoxelBrick*> all;
  for (ThreadBricks& local : locals) {
    for (VoxelBrick& b : local.bricks) all.push_back(&b);
  }
  tbb::parallel_sort(all.begin(), all.end(),
                     [](const VoxelBrick* a, const VoxelBrick* b) { return a->morton < b->morton; });
  std::vector<const VoxelBrick*> unique;
  unique.reserve(all.size());
  for (size_t i = 0; i < all.size();) {
    VoxelBrick* head = all[i];
    size_t j = i + 1;
    for (; j < all.size() && all[j]->morton == head->morton; ++j) {
      for (unsigned w = 0; w < VoxelBrick::kWords; ++w) {
        head->hit[w] |= all[j]->hit[w];
        head->miss[w] |= all[j]->miss[w];
      }
    }
    unique.push_back(head);
    i = j;
  }
  tbb::parallel_for(size_t(0), unique.size(), [&](size_t i) {
    auto* b = const_cast<VoxelBrick*>(unique[i]);
    for (unsigned w = 0; w < VoxelBrick::kWords; ++w) b->miss[w] &= ~b->hit[w];
  });

  if (times) {
    times->merge_s += watch.seconds();
    times->bricks += unique.size();
  }
  watch.reset();
  // The updated voxels' states before the update, if changes are wanted.
  std::vector<std::vector<VoxelChange>> per_brick;
  if (changes) {
    per_brick.resize(unique.size());
    tbb::parallel_for(size_t(0), unique.size(), [&](size_t i) {
      const VoxelBrick& b = *unique[i];
      for (unsigned w = 0; w < VoxelBrick::kWords; ++w) {
        uint64_t bits = b.hit[w] | b.miss[w];
        while (bits) {
          const unsigned bit = w * 64 + static_cast<unsigned>(__builtin_ctzll(bits));
          bits &= bits - 1;
          // Local Morton code back to coordinates.
          unsigned x = 0, y = 0, z = 0;
          for (unsigned k = 0; k < 4; ++k) {
            x |= ((bit >> (3 * k)) & 1u) << k;
            y |= ((bit >> (3 * k + 1)) & 1u) << k;
            z |= ((bit >> (3 * k + 2)) & 1u) << k;
          }
          const octomap::OcTreeKey key(static_cast<uint16_t>((b.brick_key[0] << 4) | x),
                                       static_cast<uint16_t>((b.brick_key[1] << 4) | y),
                                       static_cast<uint16_t>((b.brick_key[2] << 4) | z));
          per_brick[i].push_back({key, state(key), VoxelState::kUnknown});
        }
      }
    });
  }
  // 3. One descent of the tree for all updates.
  tree_->applyBricks(unique);
  if (changes) {
    tbb::parallel_for(size_t(0), per_brick.size(), [&](size_t i) {
      for (VoxelChange& c : per_brick[i]) c.after = state(c.key);
    });
    for (auto& v : per_brick)
      for (const VoxelChange& c : v)
        if (c.before != c.after) changes->push_back(c);
  }
  if (times) times->update_s += watch.seconds();
  ++scans_;
}

OccupancyMap OccupancyMap::clone() const {
  OccupancyMap copy(params_);
  copy.tree_->copyFrom(*tree_);
  copy.scans_ = scans_;
  return copy;
}

void OccupancyMap::setState(const octomap::OcTreeKey& key, VoxelState s) {
  const ObservedNode* node = tree_->search(key);
  const VoxelState now = node ? classify(*node) : VoxelState::kUnknown;
  if (now == s) return;
  if (s == VoxelState::kUnknown) {
    tree_->deleteVoxel(key);
    return;
  }
  const uint16_t observations = std::max<uint16_t>(node ? node->observations() : 0, 1);
  float log_odds = tree_->getClampingThresMaxLog();
  if (s == VoxelState::kFree) {
    // Free is strictly below the threshold (isNodeOccupied is >=).
    const float threshold = tree_->getOccupancyThresLog();
    log_odds = std::min(tree_->getClampingThresMinLog(), std::nextafter(threshold, -std::numeric_limits<float>::infinity()));
  } else if (log_odds < tree_->getOccupancyThresLog()) {
    log_odds = tree_->getOccupancyThresLog();
  }
  tree_->setVoxel(key, log_odds, observations);
}

VoxelState OccupancyMap::state(const octomap::OcTreeKey& key) const {
  const ObservedNode* node = tree_->search(key);
  return node ? classify(*node) : VoxelState::kUnknown;
}

VoxelState OccupancyMap::state(const Vec3& p) const {
  octomap::OcTreeKey key;
  if (!tree_->coordToKeyChecked(p.x(), p.y(), p.z(), key)) return VoxelState::kUnknown;
  return state(key);
}

uint16_t OccupancyMap::observations(const octomap::OcTreeKey& key) const {
  const ObservedNode* node = tree_->search(key);
  return node ? node->observations() : 0;
}

VoxelCounts OccupancyMap::counts(const Region& region) const {
  const VoxelGrid grid = VoxelGrid::fromMap(*this, region.bounds());
  VoxelCounts c;
  const Eigen::Vector3i n = grid.dims();
  for (int z = 0; z < n.z(); ++z) {
    for (int y = 0; y < n.y(); ++y) {
      for (int x = 0; x < n.x(); ++x) {
        if (region.kind != Region::Kind::kBox && !region.contains(grid.center(x, y, z))) continue;
        switch (grid.at(x, y, z)) {
          case VoxelState::kFree: ++c.free; break;
          case VoxelState::kOccupied: ++c.occupied; break;
          case VoxelState::kUnknown: ++c.unknown; break;
        }
      }
    }
  }
  return c;
}

void OccupancyMap::save(const std::string& path) const {
  writeFileAtomic(path, [&](std::ostream& out) {
    if (!tree_->write(out)) throw InputError("map file", path, "OctoMap could not write the tree");
  }, "map file");
}

namespace {
// An output stream buffer that appends to a string (its capacity is the caller's to reserve).
class AppendBuf : public std::streambuf {
 public:
  explicit AppendBuf(std::string* out) : out_(out) {}

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    out_->append(s, static_cast<size_t>(n));
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) out_->push_back(traits_type::to_char_type(c));
    return traits_type::not_eof(c);
  }

 private:
  std::string* out_;
};
}  // namespace

void OccupancyMap::appendFileBytes(std::string* out) const {
  AppendBuf buf(out);
  std::ostream stream(&buf);
  if (!tree_->write(stream) || !stream) throw InputError("map", "", "OctoMap could not write the tree");
}

std::string OccupancyMap::fileBytes() const {
  std::string out;
  appendFileBytes(&out);
  return out;
}

OccupancyMap OccupancyMap::load(const std::string& path, const MapParams& params) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError("map file", path, "no such file");
  const bool binary = path.size() >= 3 && path.substr(path.size() - 3) == ".bt";
  return fromFileBytes(readFile(path, "map file"), path, binary, params);
}

namespace {

// The header of an OctoMap file (AbstractOcTree::readHeader's keys): the first line, then "key
// value" lines until "data" (comments start with '#'; other keys are skipped as OctoMap does).
// Parsed here rather than by OctoMap so that what is checked is what is read.
struct OctreeFileHeader {
  std::string id;
  double resolution_m = 0;
  size_t data_offset = 0;
};

OctreeFileHeader readOctreeHeader(const std::string& bytes, const std::string& first_line, const std::string& name,
                                  bool needs_id) {
  OctreeFileHeader h;
  size_t pos = 0;
  auto nextLine = [&](std::string* line) {
    if (pos >= bytes.size()) return false;
    const size_t end = std::min(bytes.find('\n', pos), bytes.size());
    if (end - pos > 1024) throw InputError("map file", name, "header line longer than 1024 bytes");
    *line = bytes.substr(pos, end - pos);
    if (!line->empty() && line->back() == '\r') line->pop_back();
    pos = end + 1;
    return true;
  };
  std::string line;
  if (!nextLine(&line) || line.compare(0, first_line.size(), first_line) != 0)
    throw InputError("map file", name, "not an OctoMap file (its first line is not \"" + first_line + "\")");
  bool has_res = false;
  for (;;) {
    if (!nextLine(&line)) throw InputError("map file", name, "header without a \"data\" line");
    std::istringstream in(line);
    std::string key;
    if (!(in >> key) || key[0] == '#') continue;
    if (key == "data") break;
    std::string value, extra;
    if (!(in >> value) || (in >> extra))
      throw InputError("map file." + key, line, "a header line is \"key value\"");
    if (key == "id") {
      h.id = value;
    } else if (key == "res") {
      char* end = nullptr;
      h.resolution_m = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !(h.resolution_m > 0) || !std::isfinite(h.resolution_m))
        throw InputError("map file.res", value, "must be a positive number (m)");
      has_res = true;
    }
  }
  if (!has_res) throw InputError("map file.res", "missing", "the header needs the resolution");
  if (needs_id && h.id.empty()) throw InputError("map file.id", "missing", "the header needs the tree type");
  h.data_offset = std::min(pos, bytes.size());
  return h;
}

}  // namespace

OccupancyMap OccupancyMap::fromFileBytes(const std::string& bytes, const std::string& name, bool binary,
                                         const MapParams& params) {
  MapParams p = params;
  const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
  if (binary) {
    const OctreeFileHeader h = readOctreeHeader(bytes, "# Octomap OcTree binary file", name, false);
    // The binary form holds states only, the same for every tree type: any id reads as an OcTree
    // (as OctoMap's readBinary does).
    if (bytes.size() > h.data_offset)  // no data: an empty tree
      checkOctreeBinaryData(data + h.data_offset, bytes.size() - h.data_offset, "map file data");
    p.resolution_m = h.resolution_m;
    octomap::OcTree plain(p.resolution_m);  // leaves read back at OctoMap's default clamping bounds
    if (bytes.size() > h.data_offset) {
      std::istringstream in(bytes.substr(h.data_offset));
      if (!plain.readBinaryData(in)) throw InputError("map file", name, "not a readable OctoMap .bt file");
    }
    OccupancyMap map(p);
    map.tree_->assignFrom(plain, 1);
    return map;
  }
  const OctreeFileHeader h = readOctreeHeader(bytes, "# Octomap OcTree file", name, true);
  const bool observed = h.id == "ObservedOcTree";
  if (!observed && h.id != "OcTree")
    throw InputError("map file.id", h.id, "must be ObservedOcTree or OcTree (the tree types plan3d reads)");
  // ObservedNode: log-odds then a 16-bit count; an OcTreeNode: log-odds only.
  const size_t payload = observed ? sizeof(float) + sizeof(uint16_t) : sizeof(float);
  const bool has_data = bytes.size() > h.data_offset;
  if (has_data) checkOctreeFullData(data + h.data_offset, bytes.size() - h.data_offset, payload, "map file data");
  p.resolution_m = h.resolution_m;
  OccupancyMap map(p);
  if (!has_data) return map;  // an empty tree, as OctoMap writes one
  std::istringstream in(bytes.substr(h.data_offset));
  if (observed) {
    auto tree = std::make_unique<ObservedOcTree>(p.resolution_m);
    if (!tree->readData(in)) throw InputError("map file", name, "not a readable OctoMap .ot file");
    map.tree_ = std::move(tree);
    configureObserved(*map.tree_, p);
  } else {
    octomap::OcTree plain(p.resolution_m);
    if (!plain.readData(in)) throw InputError("map file", name, "not a readable OctoMap .ot file");
    map.tree_->assignFrom(plain, 1);
  }
  return map;
}

}  // namespace plan3d
