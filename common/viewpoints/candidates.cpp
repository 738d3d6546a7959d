#include "viewpoints/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "core/error.hpp"

namespace plan3d {
namespace {

double distanceToBox(const Vec3& p, const Box3& b) {
  const Vec3 d = (b.min_m - p).cwiseMax(p - b.max_m).cwiseMax(Vec3::Zero());
  return d.norm();
}

double wrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// Candidates binned in cubes of `cell` metres, to find near neighbours quickly.
class SpatialHash {
 public:
  explicit SpatialHash(double cell) : cell_(cell) {}
  void insert(const Vec3& p, uint32_t id) { cells_[keyOf(cellOf(p))].push_back(id); }
  bool anyWithin(const Vec3& p, double r, const std::vector<ViewPose>& views) const {
    const Eigen::Vector3i lo = cellOf(p - Vec3::Constant(r)), hi = cellOf(p + Vec3::Constant(r));
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          auto it = cells_.find(keyOf(Eigen::Vector3i(x, y, z)));
          if (it == cells_.end()) continue;
          for (uint32_t id : it->second)
            if ((views[id].position_m - p).squaredNorm() < r * r) return true;
        }
    return false;
  }

 private:
  Eigen::Vector3i cellOf(const Vec3& p) const { return (p / cell_).array().floor().cast<int>(); }
  static int64_t keyOf(const Eigen::Vector3i& c) {
    return (int64_t(c.x() + (1 << 20)) << 42) | (int64_t(c.y() + (1 << 20)) << 21) | int64_t(c.z() + (1 << 20));
  }
  double cell_;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
};

}  // namespace

PositionValidator::PositionValidator(const VoxelGrid& grid, const FlightSpace& space, const DroneModel& drone)
    : grid_(grid), space_(space), half_(drone.collisionHalfExtent()) {
  const Eigen::Vector3i dims = grid.dims();
  const size_t n = grid.voxelCount();
  // Erosion of the free voxels by the box's reach on each axis, one separable pass per axis:
  // run[i] = free voxels in a row ending at i; safe if the centred window is all free.
  Eigen::Vector3i reach;
  for (int a = 0; a < 3; ++a) reach[a] = static_cast<int>(std::ceil(half_[a] / grid.resolution() - 1e-9));
  std::vector<uint8_t> ok(n);
  tbb::parallel_for(0, dims.z(), [&](int z) {
    for (int y = 0; y < dims.y(); ++y)
      for (int x = 0; x < dims.x(); ++x) ok[grid.index(x, y, z)] = grid.at(x, y, z) == VoxelState::kFree;
  });
  std::vector<uint8_t> tmp(n);
  for (int a = 0; a < 3; ++a) {
    const int len = dims[a], r = reach[a];
    const size_t stride = a == 0 ? 1 : (a == 1 ? static_cast<size_t>(dims.x()) : static_cast<size_t>(dims.x()) * dims.y());
    const int o1 = (a + 1) % 3, o2 = (a + 2) % 3;
    tbb::parallel_for(0, dims[o2], [&](int j2) {
      std::vector<int> run(len);
      for (int j1 = 0; j1 < dims[o1]; ++j1) {
        Eigen::Vector3i c;
        c[a] = 0;
        c[o1] = j1;
        c[o2] = j2;
        const size_t base = grid.index(c.x(), c.y(), c.z());
        int count = 0;
        for (int i = 0; i < len; ++i) {
          count = ok[base + i * stride] ? count + 1 : 0;
          run[i] = count;
        }
        for (int i = 0; i < len; ++i) {
          const int last = i + r;
          tmp[base + i * stride] = i - r >= 0 && last < len && run[last] >= 2 * r + 1;
        }
      }
    });
    ok.swap(tmp);
  }
  safe_.assign((n + 63) / 64, 0);
  for (size_t i = 0; i < n; ++i) {
    if (ok[i]) {
      safe_[i >> 6] |= 1ull << (i & 63);
      ++safe_count_;
    }
  }
}

void CandidateParams::check() const {
  if (max_count < 1 || max_count > 1000000)
    throw InputError("candidates.max_count", toText(max_count), "must be within [1, 1000000]");
  if (min_count < 0) throw InputError("candidates.min_count", toText(min_count), "must not be negative");
  requireInRange(base_step_m, 0.05, 100.0, "candidates.base_step");
  requireInRange(step_growth, 0.0, 10.0, "candidates.step_growth");
  requireInRange(min_separation, 0.0, 1.0, "candidates.min_separation");
  if (random_attempts < 0) throw InputError("candidates.random_attempts", toText(random_attempts), "must not be negative");
  requireNonNegative(seed_walk_m, "candidates.seed_walk");
  requireInRange(orientation_std_scale, 0.0, 10.0, "candidates.orientation_std_scale");
  drone.check("drone");
}

ViewPose sampleOrientation(const Vec3& position, const Box3& roi, double std_scale, std::mt19937_64& rng) {
  const ViewPose centre = ViewPose::lookingAt(position, roi.center());
  const double centre_elevation = std::atan2(roi.center().z() - position.z(),
                                             (roi.center() - position).head<2>().norm());
  // Angular range of the ROI box seen from here.
  double yaw_lo = 0, yaw_hi = 0, pitch_lo = INFINITY, pitch_hi = -INFINITY;
  const bool above_footprint = position.x() >= roi.min_m.x() && position.x() <= roi.max_m.x() &&
                               position.y() >= roi.min_m.y() && position.y() <= roi.max_m.y();
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? roi.max_m.x() : roi.min_m.x(), (c & 2) ? roi.max_m.y() : roi.min_m.y(),
                      (c & 4) ? roi.max_m.z() : roi.min_m.z());
    const Vec3 d = corner - position;
    const double yaw = wrapAngle(std::atan2(d.y(), d.x()) - centre.yaw_rad);
    yaw_lo = std::min(yaw_lo, yaw);
    yaw_hi = std::max(yaw_hi, yaw);
    const double pitch = std::atan2(d.z(), d.head<2>().norm());
    pitch_lo = std::min(pitch_lo, pitch);
    pitch_hi = std::max(pitch_hi, pitch);
  }
  // NOTE: the std is the ROI's angular radius (half its angular extent): two thirds of the views
  // then point into the box. With the full extent as std, neighbouring candidates near the ROI
  // look in unrelated directions and most of them fail the matchability test (Eq. 8).
  const double yaw_range = above_footprint ? 2 * kPi : yaw_hi - yaw_lo;
  const double yaw_std = std::min(std_scale * 0.5 * yaw_range, kPi);
  const double pitch_std = std::min(std_scale * 0.5 * (pitch_hi - pitch_lo), kPi / 2);
  std::normal_distribution<double> unit(0.0, 1.0);
  ViewPose v;
  v.position_m = position;
  v.yaw_rad = wrapAngle(centre.yaw_rad + yaw_std * unit(rng));
  v.pitch_rad = std::clamp(centre_elevation + pitch_std * unit(rng), -kPi / 2, 0.0);
  return v;
}

CandidateSet generateCandidates(const PositionValidator& validator, const Region& roi_region,
                                const std::vector<ViewPose>& seeds, const CandidateParams& params,
                                const StopToken& stop) {
  params.check();
  const Box3 roi = roi_region.bounds();
  std::mt19937_64 rng(params.seed);
  CandidateSet out;
  SpatialHash hash(params.base_step_m);
  auto stepAt = [&](const Vec3& p) { return params.base_step_m * (1.0 + params.step_growth * distanceToBox(p, roi)); };
  auto tooClose = [&](const Vec3& p) {
    return hash.anyWithin(p, params.min_separation * stepAt(p), out.views);
  };
  using Entry = std::pair<double, uint32_t>;  // (distance to the ROI, candidate)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> front;
  auto add = [&](const ViewPose& v) {
    const auto id = static_cast<uint32_t>(out.views.size());
    out.views.push_back(v);
    hash.insert(v.position_m, id);
    front.emplace(distanceToBox(v.position_m, roi), id);
  };

  const double walk_step = validator.grid().resolution();
  for (const ViewPose& seed : seeds) {
    if (static_cast<int>(out.views.size()) >= params.max_count) break;
    Vec3 p = seed.position_m;
    const Vec3 towards = (roi.center() - p).normalized();
    double walked = 0;
    while (!validator.valid(p) && walked <= params.seed_walk_m) {
      p += walk_step * towards;
      walked += walk_step;
    }
    if (!validator.valid(p) || !std::isfinite(p.x())) {
      ++out.seeds_dropped;
      continue;
    }
    ++out.seeds_used;
    if (tooClose(p)) continue;
    add(walked == 0 ? seed : sampleOrientation(p, roi, params.orientation_std_scale, rng));
  }

  // No usable seed (a live map without an initial scan): seed the front with random positions.
  if (out.views.empty()) {
    const Box3& b = validator.space().bounds;
    std::uniform_real_distribution<double> sx(b.min_m.x(), b.max_m.x()), sy(b.min_m.y(), b.max_m.y()),
        sz(b.min_m.z(), b.max_m.z());
    for (int attempt = 0; attempt < params.random_attempts && out.views.size() < 20; ++attempt) {
      const Vec3 q(sx(rng), sy(rng), sz(rng));
      if (validator.valid(q) && !tooClose(q)) add(sampleOrientation(q, roi, params.orientation_std_scale, rng));
    }
  }

  const Vec3 axes[6] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  size_t expanded = 0;
  while (!front.empty() && static_cast<int>(out.views.size()) < params.max_count) {
    if (expanded++ % 256 == 0) stop.check("candidates");
    const Vec3 v = out.views[front.top().second].position_m;
    front.pop();
    const double step = stepAt(v);
    for (const Vec3& a : axes) {
      if (static_cast<int>(out.views.size()) >= params.max_count) break;
      const Vec3 q = v + step * a;
      if (!validator.valid(q) || tooClose(q)) continue;
      add(sampleOrientation(q, roi, params.orientation_std_scale, rng));
    }
  }
  out.from_growth = out.views.size();

  // Too few: random known-free positions anywhere in the flight space.
  const Box3& bounds = validator.space().bounds;
  std::uniform_real_distribution<double> ux(bounds.min_m.x(), bounds.max_m.x()),
      uy(bounds.min_m.y(), bounds.max_m.y()), uz(bounds.min_m.z(), bounds.max_m.z());
  const int min_count = std::min(params.min_count, params.max_count);
  for (int attempt = 0; attempt < params.random_attempts && static_cast<int>(out.views.size()) < min_count;
       ++attempt) {
    const Vec3 q(ux(rng), uy(rng), uz(rng));
    if (!validator.valid(q) || tooClose(q)) continue;
    add(sampleOrientation(q, roi, params.orientation_std_scale, rng));
  }
  out.from_random = out.views.size() - out.from_growth;
  return out;
}

}  // namespace plan3d
