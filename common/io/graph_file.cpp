#include "io/graph_file.hpp"

#include <cstring>

#include "core/error.hpp"
#include "core/files.hpp"

namespace plan3d {
namespace {

constexpr char kMagic[8] = {'P', '3', 'D', 'G', 'R', 'A', 'P', 'H'};


class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  void bytes(const std::vector<uint8_t>& b) {
    put<uint32_t>(static_cast<uint32_t>(b.size()));
    buf_.insert(buf_.end(), b.begin(), b.end());
  }
  void vec3(const Vec3& v) {
    put(v.x());
    put(v.y());
    put(v.z());
  }
  std::string& data() { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  Reader(const std::string& data, const std::string& path) : data_(data), path_(path) {}
  template <typename T>
  T get(const char* what) {
    if (pos_ + sizeof(T) > end_) fail(std::string("file ends inside ") + what + " (truncated)");
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::vector<uint8_t> bytes(const char* what) {
    const auto n = get<uint32_t>(what);
    if (n > end_ - pos_) fail(std::string("file ends inside ") + what + " (truncated)");
    std::vector<uint8_t> b(data_.begin() + pos_, data_.begin() + pos_ + n);
    pos_ += n;
    return b;
  }
  Vec3 vec3(const char* what) {
    const double x = get<double>(what), y = get<double>(what), z = get<double>(what);
    return Vec3(x, y, z);
  }
  void setEnd(size_t end) { end_ = end; }
  size_t pos() const { return pos_; }
  [[noreturn]] void fail(const std::string& why) const { throw InputError("graph file", path_, why); }
  void count(uint64_t n, uint64_t max, const char* what) const {
    if (n > max) fail(std::string("implausible ") + what + " count " + toText(n));
  }

 private:
  const std::string& data_;
  std::string path_;
  size_t pos_ = 0;
  size_t end_ = 0;
};

}  // namespace

uint64_t graphFileChecksum(const char* data, size_t n) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bit
  for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<uint8_t>(data[i])) * 1099511628211ull;
  return h;
}

void saveGraph(const ViewpointGraph& g, const std::string& path) {
  Writer w;
  w.data().append(kMagic, sizeof(kMagic));
  w.put<uint32_t>(kGraphFileVersion);
  w.put<uint64_t>(g.views.size());
  w.put<uint64_t>(g.edges.size());
  w.put<uint64_t>(g.rrt_paths.size());
  w.put<uint64_t>(g.voxel_centers_m.size());
  w.put<double>(g.voxel_size_m);
  w.put<uint64_t>(g.roi_nonfree_voxels);
  for (const ViewPose& v : g.views) {
    w.vec3(v.position_m);
    w.put(v.yaw_rad);
    w.put(v.pitch_rad);
  }
  for (const ViewObservations& o : g.observations) {
    w.put<float>(o.discount());
    w.bytes(o.encodedVoxels());
    w.bytes(o.encodedCoarse());
  }
  for (const GraphEdge& e : g.edges) {
    w.put(e.a);
    w.put(e.b);
    w.put(e.length_m);
    w.put(e.path);
  }
  for (const auto& p : g.rrt_paths) {
    w.put<uint32_t>(static_cast<uint32_t>(p.size()));
    for (const Vec3& q : p) w.vec3(q);
  }
  for (size_t i = 0; i < g.voxel_centers_m.size(); ++i) {
    w.put(g.voxel_centers_m[i].x());
    w.put(g.voxel_centers_m[i].y());
    w.put(g.voxel_centers_m[i].z());
    w.put<uint16_t>(i < g.voxel_observations.size() ? g.voxel_observations[i] : 0);
  }
  w.put<uint64_t>(graphFileChecksum(w.data().data(), w.data().size()));
  writeFileAtomic(path, [&](std::ostream& out) { out.write(w.data().data(), static_cast<std::streamsize>(w.data().size())); },
                  "graph file");
}

ViewpointGraph loadGraph(const std::string& path) { return graphFromBytes(readFile(path, "graph file"), path); }

ViewpointGraph graphFromBytes(const std::string& data, const std::string& path) {
  Reader r(data, path);
  if (data.size() < sizeof(kMagic) + 4 + 8 || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0)
    r.fail("not a plan3d graph file (bad magic)");
  uint64_t stored;
  std::memcpy(&stored, data.data() + data.size() - 8, 8);
  if (stored != graphFileChecksum(data.data(), data.size() - 8)) r.fail("checksum mismatch (corrupt or truncated file)");
  r.setEnd(data.size() - 8);
  r.get<uint64_t>("magic");
  const auto version = r.get<uint32_t>("version");
  if (version != kGraphFileVersion)
    r.fail("version " + toText(version) + " (this build reads version " + toText(kGraphFileVersion) + ")");
  ViewpointGraph g;
  const auto n = r.get<uint64_t>("counts"), m = r.get<uint64_t>("counts"), np = r.get<uint64_t>("counts"),
             nv = r.get<uint64_t>("counts");
  const uint64_t limit = data.size();  // every entry takes at least a byte
  r.count(n, limit, "view");
  r.count(m, limit, "edge");
  r.count(np, limit, "path");
  r.count(nv, limit, "voxel");
  g.voxel_size_m = r.get<double>("voxel size");
  if (!(g.voxel_size_m > 0) || !std::isfinite(g.voxel_size_m)) r.fail("voxel size " + toText(g.voxel_size_m));
  g.roi_nonfree_voxels = r.get<uint64_t>("ROI voxel count");
  g.views.resize(n);
  for (ViewPose& v : g.views) {
    v.position_m = r.vec3("views");
    v.yaw_rad = r.get<double>("views");
    v.pitch_rad = r.get<double>("views");
    if (!v.position_m.allFinite() || !std::isfinite(v.yaw_rad) || !std::isfinite(v.pitch_rad)) r.fail("a view is not finite");
  }
  g.observations.reserve(n);
  for (uint64_t i = 0; i < n; ++i) {
    const auto discount = r.get<float>("observations");
    auto voxels = r.bytes("observations");
    auto coarse = r.bytes("observations");
    try {
      g.observations.push_back(ViewObservations::fromEncoded(std::move(voxels), std::move(coarse), discount));
    } catch (const std::exception& e) {
      r.fail("observations of view " + toText(i) + ": " + e.what());
    }
    bool ok = true;
    g.observations.back().forEachVoxel([&](uint32_t id, float) { ok &= id < nv; });
    if (!ok) r.fail("observations of view " + toText(i) + " name a voxel beyond the " + toText(nv) + " stored");
  }
  g.edges.resize(m);
  for (GraphEdge& e : g.edges) {
    e.a = r.get<uint32_t>("edges");
    e.b = r.get<uint32_t>("edges");
    e.length_m = r.get<float>("edges");
    e.path = r.get<uint32_t>("edges");
    if (e.a >= n || e.b >= n || e.a == e.b) r.fail("an edge joins views " + toText(e.a) + " and " + toText(e.b));
    if (e.path != GraphEdge::kStraight && e.path >= np) r.fail("an edge names path " + toText(e.path));
    if (!(e.length_m >= 0) || !std::isfinite(e.length_m)) r.fail("an edge has length " + toText(e.length_m));
  }
  g.rrt_paths.resize(np);
  for (auto& p : g.rrt_paths) {
    const auto k = r.get<uint32_t>("paths");
    r.count(k, limit, "path point");
    p.resize(k);
    for (Vec3& q : p) q = r.vec3("paths");
  }
  g.voxel_centers_m.resize(nv);
  g.voxel_observations.resize(nv);
  for (uint64_t i = 0; i < nv; ++i) {
    const float x = r.get<float>("voxels"), y = r.get<float>("voxels"), z = r.get<float>("voxels");
    g.voxel_centers_m[i] = Eigen::Vector3f(x, y, z);
    g.voxel_observations[i] = r.get<uint16_t>("voxels");
  }
  if (r.pos() != data.size() - 8) r.fail("trailing bytes before the checksum");
  g.finalize();
  return g;
}

}  // namespace plan3d
