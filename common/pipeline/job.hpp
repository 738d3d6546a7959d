#pragma once
/// The parts of a planning job that every command and service shares: the scene and site
/// (ROI, no-fly zones, flight space), the initial scan, and the occupancy map built from it.

#include <optional>
#include <string>
#include <vector>

#include "core/stop.hpp"
#include "core/camera.hpp"
#include "core/drone.hpp"
#include "geo/mission.hpp"
#include "io/json_io.hpp"
#include "core/geometry.hpp"
#include "mapping/occupancy_map.hpp"
#include "planning/plan.hpp"
#include "scene/capture.hpp"
#include "scene/scene.hpp"

namespace plan3d {

struct SiteOptions {
  std::string scene = "builtin:house";  ///< "builtin:NAME" or a mesh file
  MeshLoadOptions mesh;
  std::string site_file;                ///< optional JSON site file (see docs/FORMATS.md)
  /// A site given in place (a site file's JSON, e.g. a DDS request's site in WGS84; no zones
  /// file); null: none. With site_file too, its ROI and flight space win, zones add, and the
  /// origins must agree (one frame); without an origin of its own it takes site_file's.
  Json inline_site;
  std::optional<Region> roi;            ///< overrides the scene's default and the site file
  std::vector<Region> no_fly;           ///< added to the site file's zones
  std::optional<Box3> flight_bounds;
  std::optional<double> min_altitude_m;
  /// A mesh in a projected CRS (a city model): placed into the site's ENU frame (needs its origin).
  std::string scene_crs;
  std::optional<Vec3> scene_offset_m;  ///< added to the mesh's coordinates before the CRS transform
  template <class V>
  void fields(V&& v) {
    v(Field{"scene", "scene", "builtin:house|courtyard|street|canopy|porch or a mesh file (OBJ, PLY, glTF ...)"}, scene);
    v(Field{"mesh", "", "mesh file loading"}, mesh);
    v(Field{"site_file", "site",
            "site: JSON (local or WGS84 zones, origin), or GeoJSON/KML/any OGR source (docs/FORMATS.md)"},
      site_file);
    v(Field{"inline_site", "", "a site given in place (a site file's JSON), e.g. by a plan request"}, inline_site);
    v(Field{"scene_crs", "crs", "the scene mesh's CRS (e.g. EPSG:28992): placed at the site's origin"}, scene_crs);
    v(Field{"scene_offset_m", "crs-offset", "added to the mesh's coordinates before --crs (the tile's origin, m)"},
      scene_offset_m);
    v(Field{"roi", "roi", "region of interest (m); default: the scene's buildings"}, roi);
    v(Field{"no_fly", "no-fly", "no-fly zone (m)"}, no_fly);
    v(Field{"flight_bounds", "flight-box", "allowed flight box (m)"}, flight_bounds);
    v(Field{"min_altitude_m", "min-altitude", "minimum altitude above ground (m); default: the site's"},
      min_altitude_m);
  }
};

struct Job {
  Scene scene;
  Region roi;
  FlightSpace space;
  std::optional<GeoOrigin> origin;  ///< the site's WGS84 origin of the local (ENU) frame
  /// The site's flight area (a polygon prism), if it has one. NOTE: the planner keeps the drone
  /// inside it through no-fly zones covering the rest of the flight box (outsideOfArea), so the
  /// motion and position checks stay the one set they are; those zones are the last
  /// `area_zones` of space.no_fly.
  std::optional<PolygonPrism> flight_area;
  size_t area_zones = 0;
  /// The no-fly zones the site drew (without the flight area's).
  std::vector<Region> drawnNoFly() const {
    return {space.no_fly.begin(), space.no_fly.end() - static_cast<std::ptrdiff_t>(area_zones)};
  }
  /// The site as the exports show it (the drawn zones, the flight area's polygon).
  MissionSite missionSite() const {
    MissionSite s{roi, space, flight_area ? flight_area->footprint_m : std::vector<Vec2>{}};
    s.space.no_fly = drawnNoFly();
    return s;
  }
};

/// The part of `bounds` outside the area's footprint, as two simple polygon prisms (cut from the
/// box's sides to the footprint's leftmost and rightmost vertices), each from below to above
/// `bounds`. The footprint must lie inside the box's rectangle.
std::vector<PolygonPrism> outsideOfArea(const std::vector<Vec2>& footprint_m, const Box3& bounds);

/// Loads the scene and the site and validates them. Throws InputError naming the field.
Job loadJob(const SiteOptions& options);
/// The scene mesh of options.scene in options.scene_crs (plus scene_offset_m), placed in the ENU
/// frame at `origin` through PROJ and GeographicLib; heights stay in the mesh's vertical datum
/// taken as the origin's (no geoid grids). Throws InputError for an unknown CRS or a mesh that
/// lands farther than kMaxSiteRadius_m from the origin.
Scene placeSceneInEnu(const SiteOptions& options, const GeoOrigin& origin);
/// The job of a map without a scene mesh (a real site: a live map, a saved one): the ROI (from
/// the options or the site file) is required; the ground is the site's `ground_z_m`, else the ROI's
/// lowest point; the flight space
/// is the site's or the default around the ROI. `options.scene` is not read.
Job loadSiteJob(const SiteOptions& options, const std::string& name);

struct ScanOptions {
  /// circle | meander | auto (a circle for ROIs up to kCircleMaxExtent_m across, else a meander:
  /// from a circle around a large block the far side is out of range).
  std::string pattern = "auto";
  static constexpr double kCircleMaxExtent_m = 80.0;
  int views = CirclePattern::kDefaultViews;
  std::optional<double> radius_m;  ///< circle
  std::optional<double> altitude_m;
  std::optional<double> extent_m;  ///< meander: side of the square it covers
  CameraSettings camera;           ///< the flight camera (the planned flight's too)
  std::string colmap_workspace;    ///< read a real scan instead of simulating one
  std::string depth_type = "geometric";
  /// The COLMAP model's frame: site (the site's local ENU frame already), ecef (model_aligner
  /// --alignment_type ecef) or enu (--alignment_type enu, at colmap_enu_origin).
  std::string colmap_frame = "site";
  std::string colmap_enu_origin;  ///< "lat,lon,height" of the model's ENU frame; default: the site's origin
  /// A similarity transform file (3x4 or 4x4 matrix, row-major, e.g. model_aligner's
  /// --transform_path) taking the model's coordinates into colmap_frame.
  std::string colmap_transform;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"pattern", "pattern", "initial overhead pattern: circle|meander|auto (circle up to 80 m)"}, pattern);
    v(Field{"views", "views", "views of the initial pattern"}, views);
    v(Field{"radius_m", "radius", "circle radius (m); default scales with the ROI"}, radius_m);
    v(Field{"altitude_m", "altitude", "pattern altitude above ground (m); default clears the roof"}, altitude_m);
    v(Field{"extent_m", "extent", "meander: side of the covered square (m)"}, extent_m);
    v(Field{"camera", "", "camera"}, camera);
    v(Field{"colmap_workspace", "colmap", "read the initial scan from a COLMAP dense workspace instead"},
      colmap_workspace);
    v(Field{"depth_type", "depth-type", "COLMAP depth maps: geometric|photometric"}, depth_type);
    v(Field{"colmap_frame", "colmap-frame", "COLMAP model frame: site|ecef|enu (model_aligner's output)"},
      colmap_frame);
    v(Field{"colmap_enu_origin", "colmap-enu-origin", "lat,lon,height of the COLMAP model's ENU frame (default: the site's origin)"},
      colmap_enu_origin);
    v(Field{"colmap_transform", "colmap-transform", "similarity (3x4/4x4 matrix file) from the COLMAP model into --colmap-frame"},
      colmap_transform);
  }
};

struct InitialScan {
  std::string source;             ///< "simulated circle", "colmap <dir>" ...
  std::vector<ViewPose> views;    ///< where the images were taken (roll dropped)
  std::vector<PosedDepth> images;
  std::vector<std::string> skipped;  ///< COLMAP images without depth maps
};

/// The views of the initial overhead pattern (circle or meander; `auto` resolved by the ROI's
/// size), without rendering anything. `pattern`, if given, gets the pattern flown. Ignores
/// options.colmap_workspace. Throws InputError for bad options.
std::vector<ViewPose> initialPatternViews(const Job& job, const ScanOptions& options,
                                          std::string* pattern = nullptr);

/// The initial pattern as a plan: the first flight of a real site, before any map. Its views in
/// order (all captures), joined by straight segments and closed back to the first view.
struct PatternPlan {
  Plan plan;
  std::string pattern;                    ///< circle or meander (auto resolved)
  std::vector<std::string> check_errors;  ///< empty: the plan is good
};
/// Builds the pattern plan and checks it as far as anything is known before the first flight:
/// every segment, at `check_step_m`, keeps the drone's box (with its margin) inside the flight
/// space (bounds, area, minimum altitude) and off every no-fly zone; and, when the scene has a
/// mesh (a simulated or placed model), the segments of the box's centre and corners clear it.
PatternPlan initialPatternPlan(const Job& job, const ScanOptions& options, const DroneModel& drone,
                               const TrajectoryParams& trajectory, double check_step_m);

/// The similarity that takes the COLMAP model's coordinates into the site's ENU frame, from
/// options.colmap_frame, colmap_enu_origin and colmap_transform (identity for a model in the
/// site frame). Throws InputError naming the option (a geo frame without a site origin, a
/// transform that is not a similarity ...).
Eigen::Affine3d siteFromColmapModel(const ScanOptions& options, const std::optional<GeoOrigin>& site_origin);

/// Simulates the initial pattern over the scene, or reads the COLMAP workspace (placed in the
/// site's frame by siteFromColmapModel: poses moved, depths scaled).
InitialScan runInitialScan(const Job& job, const ScanOptions& options, const StopToken& stop = {});

/// The view pose (position, yaw, pitch) closest to a camera pose: its optical axis, roll dropped.
ViewPose viewPoseOf(const Eigen::Isometry3d& world_from_camera);

/// The max range that reaches every ROI corner from every view (+10%), within [20, 200] m.
double autoMaxRange(const std::vector<ViewPose>& views, const Box3& roi);

/// The volume planning looks at: the flight space and the ROI.
Box3 planningBounds(const Job& job);

/// Plan3D's 0.2 m voxels, doubled until the planning volume holds at most kMaxPlanningVoxels:
/// OctoMap at 0.2 m over a 300 x 300 x 60 m block needs ~18 GB, beyond a ground-station laptop.
constexpr double kMaxPlanningVoxels = 150e6;
double autoResolution(const Job& job);

/// The map's parameters for a job: bounded by the planning volume (plus a margin), and with the
/// automatic max range unless `max_range_m` is given.
MapParams mapParamsFor(const Job& job, const InitialScan& scan, MapParams base, bool auto_max_range);

/// Integrates all images into a new map. Writes the integration time (s) if asked.
OccupancyMap buildMap(const InitialScan& scan, const MapParams& params, double* integration_s = nullptr,
                      const StopToken& stop = {});

}  // namespace plan3d
