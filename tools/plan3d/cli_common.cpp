#include "cli_common.hpp"

#include <iostream>
#include <sstream>

#include "core/error.hpp"

namespace plan3d::cli {

Box3 parseBox(const std::string& text, const std::string& field) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(field, text, "\"" + item + "\" is not a number (expected x0,y0,z0,x1,y1,z1)");
    }
  }
  if (v.size() != 6) throw InputError(field, text, "expected six numbers x0,y0,z0,x1,y1,z1");
  Box3 b(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
  b.check(field);
  return b;
}

void say(const std::string& line) { std::cout << line << std::endl; }

void SiteArgs::add(CLI::App& cmd) {
  cmd.add_option("--scene", scene, "builtin:house|courtyard|street or a mesh file (OBJ, PLY, glTF ...)")
      ->capture_default_str();
  cmd.add_option("--up-axis", up_axis, "up axis of the mesh file: z or y (y-up becomes z-up)")
      ->capture_default_str();
  cmd.add_option("--scale", scale, "scale applied to the mesh file's coordinates")->capture_default_str();
  cmd.add_option("--ground", ground, "add a ground plane at the lowest z: auto|always|never")
      ->capture_default_str();
  cmd.add_option("--site", site_file, "site JSON: roi, no_fly zones, flight_space (docs/FORMATS.md)");
  cmd.add_option("--roi", roi, "region of interest box x0,y0,z0,x1,y1,z1 (m)");
  cmd.add_option("--no-fly", no_fly, "no-fly box x0,y0,z0,x1,y1,z1 (m), repeatable");
  cmd.add_option("--flight-box", flight_box, "allowed flight box x0,y0,z0,x1,y1,z1 (m)");
  cmd.add_option("--min-altitude", min_altitude_m, "minimum altitude above ground (m), default 2");
}

SiteOptions SiteArgs::toOptions() const {
  SiteOptions o;
  o.scene = scene;
  if (up_axis == "z") {
    o.mesh.up_axis = MeshLoadOptions::UpAxis::kZ;
  } else if (up_axis == "y") {
    o.mesh.up_axis = MeshLoadOptions::UpAxis::kY;
  } else {
    throw InputError("--up-axis", up_axis, "must be z or y");
  }
  o.mesh.scale = scale;
  if (ground == "auto") {
    o.mesh.ground = MeshLoadOptions::Ground::kAuto;
  } else if (ground == "always") {
    o.mesh.ground = MeshLoadOptions::Ground::kAlways;
  } else if (ground == "never") {
    o.mesh.ground = MeshLoadOptions::Ground::kNever;
  } else {
    throw InputError("--ground", ground, "must be auto, always or never");
  }
  o.mesh.check();
  o.site_file = site_file;
  if (!roi.empty()) o.roi = Region::fromBox(parseBox(roi, "--roi"));
  for (size_t i = 0; i < no_fly.size(); ++i)
    o.no_fly.push_back(Region::fromBox(parseBox(no_fly[i], "--no-fly[" + toText(i) + "]")));
  if (!flight_box.empty()) o.flight_bounds = parseBox(flight_box, "--flight-box");
  o.min_altitude_m = min_altitude_m;
  return o;
}

void ScanArgs::add(CLI::App& cmd) {
  cmd.add_option("--pattern", pattern, "initial overhead pattern: circle|meander|auto (circle up to 80 m)")
      ->capture_default_str();
  cmd.add_option("--views", views, "views of the initial pattern")->capture_default_str();
  cmd.add_option("--radius", radius_m, "circle radius (m); default scales with the ROI");
  cmd.add_option("--altitude", altitude_m, "pattern altitude above ground (m); default clears the roof");
  cmd.add_option("--extent", extent_m, "meander: side of the covered square (m)");
  cmd.add_option("--colmap", colmap, "read the initial scan from a COLMAP dense workspace instead");
  cmd.add_option("--depth-type", depth_type, "COLMAP depth maps: geometric|photometric")->capture_default_str();
  cmd.add_option("--width", width_px, "camera width (px)")->capture_default_str();
  cmd.add_option("--height", height_px, "camera height (px)")->capture_default_str();
  cmd.add_option("--focal", focal_px, "camera focal length (px)")->capture_default_str();
  cmd.add_option("--resolution", resolution_m,
                 "map voxel size (m); default 0.2 (the paper's), doubled for very large volumes");
  cmd.add_flag("--unbounded-map", unbounded,
               "integrate everything the scan sees (default: only the flight space and the ROI)");
  cmd.add_option("--max-range", max_range_m,
                 "depth beyond this only clears space up to it (m); default: reaches the whole ROI");
}

ScanOptions ScanArgs::toOptions() const {
  ScanOptions o;
  o.pattern = pattern;
  o.views = views;
  o.radius_m = radius_m;
  o.altitude_m = altitude_m;
  o.extent_m = extent_m;
  o.colmap_workspace = colmap;
  o.depth_type = depth_type;
  o.camera = CameraIntrinsics::make(width_px, height_px, focal_px);
  o.check();
  return o;
}

MapParams ScanArgs::mapParams(const InitialScan& scan, const Job& job) const {
  MapParams p;
  p.resolution_m = resolution_m ? *resolution_m : autoResolution(job);
  if (max_range_m) p.max_range_m = *max_range_m;
  p = mapParamsFor(job, scan, p, !max_range_m.has_value());
  if (unbounded) p.bounded = false;
  return p;
}

}  // namespace plan3d::cli
