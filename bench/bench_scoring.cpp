// Scoring benchmark (issue 3): candidates scored by plan3d's raycast scorer, raw Embree first-hit
// casts of the same rays over the same geometry, and the OctoMap castRay reference, in one run.
//
//   build/bin/bench_scoring [--scene FILE|builtin:NAME] [--candidates N] [--reference-views N]
//                           [--single-thread-views N] [--width W --height H --focal F]
// Default scene: the largest mesh in ../shared/scenes (by triangles), else builtin:street.
#include <sys/resource.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/parallel.hpp"
#include "bench/shared_scene.hpp"
#include "core/timer.hpp"
#include "mapping/voxel_grid.hpp"
#include "pipeline/job.hpp"
#include "scene/depth_mesh.hpp"
#include "scene/raycaster.hpp"
#include "scoring/scorer.hpp"
#include "motion/graph.hpp"
#include "viewpoints/candidates.hpp"

using namespace plan3d;

namespace {

double peakRssGiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / (1024.0 * 1024.0);
}

std::string defaultScene() { return bench::largestSharedScene(); }

// Raw Embree: first hits of every pixel ray of the views against a scene, nothing else.
// With `second`, every hit also queries `second` near the hit, as the scorer queries the mesh.
double rawRaysPerSecond(RTCScene scene, const std::vector<ViewPose>& views, const CameraIntrinsics& cam,
                        float t_far, RTCScene second = nullptr) {
  Stopwatch w;
  std::atomic<size_t> hits{0};
  tbb::parallel_for(size_t(0), views.size(), [&](size_t i) {
    const Eigen::Isometry3d t = views[i].worldFromCamera();
    const Eigen::Matrix3f rot = t.linear().cast<float>();
    const Eigen::Vector3f org = t.translation().cast<float>();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    size_t local = 0;
    forEachPixelPacket(cam.width_px, cam.height_px, [&](const PixelPacket& px) {
      for (int k = 0; k < 16; ++k) {
        const Eigen::Vector3f d = (rot * cam.rayCamera(px.u[k], px.v[k]).cast<float>()).normalized();
        setPacketRay(rh, k, org, d, 0.f, t_far);
      }
      rtcIntersect16(px.valid, scene, &context, &rh);
      for (int k = 0; k < 16; ++k) local += px.valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      if (second == nullptr) return;
      // The second query the scorer makes: the mesh near every first hit.
      alignas(64) int near_valid[16];
      for (int k = 0; k < 16; ++k) {
        near_valid[k] = px.valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID ? -1 : 0;
        const float t_hit = rh.ray.tfar[k];
        rh.ray.tnear[k] = near_valid[k] ? std::max(0.f, t_hit - 0.501f) : 0.f;
        rh.ray.tfar[k] = near_valid[k] ? t_hit + 0.501f : 0.f;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(near_valid, second, &context, &rh);
    });
    hits += local;
  });
  const double s = w.seconds();
  return views.size() * cam.pixelCount() / s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_spec;
  int candidates = 10000, reference_views = 2, single_views = 300, mesh_stride = 8;
  CameraIntrinsics cam;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--scene") scene_spec = argv[i + 1];
    if (a == "--candidates") candidates = std::atoi(argv[i + 1]);
    if (a == "--reference-views") reference_views = std::atoi(argv[i + 1]);
    if (a == "--single-thread-views") single_views = std::atoi(argv[i + 1]);
    if (a == "--mesh-stride") mesh_stride = std::atoi(argv[i + 1]);
    if (a == "--width") cam.width_px = std::atoi(argv[i + 1]), cam.cx_px = cam.width_px / 2.0;
    if (a == "--height") cam.height_px = std::atoi(argv[i + 1]), cam.cy_px = cam.height_px / 2.0;
    if (a == "--focal") cam.fx_px = cam.fy_px = std::atof(argv[i + 1]);
  }
  if (scene_spec.empty()) scene_spec = defaultScene();
  Stopwatch total;
  SiteOptions site;
  site.scene = scene_spec;
  const Job job = loadJob(site);
  const InitialScan scan = runInitialScan(job, ScanOptions());
  MapParams base;
  base.resolution_m = autoResolution(job);
  const MapParams map_params = mapParamsFor(job, scan, base, true);
  double integration_s = 0;
  const OccupancyMap map = buildMap(scan, map_params, &integration_s);
  Stopwatch w;
  const VoxelGrid grid = VoxelGrid::fromMap(map, planningBounds(job));
  const double grid_s = w.seconds();
  w.reset();
  const ObservableSurface surface(grid, job.roi);
  const double surface_s = w.seconds();
  CandidateParams cp;
  cp.max_count = candidates;
  cp.min_count = candidates;  // fill with random free positions if growth stops short
  const PositionValidator validator(grid, job.space, cp.drone);
  w.reset();
  const CandidateSet cands = generateCandidates(validator, job.roi, scan.views, cp);
  const double candidates_s = w.seconds();
  const MeshRaycaster initial_mesh(meshFromDepth(scan.images, mesh_stride));
  std::printf("scene %s (%zu triangles), %s scan of %zu images, map %.2f m voxels, max range %.0f m (%.1f s)\n",
              scene_spec.c_str(), job.scene.mesh.triangleCount(), scan.source.c_str(), scan.images.size(),
              map_params.resolution_m, map_params.max_range_m, integration_s);
  std::printf("grid %dx%dx%d (%.2f s, %.0f MiB), surface: %zu ROI voxels, %zu faces in %zu rects (%.2f s)\n",
              grid.dims().x(), grid.dims().y(), grid.dims().z(), grid_s, grid.memoryBytes() / 1048576.0,
              surface.size(), surface.faceCount(), surface.rectCount(), surface_s);
  std::printf("candidates: %zu (%zu grown, %zu random) in %.2f s; camera %dx%d f=%.0f; %d threads\n",
              cands.views.size(), cands.from_growth, cands.from_random, candidates_s, cam.width_px, cam.height_px,
              cam.fx_px, activeThreads());
  std::printf("initial mesh from the scan's depth maps (stride %d): %zu triangles\n", mesh_stride,
              initial_mesh.mesh().triangleCount());

  InfoParams ip;
  ip.camera = cam;
  const RaycastScorer scorer(surface, ip, &initial_mesh);
  const RaycastScorer scorer_map(surface, ip, nullptr);

  ScoringStats stats;
  const auto obs = scorer.scoreAll(cands.views, &stats);
  size_t obs_bytes = 0, obs_voxels = 0;
  for (const auto& o : obs) {
    obs_bytes += o.memoryBytes();
    obs_voxels += o.voxelCount();
  }
  const std::vector<ViewPose> sub(cands.views.begin(), cands.views.begin() + std::min<size_t>(single_views, cands.views.size()));
  ScoringStats map_stats;
  scorer_map.scoreAll(sub, &map_stats);
  ScoringStats one_stats, two_stats;
  {
    ThreadLimit one(1);
    scorer.scoreAll(sub, &one_stats);
  }
  scorer.scoreAll(sub, &two_stats);
  const float t_far = static_cast<float>(ip.max_range_m + grid.resolution());
  const double raw = rawRaysPerSecond(surface.scene(), sub, cam, t_far);
  double raw_one;
  {
    ThreadLimit one(1);
    raw_one = rawRaysPerSecond(surface.scene(), sub, cam, t_far);
  }
  const double raw_mesh = rawRaysPerSecond(initial_mesh.scene(), sub, cam, t_far);
  const double raw_both = rawRaysPerSecond(surface.scene(), sub, cam, t_far, initial_mesh.scene());
  double raw_both_one;
  {
    ThreadLimit one(1);
    raw_both_one = rawRaysPerSecond(surface.scene(), sub, cam, t_far, initial_mesh.scene());
  }
  // OctoMap castRay reference on a few views.
  const ReferenceScorer reference(map, surface, ip, &initial_mesh);
  w.reset();
  for (int i = 0; i < reference_views && i < static_cast<int>(cands.views.size()); ++i) reference.score(cands.views[i]);
  const double ref_rate = reference_views * cam.pixelCount() / w.seconds();

  const double scorer_rate = stats.raysPerSecond();
  std::printf("\n%-60s %9s %10s\n", "ray casting, pixel rays per second", "Mrays/s", "vs raw");
  std::printf("%-60s %9.2f %9.0f%%\n", "plan3d scorer, mesh normals + crease rule, 2 thr", scorer_rate / 1e6,
              100 * scorer_rate / raw_both);
  std::printf("%-60s %9.2f %9.0f%%\n", "plan3d scorer, mesh normals + crease rule, 1 thr", one_stats.raysPerSecond() / 1e6,
              100 * one_stats.raysPerSecond() / raw_both_one);
  std::printf("%-60s %9.2f %10s\n", "raw Embree: boundary quads + mesh near each hit, 2 thr", raw_both / 1e6, "100%");
  std::printf("%-60s %9.2f %10s\n", "raw Embree: boundary quads + mesh near each hit, 1 thr", raw_both_one / 1e6, "100%");
  std::printf("%-60s %9.2f %9.0f%%\n", "plan3d scorer, map normals (no mesh queries), 2 thr", map_stats.raysPerSecond() / 1e6,
              100 * map_stats.raysPerSecond() / raw);
  std::printf("%-60s %9.2f %10s\n", "raw Embree: boundary quads only, 2 thr", raw / 1e6, "100%");
  std::printf("%-60s %9.2f %10s\n", "raw Embree: boundary quads only, 1 thr", raw_one / 1e6, "");
  std::printf("%-60s %9.2f %10s\n", "raw Embree: initial mesh only (full rays), 2 thr", raw_mesh / 1e6, "");
  std::printf("%-60s %9.3f %9.2f%%\n", "OctoMap castRay reference (mesh normals), 1 thr", ref_rate / 1e6,
              100 * ref_rate / raw_both_one);
  std::printf("\nscored %zu candidates in %.1f s (%.1f ms each); thread scaling %.2fx on %d threads (same %zu views)\n",
              obs.size(), stats.seconds, 1000 * stats.seconds / obs.size(),
              two_stats.raysPerSecond() / one_stats.raysPerSecond(), activeThreads(), sub.size());
  std::printf("observations: %.1f MiB (%.0f bytes per candidate, %.2f bytes per observed voxel, %.0f voxels each)\n",
              obs_bytes / 1048576.0, double(obs_bytes) / obs.size(), double(obs_bytes) / std::max<size_t>(obs_voxels, 1),
              double(obs_voxels) / obs.size());
  // Motion search (Alg. 3) over the same candidates.
  const MotionChecker checker(validator, MotionParams::kDefaultCheckStep_m);
  GraphStats gs;
  const ViewpointGraph graph = buildGraph(cands.views, obs, checker, GraphParams(), &gs);
  std::printf("motions: %zu candidates, %zu matchable pairs (%zu near pairs unmatchable), %zu straight, %zu RRT*, "
              "%zu failed, in %.1f s; %zu components, largest %zu\n",
              graph.nodeCount(), gs.pairs, gs.unmatchable, gs.straight, gs.rrt, gs.rrt_failed, gs.seconds,
              graph.componentCount(), graph.largestComponentSize());
  std::printf("memory: map %.0f MiB, grid %.0f MiB, surface %.0f MiB; peak RSS %.2f GiB; total %.0f s\n",
              map.tree().memoryUsage() / 1048576.0, grid.memoryBytes() / 1048576.0, surface.memoryBytes() / 1048576.0,
              peakRssGiB(), total.seconds());
  return 0;
}
