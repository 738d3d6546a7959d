#include "pipeline/job.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/colmap.hpp"
#include "io/json_io.hpp"
#include "scene/capture.hpp"
#include "scene/raycaster.hpp"

namespace plan3d {

namespace {

// The site file's and the options' ROI, zones and flight space over the scene's defaults.
Job withSite(Scene scene, const SiteOptions& options, const Site* site) {
  Job job;
  job.scene = std::move(scene);
  job.roi = job.scene.roi;
  job.space = defaultFlightSpace(job.scene);
  if (site) {
    if (site->has_roi) job.roi = site->roi;
    job.space.no_fly = site->no_fly;
    if (site->has_flight_bounds) job.space.bounds = site->flight_bounds;
    if (site->has_min_altitude) job.space.min_altitude_m = site->min_altitude_m;
    if (site->ground_z_m) job.space.ground_z_m = *site->ground_z_m;
  }
  if (options.roi) job.roi = *options.roi;
  for (const Region& z : options.no_fly) job.space.no_fly.push_back(z);
  if (options.flight_bounds) job.space.bounds = *options.flight_bounds;
  if (options.min_altitude_m) job.space.min_altitude_m = *options.min_altitude_m;
  job.roi.check("roi");
  job.space.check("flight_space");
  return job;
}

}  // namespace

Job loadJob(const SiteOptions& options) {
  const std::optional<Site> site =
      options.site_file.empty() ? std::nullopt : std::optional<Site>(loadSite(options.site_file));
  return withSite(loadScene(options.scene, options.mesh), options, site ? &*site : nullptr);
}

Job loadSiteJob(const SiteOptions& options, const std::string& name) {
  const std::optional<Site> site =
      options.site_file.empty() ? std::nullopt : std::optional<Site>(loadSite(options.site_file));
  Scene scene;
  scene.name = name;
  if (options.roi) {
    scene.roi = *options.roi;
  } else if (site && site->has_roi) {
    scene.roi = site->roi;
  } else {
    throw InputError("roi", "missing", "a map without a scene needs the ROI: give it in the request or the site");
  }
  scene.roi.check("roi");
  scene.ground_z_m = site && site->ground_z_m ? *site->ground_z_m : scene.roi.bounds().min_m.z();
  scene.building_bounds = scene.roi.bounds();
  return withSite(std::move(scene), options, site ? &*site : nullptr);
}

void ScanOptions::check() const {
  if (pattern != "circle" && pattern != "meander" && pattern != "auto")
    throw InputError("pattern", pattern, "must be circle, meander or auto");
  if (views < 1 || views > 100000) throw InputError("views", toText(views), "must be within [1, 100000]");
  if (radius_m) requirePositive(*radius_m, "radius");
  if (altitude_m) requirePositive(*altitude_m, "altitude");
  if (extent_m) requirePositive(*extent_m, "extent");
  camera.intrinsics().check("camera");
}

ViewPose viewPoseOf(const Eigen::Isometry3d& world_from_camera) {
  const Vec3 forward = world_from_camera.linear().col(2);
  const Vec3 position = world_from_camera.translation();
  return ViewPose::lookingAt(position, position + forward);
}

std::vector<ViewPose> initialPatternViews(const Job& job, const ScanOptions& options,
                                          std::string* pattern_flown) {
  options.check();
  const Box3 roi = job.roi.bounds();
  const double ground = job.scene.ground_z_m;
  std::string pattern = options.pattern;
  if (pattern == "auto") {
    pattern = std::max(roi.size().x(), roi.size().y()) <= ScanOptions::kCircleMaxExtent_m ? "circle" : "meander";
  }
  if (pattern_flown) *pattern_flown = pattern;
  if (pattern == "circle") {
    CirclePattern p = CirclePattern::defaultFor(roi, ground);
    p.views = options.views;
    if (options.radius_m) p.radius_m = *options.radius_m;
    if (options.altitude_m) p.altitude_m = *options.altitude_m;
    return circleViews(roi, ground, p);
  }
  MeanderPattern p = MeanderPattern::defaultFor(roi, ground);
  p.views = options.views;
  if (options.extent_m) p.extent_x_m = p.extent_y_m = *options.extent_m;
  if (options.altitude_m) p.altitude_m = *options.altitude_m;
  return meanderViews(roi, ground, p);
}

InitialScan runInitialScan(const Job& job, const ScanOptions& options) {
  options.check();
  InitialScan scan;
  if (!options.colmap_workspace.empty()) {
    ColmapWorkspace ws = readColmapWorkspace(options.colmap_workspace, options.depth_type);
    scan.source = "colmap " + options.colmap_workspace;
    scan.images = std::move(ws.images);
    scan.skipped = std::move(ws.skipped);
    for (const PosedDepth& im : scan.images) scan.views.push_back(viewPoseOf(im.world_from_camera));
    return scan;
  }
  std::string pattern;
  scan.views = initialPatternViews(job, options, &pattern);
  scan.source = "simulated " + pattern;
  const MeshRaycaster raycaster(job.scene.mesh);
  scan.images = simulateCapture(raycaster, options.camera.intrinsics(), scan.views);
  return scan;
}

double autoMaxRange(const std::vector<ViewPose>& views, const Box3& roi) {
  double farthest = 0;
  for (const ViewPose& v : views) {
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? roi.max_m.x() : roi.min_m.x(), (c & 2) ? roi.max_m.y() : roi.min_m.y(),
                        (c & 4) ? roi.max_m.z() : roi.min_m.z());
      farthest = std::max(farthest, (corner - v.position_m).norm());
    }
  }
  return std::clamp(1.1 * farthest, 20.0, 200.0);
}

Box3 planningBounds(const Job& job) { return job.space.bounds.united(job.roi.bounds()); }

double autoResolution(const Job& job) {
  const Vec3 size = planningBounds(job).size();
  double res = MapParams::kDefaultResolution_m;
  while (size.prod() / (res * res * res) > kMaxPlanningVoxels) res *= 2;
  return res;
}

MapParams mapParamsFor(const Job& job, const InitialScan& scan, MapParams base, bool auto_max_range) {
  if (auto_max_range) base.max_range_m = autoMaxRange(scan.views, job.roi.bounds());
  base.bounded = true;
  base.bounds = planningBounds(job).expanded(1.0);
  base.check();
  return base;
}

OccupancyMap buildMap(const InitialScan& scan, const MapParams& params, double* integration_s) {
  OccupancyMap map(params);
  Stopwatch watch;
  for (const PosedDepth& image : scan.images) map.integrate(image);
  if (integration_s) *integration_s = watch.seconds();
  return map;
}

}  // namespace plan3d
