#include "pipeline/job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/fields.hpp"
#include "core/timer.hpp"
#include "io/colmap.hpp"
#include "geo/crs.hpp"
#include "geo/enu.hpp"
#include "geo/geo_site.hpp"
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
    job.origin = site->origin;
    if (site->has_roi) job.roi = site->roi;
    job.space.no_fly = site->no_fly;
    if (site->has_flight_bounds) job.space.bounds = site->flight_bounds;
    if (site->flight_area) {
      const Box3 area = site->flight_area->bounds();
      job.space.bounds = site->has_flight_bounds ? area.intersection(site->flight_bounds) : area;
      job.flight_area = site->flight_area;
    }
    if (site->has_min_altitude) job.space.min_altitude_m = site->min_altitude_m;
    if (site->ground_z_m) job.space.ground_z_m = *site->ground_z_m;
  }
  if (options.roi) job.roi = *options.roi;
  for (const Region& z : options.no_fly) job.space.no_fly.push_back(z);
  if (options.flight_bounds) job.space.bounds = *options.flight_bounds;
  if (options.min_altitude_m) job.space.min_altitude_m = *options.min_altitude_m;
  if (job.flight_area) {
    job.flight_area->check("site.flight_space.area");
    job.space.bounds.check("flight_space.bounds");
    for (const PolygonPrism& p : outsideOfArea(job.flight_area->footprint_m, job.space.bounds))
      job.space.no_fly.push_back(Region::fromPrism(p));
    job.area_zones = 2;
  }
  job.roi.check("roi");
  job.space.check("flight_space");
  return job;
}

}  // namespace

Scene placeSceneInEnu(const SiteOptions& options, const GeoOrigin& origin) {
  const CrsToWgs84 crs(options.scene_crs, "scene_crs");
  const EnuFrame frame(origin);
  TriangleMesh mesh = loadMesh(options.scene, options.mesh);
  const Vec3 offset = options.scene_offset_m.value_or(Vec3::Zero());
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    Eigen::Vector3f& v = mesh.vertices_m[i];
    GeoPoint g;
    try {
      g = crs.transform(v.cast<double>() + offset, "scene");
      g.check("scene");
    } catch (const InputError& e) {
      throw InputError("scene_crs", options.scene_crs,
                       "cannot place vertex " + toText(i) + " on Earth (" + e.what() + "): check the CRS and the offset");
    }
    v = frame.toLocal(g).cast<float>();
  }
  const Box3 b = mesh.bounds();
  if (std::max(b.max_m.head<2>().norm(), b.min_m.head<2>().norm()) > kMaxSiteRadius_m)
    throw InputError("scene_crs", options.scene_crs,
                     "places the mesh " + toText(std::round(b.center().head<2>().norm())) +
                         " m from the site's origin: check the CRS, the offset and the origin");
  return makeScene(options.scene, std::move(mesh), options.mesh.ground);
}

namespace {

// The site file's and the inline site's parts together: the inline ROI, flight space and heights
// win, zones add (a request cannot lift the site's no-fly zones), one origin.
Site mergedSite(Site file, const Site& given, const std::string& given_field) {
  if (given.origin && file.origin && !sameOrigin(*given.origin, *file.origin))
    throw InputError(given_field + ".origin", originText(*given.origin),
                     "differs from the site file's origin (" + originText(*file.origin) +
                         "): one site has one frame");
  if (!file.origin) file.origin = given.origin;
  if (given.has_roi) {
    file.has_roi = true;
    file.roi = given.roi;
  }
  file.no_fly.insert(file.no_fly.end(), given.no_fly.begin(), given.no_fly.end());
  if (given.has_flight_bounds) {
    file.has_flight_bounds = true;
    file.flight_bounds = given.flight_bounds;
  }
  if (given.flight_area) file.flight_area = given.flight_area;
  if (given.has_min_altitude) {
    file.has_min_altitude = true;
    file.min_altitude_m = given.min_altitude_m;
  }
  if (given.ground_z_m) file.ground_z_m = given.ground_z_m;
  return file;
}

std::optional<Site> siteOf(const SiteOptions& options) {
  std::optional<Site> file;
  if (!options.site_file.empty()) file = loadGeoSite(options.site_file);
  if (options.inline_site.is_null()) return file;
  const std::string field = "site.inline_site";
  const Site given = geoSiteFromJson(options.inline_site, field, file ? file->origin : std::nullopt);
  if (!file) return given;
  return mergedSite(*file, given, field);
}

}  // namespace

std::vector<PolygonPrism> outsideOfArea(const std::vector<Vec2>& footprint_m, const Box3& bounds) {
  const size_t n = footprint_m.size();
  // Counter-clockwise order, so that the walk from the rightmost to the leftmost vertex is the
  // upper chain.
  double area2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 &a = footprint_m[i], &b = footprint_m[(i + 1) % n];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  std::vector<Vec2> ccw = footprint_m;
  if (area2 < 0) std::reverse(ccw.begin(), ccw.end());
  size_t left = 0, right = 0;
  for (size_t i = 1; i < n; ++i) {
    if (ccw[i].x() < ccw[left].x()) left = i;
    if (ccw[i].x() > ccw[right].x()) right = i;
  }
  // A margin around the box, so that the zones also cover its faces.
  constexpr double kMargin_m = 1.0;
  const Box3 b = bounds.united(PolygonPrism{ccw, bounds.min_m.z(), bounds.max_m.z()}.bounds()).expanded(kMargin_m);
  const double x0 = b.min_m.x(), x1 = b.max_m.x(), y0 = b.min_m.y(), y1 = b.max_m.y();
  PolygonPrism upper, lower;
  upper.z_min_m = lower.z_min_m = b.min_m.z();
  upper.z_max_m = lower.z_max_m = b.max_m.z();
  // Upper: left cut, the box's top, right cut, then the footprint from right to left (ccw).
  upper.footprint_m = {Vec2(x0, ccw[left].y()), Vec2(x0, y1), Vec2(x1, y1), Vec2(x1, ccw[right].y())};
  for (size_t i = right;; i = (i + 1) % n) {
    upper.footprint_m.push_back(ccw[i]);
    if (i == left) break;
  }
  // Lower: right cut, the box's bottom, left cut, then the footprint from left to right (ccw).
  lower.footprint_m = {Vec2(x1, ccw[right].y()), Vec2(x1, y0), Vec2(x0, y0), Vec2(x0, ccw[left].y())};
  for (size_t i = left;; i = (i + 1) % n) {
    lower.footprint_m.push_back(ccw[i]);
    if (i == right) break;
  }
  return {upper, lower};
}

Job loadJob(const SiteOptions& options) {
  const std::optional<Site> site = siteOf(options);
  if (!options.scene_crs.empty()) {
    if (!site || !site->origin)
      throw InputError("scene_crs", options.scene_crs, "a mesh in a CRS needs a site with an origin (--site)");
    return withSite(placeSceneInEnu(options, *site->origin), options, &*site);
  }
  return withSite(loadScene(options.scene, options.mesh), options, site ? &*site : nullptr);
}

Job loadSiteJob(const SiteOptions& options, const std::string& name) {
  const std::optional<Site> site = siteOf(options);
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
  if (colmap_frame != "site" && colmap_frame != "ecef" && colmap_frame != "enu")
    throw InputError("colmap_frame", colmap_frame, "must be site, ecef or enu");
  if (!colmap_enu_origin.empty() && colmap_frame != "enu")
    throw InputError("colmap_enu_origin", colmap_enu_origin, "is only read with colmap_frame enu");
}

Eigen::Affine3d siteFromColmapModel(const ScanOptions& o, const std::optional<GeoOrigin>& site_origin) {
  Eigen::Affine3d frame_from_model = Eigen::Affine3d::Identity();
  if (!o.colmap_transform.empty()) {
    const std::string text = readFile(o.colmap_transform, "colmap_transform");
    std::vector<double> v;
    std::istringstream in(text);
    std::string tok;
    while (in >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(x))
        throw InputError("colmap_transform", tok, "is not a number (" + o.colmap_transform + ": a 3x4 or 4x4 matrix)");
      v.push_back(x);
    }
    if (v.size() != 12 && v.size() != 16)
      throw InputError("colmap_transform", toText(v.size()) + " numbers", "must be a 3x4 or 4x4 matrix, row-major");
    Eigen::Matrix3d a;
    Vec3 t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a(r, c) = v[r * 4 + c];
      t[r] = v[r * 4 + 3];
    }
    if (v.size() == 16 && (v[12] != 0 || v[13] != 0 || v[14] != 0 || v[15] != 1))
      throw InputError("colmap_transform", "last row", "must be 0 0 0 1");
    const double det = a.determinant();
    if (!(det > 0)) throw InputError("colmap_transform", "det " + toText(det), "must keep orientation (det > 0)");
    const double scale = std::cbrt(det);
    const Eigen::Matrix3d r = a / scale;
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6)
      throw InputError("colmap_transform", o.colmap_transform, "is not a similarity (scale x rotation + translation)");
    frame_from_model.linear() = a;
    frame_from_model.translation() = t;
  }
  if (o.colmap_frame == "site") return frame_from_model;
  if (!site_origin)
    throw InputError("colmap_frame", o.colmap_frame, "a geo-registered COLMAP model needs the site's origin (--site)");
  const EnuFrame site(*site_origin);
  Eigen::Isometry3d site_from_ecef = site.enuFromEcef();
  if (o.colmap_frame == "ecef") return site_from_ecef * frame_from_model;
  GeoOrigin enu = *site_origin;
  if (!o.colmap_enu_origin.empty()) {
    const std::vector<double> llh = parseNumbers(o.colmap_enu_origin, "colmap_enu_origin", 3, "lat,lon,height");
    enu = GeoOrigin{llh[0], llh[1], llh[2]};
    enu.check("colmap_enu_origin");
  }
  const Eigen::Isometry3d ecef_from_model_enu = EnuFrame(enu).enuFromEcef().inverse();
  return site_from_ecef * ecef_from_model_enu * frame_from_model;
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

PatternPlan initialPatternPlan(const Job& job, const ScanOptions& options, const DroneModel& drone,
                               const TrajectoryParams& trajectory, double check_step_m) {
  drone.check("drone");
  trajectory.check();
  requirePositive(check_step_m, "check_step_m");
  PatternPlan out;
  const std::vector<ViewPose> views = initialPatternViews(job, options, &out.pattern);
  Plan& plan = out.plan;
  plan.method = plan.seed = out.pattern;
  plan.origin = job.origin;
  for (size_t i = 0; i < views.size(); ++i) {
    PlanViewpoint v;
    v.pose = views[i];
    v.node = static_cast<uint32_t>(i);
    plan.viewpoints.push_back(v);
  }
  if (views.size() > 1) {  // closed: back over the first view, which captures nothing again, to land
    plan.viewpoints.push_back(plan.viewpoints.front());
    plan.viewpoints.back().type = PlanViewpoint::Type::kHome;
  }
  std::vector<Vec3> polyline;
  std::vector<double> arcs;
  for (size_t i = 0; i + 1 < plan.viewpoints.size(); ++i)
    plan.segments.push_back({plan.viewpoints[i].pose.position_m, plan.viewpoints[i + 1].pose.position_m});
  for (size_t i = 0; i < plan.viewpoints.size(); ++i) {
    const Vec3& p = plan.viewpoints[i].pose.position_m;
    if (!polyline.empty()) plan.length_m += (p - polyline.back()).norm();
    polyline.push_back(p);
    arcs.push_back(plan.length_m);
  }
  arcs.pop_back();  // the closing view is the first one again: one picture
  if (views.size() <= 1) arcs = {0.0};
  const TrajectoryEstimate t = estimateTrajectory(polyline, arcs, trajectory);
  plan.flight_time_s = t.flight_time_s;
  plan.total_time_s = t.total_time_s;
  plan.budget = {Budget::Kind::kDistance, plan.length_m};

  const Vec3 half = drone.collisionHalfExtent();
  std::optional<MeshRaycaster> raycaster;
  if (!job.scene.mesh.empty()) raycaster.emplace(job.scene.mesh);
  for (size_t i = 0; i < plan.viewpoints.size(); ++i) {
    if (!job.space.allows(plan.viewpoints[i].pose.position_m, half))
      out.check_errors.push_back("viewpoint " + toText(i) + " is outside the flight space or in a no-fly zone");
  }
  for (size_t i = 0; i < plan.segments.size(); ++i) {
    const Vec3 a = plan.segments[i].front(), b = plan.segments[i].back();
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / check_step_m)));
    for (int k = 0; k <= n; ++k) {
      const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
      if (!job.space.allows(p, half)) {
        out.check_errors.push_back("segment " + toText(i) + " leaves the flight space or touches a no-fly zone at " +
                                   toText(p.x()) + "," + toText(p.y()) + "," + toText(p.z()));
        break;
      }
    }
    if (raycaster && len > 0) {
      const Vec3 dir = (b - a) / len;
      for (int c = 0; c < 9; ++c) {
        const Vec3 corner = c == 8 ? Vec3::Zero()
                                   : Vec3((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                          (c & 4) ? half.z() : -half.z());
        if (raycaster->castRay(a + corner, dir, len) < len) {
          out.check_errors.push_back("segment " + toText(i) + " hits the scene's mesh");
          break;
        }
      }
    }
  }
  return out;
}

InitialScan runInitialScan(const Job& job, const ScanOptions& options, const StopToken& stop) {
  options.check();
  stop.check("the initial scan");
  InitialScan scan;
  if (!options.colmap_workspace.empty()) {
    const Eigen::Affine3d site_from_model = siteFromColmapModel(options, job.origin);
    ColmapWorkspace ws = readColmapWorkspace(options.colmap_workspace, options.depth_type);
    scan.source = "colmap " + options.colmap_workspace + (options.colmap_frame == "site" ? "" : " (" + options.colmap_frame + ")");
    // A similarity moves the cameras and scales their depths (COLMAP's depths are in model units).
    const double scale = std::cbrt(site_from_model.linear().determinant());
    for (PosedDepth& im : ws.images) {
      const Eigen::Affine3d moved = site_from_model * im.world_from_camera;
      im.world_from_camera.linear() = moved.linear() / scale;
      im.world_from_camera.translation() = moved.translation();
      if (scale != 1.0)
        for (float& d : im.depth.depth_m) d = static_cast<float>(d * scale);
    }
    scan.images = std::move(ws.images);
    scan.skipped = std::move(ws.skipped);
    for (const PosedDepth& im : scan.images) scan.views.push_back(viewPoseOf(im.world_from_camera));
    return scan;
  }
  std::string pattern;
  scan.views = initialPatternViews(job, options, &pattern);
  scan.source = "simulated " + pattern;
  const MeshRaycaster raycaster(job.scene.mesh);
  // Rendered a few views at a time, so that a cancel or deadline is seen between them.
  constexpr size_t kChunk = 8;
  for (size_t first = 0; first < scan.views.size(); first += kChunk) {
    stop.check("the initial scan");
    const std::vector<ViewPose> part(scan.views.begin() + first,
                                     scan.views.begin() + std::min(scan.views.size(), first + kChunk));
    for (PosedDepth& im : simulateCapture(raycaster, options.camera.intrinsics(), part))
      scan.images.push_back(std::move(im));
  }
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

OccupancyMap buildMap(const InitialScan& scan, const MapParams& params, double* integration_s,
                      const StopToken& stop) {
  OccupancyMap map(params);
  Stopwatch watch;
  for (const PosedDepth& image : scan.images) {
    stop.check("the map");
    map.integrate(image);
  }
  if (integration_s) *integration_s = watch.seconds();
  return map;
}

}  // namespace plan3d
