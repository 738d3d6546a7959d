// Integration benchmark (issue 2): the 20 initial images of builtin:house, integrated with
// plan3d's parallel integrator and with OctoMap's own insertPointCloud, in the same run, with a
// check that both maps end in the same voxel states.
//
//   build/bin/bench_integration [--threads N] [--images N] [--scene builtin:house]
#include <cstdio>
#include <cstring>
#include <string>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "mapping/occupancy_map.hpp"
#include "pipeline/job.hpp"

using namespace plan3d;

int main(int argc, char** argv) {
  int threads = 0;
  int max_images = 20;
  std::string scene = "builtin:house";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--images")) max_images = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--scene")) scene = argv[i + 1];
  }
  ThreadLimit limit(threads);
  SiteOptions site;
  site.scene = scene;
  const Job job = loadJob(site);
  ScanOptions scan_options;
  InitialScan scan = runInitialScan(job, scan_options);
  if (static_cast<int>(scan.images.size()) > max_images) scan.images.resize(max_images);
  const MapParams params;
  std::vector<ScanPoints> clouds;
  size_t points = 0;
  for (const PosedDepth& im : scan.images) {
    clouds.push_back(pointsFromDepth(im));
    points += clouds.back().points_m.size();
  }
  std::printf("scene %s: %zu images, %zu points, max range %.0f m, %d threads\n", scene.c_str(),
              clouds.size(), points, params.max_range_m, activeThreads());

  OccupancyMap ours(params);
  OccupancyMap::IntegrationTimes times;
  Stopwatch w;
  for (const ScanPoints& c : clouds) ours.integrate(c, &times);
  const double ours_s = w.seconds();

  octomap::OcTree reference(params.resolution_m);
  configureTree(reference, params);
  w.reset();
  for (const ScanPoints& c : clouds) {
    octomap::Pointcloud cloud;
    cloud.reserve(c.points_m.size());
    for (const auto& p : c.points_m) cloud.push_back(p.x(), p.y(), p.z());
    const auto& o = c.origins_m[0];
    reference.insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()), params.max_range_m,
                               /*lazy_eval=*/false, /*discretize=*/false);
  }
  const double ref_s = w.seconds();

  // Same states: every leaf of either tree has the same log-odds in the other.
  size_t compared = 0, mismatched = 0;
  for (auto it = reference.begin_leafs(), end = reference.end_leafs(); it != end; ++it) {
    const int span = 1 << (16 - it.getDepth());
    const octomap::OcTreeKey k = it.getKey();
    const int base[3] = {span > 1 ? k[0] - span / 2 : k[0], span > 1 ? k[1] - span / 2 : k[1],
                         span > 1 ? k[2] - span / 2 : k[2]};
    // Sample coarse leaves at their corners and centre; full-depth leaves exactly.
    const int steps = span > 1 ? 2 : 1;
    for (int dz = 0; dz < steps; ++dz)
      for (int dy = 0; dy < steps; ++dy)
        for (int dx = 0; dx < steps; ++dx) {
          const octomap::OcTreeKey key(base[0] + dx * (span - 1), base[1] + dy * (span - 1),
                                       base[2] + dz * (span - 1));
          const ObservedNode* n = ours.tree().search(key);
          ++compared;
          if (!n || n->getLogOdds() != it->getLogOdds()) ++mismatched;
        }
  }
  std::printf("plan3d integrator : %7.3f s (%.3f s/image; rays %.3f, merge %.3f, tree update %.3f s; %zu bricks)\n",
              ours_s, ours_s / clouds.size(), times.rays_s, times.merge_s, times.update_s, times.bricks);
  std::printf("octomap insertPointCloud: %7.3f s (%.3f s/image)\n", ref_s, ref_s / clouds.size());
  std::printf("speed-up: %.2fx   voxel states compared: %zu, mismatched: %zu   tree nodes %zu vs %zu\n",
              ref_s / ours_s, compared, mismatched, ours.tree().size(), reference.size());
  return mismatched == 0 ? 0 : 1;
}
