#pragma once
/// Options shared by the plan3d subcommands, and their conversion to core option structs.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/json_io.hpp"
#include "io/graph_file.hpp"
#include "pipeline/graph_build.hpp"
#include "pipeline/evaluate.hpp"
#include "pipeline/job.hpp"
#include "pipeline/prepare.hpp"

namespace plan3d::cli {

/// Scene and site options (--scene, --up-axis, --scale, --ground, --site, --roi, --no-fly,
/// --flight-box, --min-altitude).
struct SiteArgs {
  std::string scene = "builtin:house";
  std::string up_axis = "z";
  double scale = 1.0;
  std::string ground = "auto";
  std::string site_file;
  std::string roi;
  std::vector<std::string> no_fly;
  std::string flight_box;
  std::optional<double> min_altitude_m;

  void add(CLI::App& cmd);
  SiteOptions toOptions() const;
};

/// Initial-scan and map options (--pattern, --views, --radius, --altitude, --extent, --colmap,
/// --resolution, --max-range, camera size).
struct ScanArgs {
  std::string pattern = "auto";
  int views = 20;
  std::optional<double> radius_m, altitude_m, extent_m;
  std::string colmap;
  std::string depth_type = "geometric";
  int width_px = CameraIntrinsics::kDefaultWidthPx;
  int height_px = CameraIntrinsics::kDefaultHeightPx;
  double focal_px = CameraIntrinsics::kDefaultFocalPx;
  std::optional<double> resolution_m;
  std::optional<double> max_range_m;
  bool unbounded = false;

  void add(CLI::App& cmd);
  ScanOptions toOptions() const;
  /// The map's sensor model; an unset max range reaches the whole ROI from the scan's views.
  MapParams mapParams(const InitialScan& scan, const Job& job) const;
};

/// Candidate, scoring and motion options (--candidates, --base-step, --normals, --k, --alpha ...).
struct GraphArgs {
  int max_candidates = CandidateParams::kDefaultMaxCount;
  int min_candidates = 1000;
  double base_step_m = 1.5;
  double step_growth = 0.08;
  double orientation_noise = 1.0;
  uint64_t seed = 1;
  std::string seeds_file;
  std::string normals = "initial-scan";
  double scoring_range_m = InfoParams::kDefaultMaxRange_m;
  double discount = InfoParams::kDefaultDiscount;
  double resolution_threshold_px = InfoParams::kDefaultResolutionThreshold_px;
  double resolution_falloff_per_px = InfoParams::kDefaultResolutionFalloff_per_px;
  int k_neighbors = GraphParams::kDefaultNeighbors;
  double alpha = GraphParams::kDefaultAlpha;
  double check_step_m = MotionParams::kDefaultCheckStep_m;
  double drone_width_m = 2 * DroneModel::kDefaultHalfWidth_m;
  double drone_height_m = 2 * DroneModel::kDefaultHalfHeight_m;
  double margin_m = DroneModel::kDefaultMargin_m;

  void add(CLI::App& cmd);
  /// @param camera the flight camera (the scan's): one scoring ray per pixel
  GraphOptions toOptions(const CameraIntrinsics& camera) const;
  DroneModel drone() const;
};

/// Everything up to the candidate graph, from the command line (--map, --graph reuse files).
using Prepared = PreparedJob;
Prepared prepare(const SiteArgs& site, const ScanArgs& scan, const GraphArgs& graph, const std::string& map_file,
                 const std::string& graph_file, bool build_graph);

/// JSON summary of a graph build.
Json graphSummary(const Prepared& p, bool list);

/// Evaluation options (--max-distance, --max-incidence, --min-views, --delta, --voxel, --gt-spacing,
/// --depth-noise, --precise-sigma, --noise-seed).
struct EvalArgs {
  double max_distance_m = FusionParams().max_distance_m;
  double max_incidence_deg = FusionParams().max_incidence_deg;
  int min_views = FusionParams().min_views;
  double delta_m = EvalParams().delta_m;
  double voxel_m = EvalParams().voxel_m;
  double gt_spacing_m = EvalParams().gt_spacing_m;
  double depth_noise = FusionParams().noise_per_m2;
  double precise_sigma_m = FusionParams().precise_sigma_m;
  uint64_t noise_seed = FusionParams().seed;
  void add(CLI::App& cmd);
  EvalParams toParams(const CameraIntrinsics& camera) const;
};
Json evalToJson(const EvalResult& r, const GroundTruth& gt, const EvalParams& params);

/// "x0,y0,z0,x1,y1,z1" -> box; throws InputError naming `field`.
Box3 parseBox(const std::string& text, const std::string& field);

/// Prints a line to stdout and flushes (progress that a user watches).
void say(const std::string& line);

void addMapCommand(CLI::App& app, int* threads);
void addGraphCommand(CLI::App& app);
void addPlanCommand(CLI::App& app);
void addEvalCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);
void addDdsCommands(CLI::App& app);

}  // namespace plan3d::cli
