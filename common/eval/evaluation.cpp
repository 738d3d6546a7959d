#include "eval/evaluation.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <climits>
#include <cmath>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "core/error.hpp"

namespace plan3d {
namespace {

// Cell keys: 21 bits per axis around the origin (cells of a few cm: +-50 km at 5 cm).
constexpr int64_t kOffset = 1 << 20;
int64_t keyOf(const Eigen::Vector3i& c) {
  return ((c.x() + kOffset) << 42) | ((c.y() + kOffset) << 21) | (c.z() + kOffset);
}
// Fibonacci hashing of a cell key to `bits` bits: the product's top bits mix all of the key's.
size_t hashSlot(int64_t key, int bits) { return static_cast<uint64_t>(key) * 0x9E3779B97F4A7C15ull >> (64 - bits); }
Eigen::Vector3i cellOf(const Eigen::Vector3f& p, double inv_cell) {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inv_cell)), static_cast<int>(std::floor(p.y() * inv_cell)),
                         static_cast<int>(std::floor(p.z() * inv_cell)));
}

// Points bucketed by cell, for "is there a point within r" queries (cell size >= r).
class PointHash {
 public:
  PointHash(const PointCloud& points, double cell) : inv_(1.0 / cell), points_(points) {
    order_.resize(points.size());
    std::vector<int64_t> keys(points.size());
    tbb::parallel_for(size_t(0), points.size(), [&](size_t i) { keys[i] = keyOf(cellOf(points[i], inv_)); });
    for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<uint32_t>(i);
    tbb::parallel_sort(order_.begin(), order_.end(),
                       [&](uint32_t a, uint32_t b) { return keys[a] < keys[b] || (keys[a] == keys[b] && a < b); });
    ranges_.reserve(points.size() / 2 + 1);
    for (size_t i = 0; i < order_.size();) {
      size_t j = i;
      while (j < order_.size() && keys[order_[j]] == keys[order_[i]]) ++j;
      ranges_.emplace(keys[order_[i]], std::make_pair(static_cast<uint32_t>(i), static_cast<uint32_t>(j)));
      i = j;
    }
  }
  bool anyWithin(const Eigen::Vector3f& p, float r) const {
    const float r2 = r * r;
    return visitNeighbourCells(p, [&](uint32_t i) { return (points_[i] - p).squaredNorm() <= r2; });
  }
  float nearestWithinCells(const Eigen::Vector3f& p, uint32_t self) const {
    float best = INFINITY;
    visitNeighbourCells(p, [&](uint32_t i) {
      if (i != self) best = std::min(best, (points_[i] - p).squaredNorm());
      return false;
    });
    return std::sqrt(best);
  }

 private:
  // Calls f(point index) for every point in p's cell and the 26 around it, until f returns true;
  // returns whether it did.
  template <typename F>
  bool visitNeighbourCells(const Eigen::Vector3f& p, F&& f) const {
    const Eigen::Vector3i c = cellOf(p, inv_);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = ranges_.find(keyOf(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == ranges_.end()) continue;
          for (uint32_t k = it->second.first; k < it->second.second; ++k)
            if (f(order_[k])) return true;
        }
    return false;
  }

  double inv_;
  const PointCloud& points_;
  std::vector<uint32_t> order_;
  std::unordered_map<int64_t, std::pair<uint32_t, uint32_t>> ranges_;
};

// Key -> index, open addressing with linear probing: the fusion's neighbourhood test looks up 27
// cells per cell, and std::unordered_map's node chasing was most of the fusion's time.
class CellIndex {
 public:
  explicit CellIndex(const std::vector<int64_t>& keys) {
    size_t cap = 16;
    int bits = 4;
    while (cap < 2 * keys.size()) cap *= 2, ++bits;
    mask_ = cap - 1;
    bits_ = bits;
    slots_.assign(cap, {kEmpty, 0});
    for (size_t i = 0; i < keys.size(); ++i) {
      size_t h = slot(keys[i]);
      while (slots_[h].first != kEmpty) h = (h + 1) & mask_;
      slots_[h] = {keys[i], static_cast<uint32_t>(i)};
    }
  }
  /// The index of key, or -1.
  int64_t find(int64_t key) const {
    for (size_t h = slot(key);; h = (h + 1) & mask_) {
      if (slots_[h].first == key) return slots_[h].second;
      if (slots_[h].first == kEmpty) return -1;
    }
  }

 private:
  static constexpr int64_t kEmpty = INT64_MIN;  // no cell key: keys are non-negative
  size_t slot(int64_t key) const { return hashSlot(key, bits_); }
  size_t mask_ = 0;
  int bits_ = 4;
  std::vector<std::pair<int64_t, uint32_t>> slots_;
};

}  // namespace

void FusionParams::check() const {
  requirePositive(max_distance_m, "fusion.max_distance");
  requireInRange(max_incidence_deg, 0.0, 90.0, "fusion.max_incidence");
  requirePositive(agree_radius_m, "fusion.agree_radius");
  requireInRange(noise_per_m2, 0.0, 1.0, "fusion.noise");
  requireInRange(precise_sigma_m, 0.0, 10.0, "fusion.precise_sigma");
  requireInRange(noisy_reach_m, 1e-3, 10.0, "fusion.noisy_reach");
  if (min_views < 1 || min_views > 64) throw InputError("fusion.min_views", toText(min_views), "must be within [1, 64]");
  if (pixel_stride < 1 || pixel_stride > 64)
    throw InputError("fusion.pixel_stride", toText(pixel_stride), "must be within [1, 64]");
  if (batch_images < 1 || batch_images > 100000)
    throw InputError("fusion.batch_images", toText(batch_images), "must be within [1, 100000]");
}

void EvalParams::check() const {
  requireInRange(voxel_m, 1e-3, 10.0, "eval.voxel");
  requireInRange(delta_m, 1e-3, 10.0, "eval.delta");
  requireInRange(gt_spacing_m, 1e-4, 1.0, "eval.gt_spacing");
  fusion.check();
  camera.check("eval.camera");
}

void addStereoNoise(DepthImage& depth, double noise_per_m2, uint64_t seed) {
  requireInRange(noise_per_m2, 0.0, 1.0, "depth_noise_per_m2");
  if (noise_per_m2 == 0) return;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (float& z : depth.depth_m) {
    if (!(z > 0)) continue;
    const double noisy = z + stereoDepthSigma(noise_per_m2, z) * unit(rng);
    z = noisy > 0 ? static_cast<float>(noisy) : 0.f;
  }
}

PointCloud fuseViews(const MeshRaycaster& scene, const std::vector<ViewPose>& views, const EvalParams& params,
                     size_t* raw_points) {
  params.check();
  const FusionParams& f = params.fusion;
  const double inv_cell = 1.0 / f.agree_radius_m;
  const double cos_max = std::cos(degToRad(f.max_incidence_deg));
  const CameraIntrinsics& cam = params.camera;
  // Measurements fall in two tiers by their expected error: precise (sigma <= precise_sigma_m)
  // and noisy. Agreement counts images of both; a cell's point is the mean of its precise
  // measurements if it has any, else of its noisy ones.
  constexpr int kTiers = 2;
  struct Sum {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // Eigen leaves vectors uninitialised otherwise
    double sigma_sum_m = 0;
    uint32_t count = 0;
    void add(const Sum& o) {
      sum += o.sum;
      sigma_sum_m += o.sigma_sum_m;
      count += o.count;
    }
  };
  struct Cell {
    Sum tier[kTiers];
    uint32_t views[4] = {UINT32_MAX, UINT32_MAX, UINT32_MAX, UINT32_MAX};  // distinct images, first ones
    uint8_t distinct = 0;
  };
  using ImageCell = std::array<Sum, kTiers>;
  // Cells are merged in shards (by a hash of the key), in parallel, each in image order.
  constexpr int kShardBits = 5;
  auto shardOf = [](int64_t key) { return hashSlot(key, kShardBits); };
  std::vector<std::unordered_map<int64_t, Cell>> shards(1 << kShardBits);
  std::atomic<size_t> raw{0};
  // Images go in batches: each batch's per-image cells are merged into the shards (in image
  // order, so every sum is the same as in one pass) and freed before the next batch. All images'
  // cells at once took 13.4 GB at 893 captures (street, 2390 m), and a bench was OOM-killed.
  const size_t batch = static_cast<size_t>(f.batch_images);
  for (size_t b0 = 0; b0 < views.size(); b0 += batch) {
    const size_t b1 = std::min(views.size(), b0 + batch);
    // Per image of the batch and shard: its cells (key -> sums), built in parallel over images.
    std::vector<std::array<std::vector<std::pair<int64_t, ImageCell>>, (1 << kShardBits)>> per_image(b1 - b0);
    tbb::parallel_for(b0, b1, [&](size_t i) {
      const Eigen::Isometry3d t = views[i].worldFromCamera();
      const DepthNormalImage img = scene.renderDepthNormal(cam, t, f.max_distance_m * 2);
      // The image's measurements, sorted by cell and summed per cell (sorting beats a hash map here).
      struct Measurement {
        int64_t key;
        Vec3 p;
        float sigma_m;
        uint8_t tier;
      };
      std::vector<Measurement> ms;
      ms.reserve(static_cast<size_t>(cam.width_px) * cam.height_px / (f.pixel_stride * f.pixel_stride) + 1);
      std::mt19937_64 rng(f.seed * 1000003 + i);
      std::normal_distribution<double> unit(0.0, 1.0);
      size_t n = 0;
      for (int v = 0; v < cam.height_px; v += f.pixel_stride) {
        for (int u = 0; u < cam.width_px; u += f.pixel_stride) {
          const float z = img.depth.at(u, v);
          if (!(z > 0)) continue;
          const Vec3 ray = t.linear() * cam.rayCamera(u, v);
          const double dist = z * ray.norm();
          if (dist > f.max_distance_m) continue;
          const Eigen::Vector3f& normal = img.normal[static_cast<size_t>(v) * cam.width_px + u];
          const double cos_incidence = std::abs(normal.cast<double>().dot(ray / ray.norm()));
          if (cos_incidence < cos_max) continue;  // too grazing
          // Depth error sigma_z; the point moves by sigma_z * |ray| (the ray has z = 1).
          const double sigma_z = stereoDepthSigma(f.noise_per_m2, z, cos_incidence);
          const double sigma_m = sigma_z * ray.norm();
          const double depth = f.noise_per_m2 > 0 ? z + sigma_z * unit(rng) : z;
          const Vec3 p = t.translation() + ray * depth;
          ms.push_back({keyOf(cellOf(p.cast<float>(), inv_cell)), p, static_cast<float>(sigma_m),
                        static_cast<uint8_t>(sigma_m <= f.precise_sigma_m ? 0 : 1)});
          ++n;
        }
      }
      raw += n;
      // Stable: a cell's sums in pixel order, the same on every run. Shards then come out in key
      // order (the merge's deterministic order).
      std::stable_sort(ms.begin(), ms.end(), [](const Measurement& a, const Measurement& b) { return a.key < b.key; });
      for (size_t j = 0; j < ms.size();) {
        const int64_t key = ms[j].key;
        ImageCell cell;
        for (; j < ms.size() && ms[j].key == key; ++j) {
          Sum& c = cell[ms[j].tier];
          c.sum += ms[j].p;
          c.sigma_sum_m += ms[j].sigma_m;
          ++c.count;
        }
        per_image[i - b0][shardOf(key)].emplace_back(key, cell);
      }
    });
    tbb::parallel_for(size_t(0), shards.size(), [&](size_t sh) {
      std::unordered_map<int64_t, Cell>& all = shards[sh];
      for (size_t j = 0; j < per_image.size(); ++j) {
        for (const auto& [key, sc] : per_image[j][sh]) {
          Cell& c = all[key];
          for (int tier = 0; tier < kTiers; ++tier) c.tier[tier].add(sc[tier]);
          if (c.distinct < 4) c.views[c.distinct++] = static_cast<uint32_t>(b0 + j);
        }
        per_image[j][sh].clear();
        per_image[j][sh].shrink_to_fit();
      }
    });
  }
  if (raw_points) *raw_points = raw;
  // Keep a cell when its neighbourhood holds points of min_views different images.
  std::vector<std::pair<int64_t, const Cell*>> cells;
  size_t cell_count = 0;
  for (const auto& all : shards) cell_count += all.size();
  cells.reserve(cell_count);
  for (const auto& all : shards)
    for (const auto& kv : all) cells.emplace_back(kv.first, &kv.second);
  tbb::parallel_sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<int64_t> cell_keys(cells.size());
  for (size_t k = 0; k < cells.size(); ++k) cell_keys[k] = cells[k].first;
  const CellIndex index(cell_keys);
  std::vector<uint8_t> keep(cells.size(), 0);
  tbb::parallel_for(size_t(0), cells.size(), [&](size_t k) {
    const int64_t key = cells[k].first;
    const Eigen::Vector3i c(static_cast<int>((key >> 42) - kOffset), static_cast<int>(((key >> 21) & 0x1FFFFF) - kOffset),
                            static_cast<int>((key & 0x1FFFFF) - kOffset));
    uint32_t seen[64];
    int distinct = 0;
    // The cell itself first: on a surface most cells hold enough images alone (one lookup, not 27).
    const Cell& own = *cells[k].second;
    for (uint8_t q = 0; q < own.distinct; ++q) seen[distinct++] = own.views[q];
    if (distinct >= f.min_views) {
      keep[k] = 1;
      return;
    }
    for (int dz = -1; dz <= 1 && distinct < f.min_views; ++dz)
      for (int dy = -1; dy <= 1 && distinct < f.min_views; ++dy)
        for (int dx = -1; dx <= 1 && distinct < f.min_views; ++dx) {
          const int64_t at = index.find(keyOf(c + Eigen::Vector3i(dx, dy, dz)));
          if (at < 0) continue;
          const Cell* n = cells[static_cast<size_t>(at)].second;
          for (uint8_t q = 0; q < n->distinct && distinct < f.min_views; ++q) {
            const uint32_t v = n->views[q];
            if (std::find(seen, seen + distinct, v) == seen + distinct) seen[distinct++] = v;
          }
        }
    keep[k] = distinct >= f.min_views;
  });
  PointCloud fused, noisy;
  std::vector<float> noisy_sigma_m;
  for (size_t k = 0; k < cells.size(); ++k) {
    if (!keep[k]) continue;
    const Sum& precise = cells[k].second->tier[0];
    const Sum& rough = cells[k].second->tier[1];
    if (precise.count > 0) {
      fused.push_back((precise.sum / precise.count).cast<float>());
    } else {
      noisy.push_back((rough.sum / rough.count).cast<float>());
      noisy_sigma_m.push_back(static_cast<float>(rough.sigma_sum_m / rough.count));
    }
  }
  // A noisy point adds only where no precise point lies within twice its error: there the
  // surface is known better already, and a noisy sample of it would only add error (MVS fusion
  // weights measurements by their confidence for the same reason).
  std::vector<uint8_t> add(noisy.size(), 1);
  if (!fused.empty() && !noisy.empty()) {
    const PointHash precise(fused, f.noisy_reach_m);
    tbb::parallel_for(size_t(0), noisy.size(), [&](size_t k) {
      const float r = std::min(2.0f * noisy_sigma_m[k], static_cast<float>(f.noisy_reach_m));
      add[k] = !precise.anyWithin(noisy[k], r);
    });
  }
  for (size_t k = 0; k < noisy.size(); ++k)
    if (add[k]) fused.push_back(noisy[k]);
  return fused;
}

namespace {

// The points of each occupied grid cell (cell size 1 / inv_cell), summed: in key order, sums in
// index order (deterministic).
struct CellSum {
  int64_t key;
  uint64_t count;
  Eigen::Vector3d sum;
};
std::vector<CellSum> cellSums(const PointCloud& points, double inv_cell) {
  std::vector<std::pair<int64_t, uint32_t>> keyed(points.size());
  tbb::parallel_for(size_t(0), points.size(),
                    [&](size_t i) { keyed[i] = {keyOf(cellOf(points[i], inv_cell)), static_cast<uint32_t>(i)}; });
  tbb::parallel_sort(keyed.begin(), keyed.end());
  std::vector<CellSum> out;
  for (size_t i = 0; i < keyed.size();) {
    CellSum c{keyed[i].first, 0, Eigen::Vector3d::Zero()};
    for (; i < keyed.size() && keyed[i].first == c.key; ++i, ++c.count) c.sum += points[keyed[i].second].cast<double>();
    out.push_back(c);
  }
  return out;
}

// Calls emit(p) for every sample of triangle ti inside the region: rows parallel to its longest
// edge, at most `spacing` apart, each sampled at most `spacing` apart from edge to edge. The count
// follows the area (plus the perimeter): a barycentric grid over a sliver 10 m long and 1 cm wide
// would put (10 m / spacing)^2 / 2 samples on it (LOD3 meshes are full of slivers).
template <typename Emit>
void forEachSurfaceSample(const TriangleMesh& mesh, const Region& region, const Box3& bounds, size_t ti,
                          double spacing, Emit&& emit) {
  const auto& t = mesh.triangles[ti];
  const Eigen::Vector3f v0 = mesh.vertices_m[t[0]], v1 = mesh.vertices_m[t[1]], v2 = mesh.vertices_m[t[2]];
  const Eigen::Vector3f lo = v0.cwiseMin(v1).cwiseMin(v2), hi = v0.cwiseMax(v1).cwiseMax(v2);
  if (!bounds.intersects(Box3(lo.cast<double>(), hi.cast<double>()))) return;
  // a -> b the longest edge, c the opposite vertex; in the plane: a = (0, 0), b = (L, 0), c = (cx, h)
  // with 0 <= cx <= L.
  const Eigen::Vector3d p[3] = {v0.cast<double>(), v1.cast<double>(), v2.cast<double>()};
  int k = 0;
  double longest = -1;
  for (int e = 0; e < 3; ++e) {
    const double len = (p[(e + 1) % 3] - p[e]).norm();
    if (len > longest) longest = len, k = e;
  }
  const Eigen::Vector3d a = p[k], b = p[(k + 1) % 3], c = p[(k + 2) % 3];
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const double L = longest;
  const double along = L > 0 ? ac.dot(ab) / L : 0.0;  // cx
  const Eigen::Vector3d towards_c = L > 0 ? Eigen::Vector3d(ac - along * ab / L) : Eigen::Vector3d::Zero();
  const double h = towards_c.norm();
  const int rows = h > 1e-9 ? static_cast<int>(std::ceil(h / spacing)) : 0;
  for (int j = 0; j <= rows; ++j) {
    const double f = rows ? static_cast<double>(j) / rows : 0.0;  // 0 at the edge ab, 1 at c
    // The row runs from a + f (c - a) to b + f (c - b).
    const Eigen::Vector3d start = a + f * ac, end = b + f * (c - b);
    const int cols = static_cast<int>(std::ceil((end - start).norm() / spacing));
    for (int i = 0; i <= cols; ++i) {
      const Eigen::Vector3d q = cols ? start + (end - start) * (static_cast<double>(i) / cols) : start;
      if (region.contains(q)) emit(q.cast<float>());
    }
  }
}

// Samples per triangle, as a prefix sum: triangle ti's samples are [offset[ti], offset[ti + 1]).
std::vector<size_t> sampleOffsets(const TriangleMesh& mesh, const Region& region, double spacing) {
  const Box3 bounds = region.bounds();
  std::vector<size_t> offset(mesh.triangles.size() + 1, 0);
  tbb::parallel_for(size_t(0), mesh.triangles.size(), [&](size_t ti) {
    size_t n = 0;
    forEachSurfaceSample(mesh, region, bounds, ti, spacing, [&](const Eigen::Vector3f&) { ++n; });
    offset[ti + 1] = n;
  });
  for (size_t ti = 0; ti < mesh.triangles.size(); ++ti) offset[ti + 1] += offset[ti];
  return offset;
}

// The samples of triangles [t0, t1), in triangle order (no sort needed).
PointCloud sampleTriangles(const TriangleMesh& mesh, const Region& region, double spacing,
                           const std::vector<size_t>& offset, size_t t0, size_t t1) {
  const Box3 bounds = region.bounds();
  PointCloud out(offset[t1] - offset[t0]);
  tbb::parallel_for(t0, t1, [&](size_t ti) {
    size_t k = offset[ti] - offset[t0];
    forEachSurfaceSample(mesh, region, bounds, ti, spacing, [&](const Eigen::Vector3f& p) { out[k++] = p; });
  });
  return out;
}

}  // namespace

PointCloud sampleSurface(const TriangleMesh& mesh, const Region& region, double spacing) {
  requirePositive(spacing, "gt_spacing");
  const std::vector<size_t> offset = sampleOffsets(mesh, region, spacing);
  return sampleTriangles(mesh, region, spacing, offset, 0, mesh.triangles.size());
}

PointCloud sampleSurfaceResampled(const TriangleMesh& mesh, const Region& region, double spacing, double voxel,
                                  size_t* samples, double* mean_spacing_m, size_t block_samples) {
  requirePositive(spacing, "gt_spacing");
  requirePositive(voxel, "voxel");
  if (block_samples == 0) throw InputError("block_samples", "0", "must be positive");
  const double inv = 1.0 / voxel;
  const Box3 bounds = region.bounds();
  // Blocks of consecutive triangles of about block_samples samples each (estimated from the
  // area and perimeter, so no counting pass over 10^8-10^9 samples is needed).
  std::vector<size_t> block_start{0};
  double in_block = 0;
  for (size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    const auto& t = mesh.triangles[ti];
    const Eigen::Vector3d a = mesh.vertices_m[t[0]].cast<double>(), b = mesh.vertices_m[t[1]].cast<double>(),
                          c = mesh.vertices_m[t[2]].cast<double>();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
    in_block += area / (spacing * spacing) + perimeter / spacing + 1;
    if (in_block >= static_cast<double>(block_samples) && ti + 1 < mesh.triangles.size()) {
      block_start.push_back(ti + 1);
      in_block = 0;
    }
  }
  block_start.push_back(mesh.triangles.size());
  const size_t blocks = block_start.size() - 1;

  // Per block, samples are summed into cells as they are generated: consecutive samples along a
  // row, and the neighbouring rows, mostly share a cell, so a small direct-mapped table of open
  // cells turns ~25 samples (1 cm samples, 5 cm cells) into one partial sum. Nothing of the size
  // of the samples is held (a 150 m city window at 1 cm is ~4 * 10^8 samples).
  struct Partial {
    int64_t key;
    uint32_t block, seq;  // merge order: deterministic sums
    uint64_t count;
    Eigen::Vector3d sum;
  };
  std::vector<std::vector<Partial>> partials(blocks);
  std::vector<size_t> block_count(blocks, 0);
  tbb::parallel_for(size_t(0), blocks, [&](size_t bi) {
    constexpr int kTableBits = 14;
    struct Slot {
      int64_t key = -1;
      uint64_t count = 0;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    };
    std::vector<Slot> table(size_t(1) << kTableBits);
    std::vector<Partial>& out = partials[bi];
    uint32_t seq = 0;
    size_t n = 0;
    const auto flush = [&](Slot& s) {
      if (s.count) out.push_back({s.key, static_cast<uint32_t>(bi), seq++, s.count, s.sum});
    };
    for (size_t ti = block_start[bi]; ti < block_start[bi + 1]; ++ti)
      forEachSurfaceSample(mesh, region, bounds, ti, spacing, [&](const Eigen::Vector3f& p) {
        ++n;
        const int64_t key = keyOf(cellOf(p, inv));
        Slot& s = table[hashSlot(key, kTableBits)];
        if (s.key != key) {
          flush(s);
          s.key = key;
          s.count = 0;
          s.sum.setZero();
        }
        ++s.count;
        s.sum += p.cast<double>();
      });
    for (Slot& s : table) flush(s);
    block_count[bi] = n;
  });
  if (samples) {
    *samples = 0;
    for (size_t n : block_count) *samples += n;
  }
  if (mean_spacing_m) {
    // Measured on the samples of up to 8 blocks spread over the mesh (all of them if fewer),
    // at most kProbe per block (a block can be one ground triangle of 10^8 samples).
    constexpr size_t kProbe = 250000;
    PointCloud probe;
    const size_t stride = std::max<size_t>(1, blocks / 8);
    for (size_t bi = 0; bi < blocks; bi += stride) {
      const size_t limit = probe.size() + kProbe;
      for (size_t ti = block_start[bi]; ti < block_start[bi + 1] && probe.size() < limit; ++ti)
        forEachSurfaceSample(mesh, region, bounds, ti, spacing, [&](const Eigen::Vector3f& p) {
          if (probe.size() < limit) probe.push_back(p);
        });
    }
    *mean_spacing_m = meanNearestNeighbour(probe);
  }

  std::vector<Partial> all;
  {
    size_t total = 0;
    for (const auto& v : partials) total += v.size();
    all.reserve(total);
    for (auto& v : partials) {
      all.insert(all.end(), v.begin(), v.end());
      std::vector<Partial>().swap(v);
    }
  }
  tbb::parallel_sort(all.begin(), all.end(), [](const Partial& a, const Partial& b) {
    if (a.key != b.key) return a.key < b.key;
    return a.block != b.block ? a.block < b.block : a.seq < b.seq;
  });
  PointCloud out;
  for (size_t i = 0; i < all.size();) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    uint64_t count = 0;
    const int64_t key = all[i].key;
    for (; i < all.size() && all[i].key == key; ++i) {
      sum += all[i].sum;
      count += all[i].count;
    }
    out.push_back((sum / static_cast<double>(count)).cast<float>());
  }
  return out;
}

PointCloud voxelResample(const PointCloud& points, double voxel) {
  requirePositive(voxel, "voxel");
  PointCloud out;
  for (const CellSum& c : cellSums(points, 1.0 / voxel)) out.push_back((c.sum / static_cast<double>(c.count)).cast<float>());
  return out;
}

PointCloud crop(const PointCloud& points, const Region& region) {
  PointCloud out;
  for (const auto& p : points)
    if (region.contains(p.cast<double>())) out.push_back(p);
  return out;
}

PointCloud exposedOnly(const PointCloud& points, const MeshRaycaster& scene, const Box3& box) {
  // Up first, down last: most exposed points (roofs, walls, ground) see the sky, so they are
  // settled by the first packets; the order does not change the result.
  std::vector<Eigen::Vector3f> dirs;
  for (int dz = 1; dz >= -1; --dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) dirs.push_back(Eigen::Vector3f(dx, dy, dz).normalized());
  constexpr float kStart_m = 0.02f;  // off the surface the point lies on
  const Eigen::Vector3f box_min = box.min_m.cast<float>(), box_max = box.max_m.cast<float>();
  std::vector<uint8_t> keep(points.size(), 0);
  // Packets of 16 neighbouring points (the clouds come in cell order) and one direction at a time:
  // coherent rays, and each packet only carries the points not yet seen to be exposed.
  const size_t packets = (points.size() + 15) / 16;
  tbb::parallel_for(size_t(0), packets, [&](size_t pi) {
    const size_t i0 = pi * 16;
    const int n = static_cast<int>(std::min<size_t>(16, points.size() - i0));
    uint32_t pending = (1u << n) - 1;
    Eigen::Vector3f origin[16];
    float tnear[16], tfar[16];
    for (const Eigen::Vector3f& d : dirs) {
      int m = 0;
      int index[16];
      for (int k = 0; k < n; ++k) {
        if (!(pending >> k & 1u)) continue;
        const Eigen::Vector3f& p = points[i0 + k];
        // Where the ray leaves the box (slab method).
        float t_exit = INFINITY;
        for (int a = 0; a < 3; ++a) {
          if (d[a] == 0.f) continue;
          t_exit = std::min(t_exit, ((d[a] > 0 ? box_max[a] : box_min[a]) - p[a]) / d[a]);
        }
        if (t_exit <= kStart_m) continue;
        // Start off the surface (in double, as a single ray would: in-plane rays are degenerate
        // and flip with the last bit of the origin).
        origin[m] = (p.cast<double>() + static_cast<double>(kStart_m) * d.cast<double>()).cast<float>();
        tnear[m] = 0.f;
        tfar[m] = t_exit - kStart_m;
        index[m++] = k;
      }
      if (m == 0) continue;
      const uint32_t hit = scene.occluded16(m, origin, d, tnear, tfar);
      for (int j = 0; j < m; ++j)
        if (!(hit >> j & 1u)) pending &= ~(1u << index[j]);
      if (!pending) break;
    }
    for (int k = 0; k < n; ++k) keep[i0 + k] = !(pending >> k & 1u);
  });
  PointCloud out;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i]) out.push_back(points[i]);
  return out;
}

Scores scoreClouds(const PointCloud& recon, const PointCloud& gt, double delta, const PointCloud* precision_reference) {
  Scores s;
  s.reconstructed_points = recon.size();
  s.ground_truth_points = gt.size();
  if (recon.empty() || gt.empty()) return s;
  const PointHash gt_hash(precision_reference ? *precision_reference : gt, delta), recon_hash(recon, delta);
  const float d = static_cast<float>(delta);
  std::atomic<size_t> precise{0}, recalled{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, recon.size()), [&](const auto& r) {
    size_t n = 0;
    for (size_t i = r.begin(); i < r.end(); ++i) n += gt_hash.anyWithin(recon[i], d);
    precise += n;
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, gt.size()), [&](const auto& r) {
    size_t n = 0;
    for (size_t i = r.begin(); i < r.end(); ++i) n += recon_hash.anyWithin(gt[i], d);
    recalled += n;
  });
  s.precision = 100.0 * static_cast<double>(precise) / recon.size();
  s.recall = 100.0 * static_cast<double>(recalled) / gt.size();
  s.fscore = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  return s;
}

double meanNearestNeighbour(const PointCloud& points, size_t max_queries) {
  if (points.size() < 2) return 0;
  // Cells of 5 cm: neighbours of a dense sampling are within reach of the 27 cells around.
  // Only the points in the queries' neighbourhoods are indexed (clouds of 10^8 points).
  constexpr double kCell_m = 0.05;
  const double inv = 1.0 / kCell_m;
  const size_t step = std::max<size_t>(1, points.size() / max_queries);
  std::unordered_set<int64_t> near_queries;
  for (size_t i = 0; i < points.size(); i += step) {
    const Eigen::Vector3i c = cellOf(points[i], inv);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) near_queries.insert(keyOf(c + Eigen::Vector3i(dx, dy, dz)));
  }
  std::vector<uint8_t> in(points.size(), 0);
  tbb::parallel_for(size_t(0), points.size(),
                    [&](size_t i) { in[i] = near_queries.count(keyOf(cellOf(points[i], inv))) > 0; });
  PointCloud subset;
  std::vector<uint32_t> query_in_subset;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!in[i]) continue;
    if (i % step == 0) query_in_subset.push_back(static_cast<uint32_t>(subset.size()));
    subset.push_back(points[i]);
  }
  const PointHash hash(subset, kCell_m);
  double sum = 0;
  size_t n = 0;
  for (uint32_t q : query_in_subset) {
    const float d = hash.nearestWithinCells(subset[q], q);
    if (std::isfinite(d)) {
      sum += d;
      ++n;
    }
  }
  return n ? sum / n : INFINITY;
}

}  // namespace plan3d
