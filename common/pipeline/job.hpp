#pragma once
/// The parts of a planning job that every command and service shares: the scene and site
/// (ROI, no-fly zones, flight space), the initial scan, and the occupancy map built from it.

#include <optional>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "mapping/occupancy_map.hpp"
#include "scene/capture.hpp"
#include "scene/scene.hpp"

namespace plan3d {

struct SiteOptions {
  std::string scene = "builtin:house";  ///< "builtin:NAME" or a mesh file
  MeshLoadOptions mesh;
  std::string site_file;                ///< optional JSON site file (see docs/FORMATS.md)
  std::optional<Region> roi;            ///< overrides the scene's default and the site file
  std::vector<Region> no_fly;           ///< added to the site file's zones
  std::optional<Box3> flight_bounds;
  std::optional<double> min_altitude_m;
  template <class V>
  void fields(V&& v) {
    v(Field{"scene", "scene", "builtin:house|courtyard|street or a mesh file (OBJ, PLY, glTF ...)"}, scene);
    v(Field{"mesh", "", "mesh file loading"}, mesh);
    v(Field{"site_file", "site", "site JSON: roi, no_fly zones, flight_space (docs/FORMATS.md)"}, site_file);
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
};

/// Loads the scene and the site and validates them. Throws InputError naming the field.
Job loadJob(const SiteOptions& options);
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

/// Simulates the initial pattern over the scene, or reads the COLMAP workspace.
InitialScan runInitialScan(const Job& job, const ScanOptions& options);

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
OccupancyMap buildMap(const InitialScan& scan, const MapParams& params, double* integration_s = nullptr);

}  // namespace plan3d
