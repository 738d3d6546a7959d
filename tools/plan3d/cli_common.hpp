#pragma once
/// Options shared by the plan3d subcommands, and their conversion to core option structs.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/json_io.hpp"
#include "pipeline/job.hpp"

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

/// "x0,y0,z0,x1,y1,z1" -> box; throws InputError naming `field`.
Box3 parseBox(const std::string& text, const std::string& field);

/// Prints a line to stdout and flushes (progress that a user watches).
void say(const std::string& line);

void addMapCommand(CLI::App& app, int* threads);

}  // namespace plan3d::cli
