#include "scoring/scorer.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/timer.hpp"

namespace plan3d {
namespace {

// vi_i of a ray at a surface normal.
float incidenceAt(const InfoParams& p, float cos_full, const Eigen::Vector3f& unit_dir, const Eigen::Vector3f& normal) {
  const float c = std::min(1.0f, std::abs(unit_dir.dot(normal)));
  if (c >= cos_full) return 1.0f;  // within beta_i_T: no need for acos and exp
  return static_cast<float>(p.incidenceFactor(radToDeg(std::acos(static_cast<double>(c)))));
}

// vi_i of one pixel's ray meeting a voxel. vi_r depends only on the voxel's distance, so a view's
// vi for a voxel is vi_r times the best vi_i over its pixels (Eq. 7 without the 1/xi discount).
//   t_voxel: distance along the ray to where it enters the voxel
//   mesh_hit: whether the normals mesh was hit near it; t_mesh, normal: that hit
//   unknown: the voxel is unknown and the rule (crease or frontier) treats it apart;
//   frontier_normal: its map normal (towards its free neighbours)
float incidenceOfRay(const InfoParams& p, float cos_full, const Eigen::Vector3f& unit_dir, float t_voxel,
                     bool use_mesh, bool mesh_hit, float t_mesh, const Eigen::Vector3f& normal, bool unknown,
                     const Eigen::Vector3f& frontier_normal) {
  using Rule = InfoParams::UnknownRule;
  const float unknown_factor = static_cast<float>(p.unknown_factor);
  if (use_mesh && (!mesh_hit || std::abs(t_mesh - t_voxel) >= p.crease_distance_m)) {
    // The crease rule: the mesh does not explain this voxel.
    if (unknown && p.unknown_rule == Rule::kCrease) return unknown_factor;
    if (unknown && p.unknown_rule == Rule::kFrontier)
      return unknown_factor * incidenceAt(p, cos_full, unit_dir, frontier_normal);
    return static_cast<float>(p.crease_factor);
  }
  if (unknown && !use_mesh && p.unknown_rule == Rule::kFrontier)  // map normals: the normal is the frontier's own
    return unknown_factor * incidenceAt(p, cos_full, unit_dir, normal);
  return incidenceAt(p, cos_full, unit_dir, normal);
}

// cos of the incidence threshold: rays closer to the normal than this get the full factor.
float cosFull(const InfoParams& p) {
  return static_cast<float>(std::cos(degToRad(p.incidence_threshold_deg)) + 1e-7);
}

int log2Of(int power_of_two) {
  int k = 0;
  while ((1 << k) < power_of_two) ++k;
  return k;
}

Eigen::Vector3i coarseDims(const VoxelGrid& grid, int factor) {
  return (grid.dims().array() + factor - 1) / factor;
}

uint32_t coarseIndex(const Eigen::Vector3i& dims, const Eigen::Vector3i& voxel, int shift) {
  return static_cast<uint32_t>((static_cast<size_t>(voxel.z() >> shift) * dims.y() + (voxel.y() >> shift)) * dims.x() +
                               (voxel.x() >> shift));
}

// Entry distance of the unit ray o + t d into the axis-aligned voxel [lo, hi] (slab method).
double entryDistance(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi) {
  double t0 = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) continue;
    const double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    t0 = std::max(t0, std::min(a, b));
  }
  return t0;
}

// Collects one view's observations: best factor per surface voxel, coarse cells seen.
// NOTE: sized for the whole surface and reused across views (epoch stamps, a bitset): the hot
// loop then never allocates and touches one cache line per observed voxel.
struct ViewAccumulator {
  struct Slot {
    uint32_t stamp = 0;
    float best = 0;
  };
  std::vector<Slot> slots;
  std::vector<uint32_t> touched;
  std::vector<uint64_t> coarse_bits;
  std::vector<uint32_t> coarse;
  uint32_t epoch = 0;

  ViewAccumulator(size_t surface_size, size_t coarse_size)
      : slots(surface_size), coarse_bits((coarse_size + 63) / 64, 0) {}
  void begin() {
    touched.clear();
    for (uint32_t c : coarse) coarse_bits[c >> 6] = 0;  // clears the previous view's cells
    coarse.clear();
    if (++epoch == 0) {  // wrapped: forget every old stamp
      for (Slot& s : slots) s.stamp = 0;
      epoch = 1;
    }
  }
  void seeCoarse(uint32_t c) {
    uint64_t& word = coarse_bits[c >> 6];
    const uint64_t bit = 1ull << (c & 63);
    if (!(word & bit)) {
      word |= bit;
      coarse.push_back(c);
    }
  }
  void seeVoxel(uint32_t id, float factor) {
    Slot& s = slots[id];
    if (s.stamp != epoch) {
      s.stamp = epoch;
      s.best = factor;
      touched.push_back(id);
    } else if (factor > s.best) {
      s.best = factor;
    }
  }
  /// resolution_factor(id): vi_r of the voxel from this view.
  template <typename R>
  ViewObservations finish(double discount, R&& resolution_factor) {
    std::sort(touched.begin(), touched.end());
    std::sort(coarse.begin(), coarse.end());
    std::vector<std::pair<uint32_t, float>> voxels;
    voxels.reserve(touched.size());
    for (uint32_t id : touched) voxels.emplace_back(id, slots[id].best * resolution_factor(id));
    return ViewObservations(voxels, coarse, discount);
  }
};

}  // namespace

const char* toString(NormalSource s) { return s == NormalSource::kMesh ? "mesh" : "map"; }

void InfoParams::check() const {
  requireInRange(incidence_threshold_deg, 0.0, 90.0, "scoring.incidence_threshold_deg");
  requireNonNegative(incidence_falloff_per_deg, "scoring.incidence_falloff_per_deg");
  requireNonNegative(resolution_threshold_px, "scoring.resolution_threshold_px");
  requireNonNegative(resolution_falloff_per_px, "scoring.resolution_falloff_per_px");
  requireInRange(discount, 1e-3, 1e6, "scoring.discount");
  requirePositive(crease_distance_m, "scoring.crease_distance");
  requireInRange(crease_factor, 0.0, 1.0, "scoring.crease_factor");
  requireInRange(unknown_factor, 0.0, 1.0, "scoring.unknown_factor");
  requireInRange(max_range_m, 0.1, 10000.0, "scoring.max_range");
  if (coarse_factor < 1 || coarse_factor > 64 || (coarse_factor & (coarse_factor - 1)) != 0)
    throw InputError("scoring.coarse_factor", toText(coarse_factor), "must be a power of two within [1, 64]");
  camera.check("scoring.camera");
}

struct RaycastScorer::Scratch {
  ViewAccumulator acc;
  Scratch(size_t s, size_t c) : acc(s, c) {}
};

RaycastScorer::RaycastScorer(const ObservableSurface& surface, const InfoParams& params,
                             const MeshRaycaster* normals_mesh)
    : surface_(surface), params_(params), mesh_(normals_mesh) {
  params_.check();
  coarse_dims_ = coarseDims(surface.grid(), params_.coarse_factor);
  coarse_shift_ = log2Of(params_.coarse_factor);
  const CameraIntrinsics& cam = params_.camera;
  unit_rays_.resize(cam.pixelCount());
  for (int v = 0; v < cam.height_px; ++v)
    for (int u = 0; u < cam.width_px; ++u)
      unit_rays_[static_cast<size_t>(v) * cam.width_px + u] = cam.rayCamera(u, v).normalized().cast<float>();
  enableFlushDenormalsInWorkers();
}

RaycastScorer::~RaycastScorer() = default;

uint32_t RaycastScorer::coarseCellOf(const Eigen::Vector3i& voxel) const {
  return coarseIndex(coarse_dims_, voxel, coarse_shift_);
}

RaycastScorer::Scratch& RaycastScorer::scratch() const {
  auto& s = scratch_.local();
  if (!s) {
    s = std::make_unique<Scratch>(surface_.size(),
                                  static_cast<size_t>(coarse_dims_.x()) * coarse_dims_.y() * coarse_dims_.z());
  }
  return *s;
}

ViewObservations RaycastScorer::score(const ViewPose& view, ScoringStats* stats) const {
  ViewAccumulator& acc = scratch().acc;
  acc.begin();
  const CameraIntrinsics& cam = params_.camera;
  const VoxelGrid& grid = surface_.grid();
  const double res = grid.resolution();
  const Eigen::Isometry3d world_from_camera = view.worldFromCamera();
  const Eigen::Matrix3f rot = world_from_camera.linear().cast<float>();
  const Eigen::Vector3f org = world_from_camera.translation().cast<float>();
  const Vec3 org_d = world_from_camera.translation();
  const float max_range = static_cast<float>(params_.max_range_m);
  const float max_range_sq = max_range * max_range;
  // A voxel whose centre is within max range can be entered up to half a diagonal farther.
  const float t_far = max_range + static_cast<float>(res);
  const Eigen::Vector3f grid_origin = grid.minCorner().cast<float>();
  const float res_f = static_cast<float>(res);
  const bool use_mesh = mesh_ != nullptr;

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // packets are rows of neighbouring pixels
  alignas(64) RTCRayHit16 rh;
  alignas(64) RTCRayHit16 mh;
  alignas(64) int mesh_valid[16];
  struct Pending {
    uint32_t id;
    float t_voxel;
  } pending[16];
  const float cos_full = cosFull(params_);
  const bool fixed_unknown = params_.unknown_rule == InfoParams::UnknownRule::kFixed;
  const bool apart_unknown = params_.unknownApartInCrease();
  const float unknown_factor = static_cast<float>(params_.unknown_factor);
  size_t roi_hits = 0, mesh_rays = 0;
  forEachPixelPacket(cam.width_px, cam.height_px, [&](const PixelPacket& px) {
    {
      const int* valid = px.valid;
      for (int k = 0; k < 16; ++k) {
        const Eigen::Vector3f d = rot * unit_rays_[static_cast<size_t>(px.v[k]) * cam.width_px + px.u[k]];
        setPacketRay(rh, k, org, d, 0.f, t_far);
      }
      rtcIntersect16(px.valid, surface_.scene(), &context, &rh);
      bool any = false;
      for (int k = 0; k < 16; ++k) {
        mesh_valid[k] = 0;
        if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
        const float t = rh.ray.tfar[k];
        const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
        const Eigen::Vector3i voxel = surface_.voxelAt(rh.hit.primID[k], Eigen::Vector3f(org + t * d));
        const Eigen::Vector3f centre = (grid_origin + (voxel.cast<float>().array() + 0.5f).matrix() * res_f);
        if ((centre - org).squaredNorm() > max_range_sq) continue;  // as OctoMap's castRay: centres within range
        acc.seeCoarse(coarseCellOf(voxel));
        const uint32_t id = surface_.surfaceIdAt(rh.hit.primID[k], voxel);
        if (id == ObservableSurface::kNone) continue;
        ++roi_hits;
        if (fixed_unknown && surface_.isUnknown(id)) {  // no surface to take a normal from
          acc.seeVoxel(id, unknown_factor);
          continue;
        }
        pending[k] = {id, t};
        mesh_valid[k] = -1;
        any = true;
      }
      if (!any) return;
      if (use_mesh) {
        // Only mesh hits within the crease distance of the voxel entry matter: a mesh surface
        // nearer than that would lie in known free space, which the map contradicts, so the
        // search starts there (short rays keep the second query cheap).
        for (int k = 0; k < 16; ++k) {
          const Eigen::Vector3f o(rh.ray.org_x[k], rh.ray.org_y[k], rh.ray.org_z[k]);
          const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
          const float crease = static_cast<float>(params_.crease_distance_m) + 1e-3f;
          setPacketRay(mh, k, o, d, mesh_valid[k] ? std::max(0.f, pending[k].t_voxel - crease) : 0.f,
                       mesh_valid[k] ? pending[k].t_voxel + crease : 0.f);
        }
        rtcIntersect16(mesh_valid, mesh_->scene(), &context, &mh);
      }
      for (int k = 0; k < 16; ++k) {
        if (!mesh_valid[k]) continue;
        const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
        bool mesh_hit = false;
        float t_mesh = 0;
        Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // set by every path that reads it
        if (use_mesh) {
          ++mesh_rays;
          mesh_hit = mh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
          if (mesh_hit) {
            t_mesh = mh.ray.tfar[k];
            normal = Eigen::Vector3f(mh.hit.Ng_x[k], mh.hit.Ng_y[k], mh.hit.Ng_z[k]).normalized();
          }
        } else {
          normal = surface_.mapNormal(pending[k].id);
        }
        const uint32_t id = pending[k].id;
        acc.seeVoxel(id, incidenceOfRay(params_, cos_full, d, pending[k].t_voxel, use_mesh, mesh_hit, t_mesh, normal,
                                        apart_unknown && surface_.isUnknown(id), surface_.mapNormal(id)));
      }
    }
  });
  if (stats) {
    ++stats->views;
    stats->rays += cam.pixelCount();
    stats->mesh_rays += mesh_rays;
    stats->roi_hits += roi_hits;
  }
  return acc.finish(params_.discount, [&](uint32_t id) {
    return static_cast<float>(params_.resolutionFactor((surface_.centerOf(id) - org_d).norm(), res));
  });
}

std::vector<ViewObservations> RaycastScorer::scoreAll(const std::vector<ViewPose>& views, ScoringStats* stats,
                                                      const std::function<void(size_t, size_t)>& progress,
                                                      const StopToken& stop) const {
  Stopwatch watch;
  std::vector<ViewObservations> out(views.size());
  tbb::enumerable_thread_specific<ScoringStats> local_stats;
  std::atomic<size_t> done{0};
  std::atomic<bool> stopped{false};
  std::mutex progress_mutex;
  tbb::parallel_for(size_t(0), views.size(), [&](size_t i) {
    // A view (one ray per pixel) is the unit of work: once stopped, the rest are skipped.
    if (stopped.load(std::memory_order_relaxed) || stop.stop()) {
      stopped = true;
      return;
    }
    out[i] = score(views[i], &local_stats.local());
    const size_t n = ++done;
    if (progress && (n % 64 == 0 || n == views.size())) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(n, views.size());
    }
  });
  if (stopped) stop.check("scoring");
  if (stats) {
    for (const ScoringStats& s : local_stats) {
      stats->views += s.views;
      stats->rays += s.rays;
      stats->mesh_rays += s.mesh_rays;
      stats->roi_hits += s.roi_hits;
    }
    stats->seconds += watch.seconds();
  }
  return out;
}

ReferenceScorer::ReferenceScorer(const OccupancyMap& map, const ObservableSurface& surface,
                                 const InfoParams& params, const MeshRaycaster* normals_mesh)
    : map_(map), surface_(surface), params_(params), mesh_(normals_mesh) {
  params_.check();
  coarse_dims_ = coarseDims(surface.grid(), params_.coarse_factor);
}

ViewObservations ReferenceScorer::score(const ViewPose& view) const {
  const VoxelGrid& grid = surface_.grid();
  ViewAccumulator acc(surface_.size(), static_cast<size_t>(coarse_dims_.x()) * coarse_dims_.y() * coarse_dims_.z());
  acc.begin();
  const CameraIntrinsics& cam = params_.camera;
  const double res = grid.resolution();
  const Eigen::Isometry3d t = view.worldFromCamera();
  const Vec3 o = t.translation();
  const ObservedOcTree& tree = map_.tree();
  const float cos_full = cosFull(params_);
  for (int v = 0; v < cam.height_px; ++v) {
    for (int u = 0; u < cam.width_px; ++u) {
      const Vec3 d = (t.linear() * cam.rayCamera(u, v)).normalized();
      octomap::point3d end;
      const octomap::point3d origin(o.x(), o.y(), o.z()), dir(d.x(), d.y(), d.z());
      const bool occupied = tree.castRay(origin, dir, end, /*ignoreUnknown=*/false, params_.max_range_m);
      octomap::OcTreeKey key;
      if (!tree.coordToKeyChecked(end, key)) continue;
      if (!occupied) {
        // castRay also returns false at the max range: only an unknown voxel within it counts.
        if (tree.search(key) != nullptr) continue;
        const Vec3 c(tree.keyToCoord(key[0]), tree.keyToCoord(key[1]), tree.keyToCoord(key[2]));
        if ((c - o).norm() > params_.max_range_m) continue;
      }
      const Eigen::Vector3i voxel = Eigen::Vector3i(key[0], key[1], key[2]) - grid.minKey();
      if (!grid.contains(voxel.x(), voxel.y(), voxel.z())) continue;
      acc.seeCoarse(coarseIndex(coarse_dims_, voxel, log2Of(params_.coarse_factor)));
      const uint32_t id = surface_.idOfGridIndex(grid.index(voxel.x(), voxel.y(), voxel.z()));
      if (id == ObservableSurface::kNone) continue;
      if (params_.unknown_rule == InfoParams::UnknownRule::kFixed && surface_.isUnknown(id)) {
        acc.seeVoxel(id, static_cast<float>(params_.unknown_factor));
        continue;
      }
      const Vec3 centre = grid.center(voxel.x(), voxel.y(), voxel.z());
      const double t_voxel = entryDistance(o, d, centre - Vec3::Constant(res / 2), centre + Vec3::Constant(res / 2));
      bool mesh_hit = false;
      double t_mesh = 0;
      Eigen::Vector3f normal = surface_.mapNormal(id);
      if (mesh_) {
        const double crease = params_.crease_distance_m + 1e-3;
        t_mesh = mesh_->castRay(o, d, std::max(0.0, t_voxel - crease), t_voxel + crease, &normal);
        mesh_hit = std::isfinite(t_mesh);
      }
      const bool apart = params_.unknownApartInCrease() && surface_.isUnknown(id);
      acc.seeVoxel(id, incidenceOfRay(params_, cos_full, d.cast<float>(), static_cast<float>(t_voxel), mesh_ != nullptr,
                                      mesh_hit, static_cast<float>(t_mesh), normal, apart, surface_.mapNormal(id)));
    }
  }
  return acc.finish(params_.discount, [&](uint32_t id) {
    return static_cast<float>(params_.resolutionFactor((surface_.centerOf(id) - o).norm(), res));
  });
}

}  // namespace plan3d
