#include "cli_common.hpp"

#include <iostream>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"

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

namespace plan3d::cli {

void GraphArgs::add(CLI::App& cmd) {
  cmd.add_option("--candidates", max_candidates, "most candidate viewpoints to grow")->capture_default_str();
  cmd.add_option("--min-candidates", min_candidates, "top up with random free positions below this")
      ->capture_default_str();
  cmd.add_option("--base-step", base_step_m, "candidate step at the ROI (m)")->capture_default_str();
  cmd.add_option("--step-growth", step_growth, "step growth per metre from the ROI")->capture_default_str();
  cmd.add_option("--orientation-noise", orientation_noise,
                 "orientation std, in units of the ROI's angular radius seen from the view")
      ->capture_default_str();
  cmd.add_option("--seed", seed, "random seed (candidates, orientations, RRT*)")->capture_default_str();
  cmd.add_option("--seeds", seeds_file, "JSON file with seed viewpoints [{position, yaw_deg, pitch_deg}]");
  cmd.add_option("--normals", normals, "initial-scan | scene | map | MESH_FILE (incidence normals)")
      ->capture_default_str();
  cmd.add_option("--scoring-range", scoring_range_m, "scoring rays stop here (m)")->capture_default_str();
  cmd.add_option("--discount", discount, "xi: views that saturate a voxel")->capture_default_str();
  cmd.add_option("--resolution-threshold", resolution_threshold_px,
                 "beta_r_T: full information while a voxel spans this many pixels")
      ->capture_default_str();
  cmd.add_option("--resolution-falloff", resolution_falloff_per_px,
                 "beta_r_F: information decay per pixel below the threshold")
      ->capture_default_str();
  cmd.add_option("--k", k_neighbors, "neighbours per candidate")->capture_default_str();
  cmd.add_option("--alpha", alpha, "matchability threshold (Eq. 8)")->capture_default_str();
  cmd.add_option("--check-step", check_step_m, "motion check step l (m)")->capture_default_str();
  cmd.add_option("--drone-width", drone_width_m, "drone width incl. propellers (m)")->capture_default_str();
  cmd.add_option("--drone-height", drone_height_m, "drone height (m)")->capture_default_str();
  cmd.add_option("--margin", margin_m, "safety margin around the drone (m)")->capture_default_str();
}

DroneModel GraphArgs::drone() const {
  DroneModel d;
  d.half_extent_m = Vec3(drone_width_m / 2, drone_width_m / 2, drone_height_m / 2);
  d.margin_m = margin_m;
  d.check("drone");
  return d;
}

GraphOptions GraphArgs::toOptions(const CameraIntrinsics& camera) const {
  GraphOptions o;
  o.candidates.max_count = max_candidates;
  o.candidates.min_count = min_candidates;
  o.candidates.base_step_m = base_step_m;
  o.candidates.step_growth = step_growth;
  o.candidates.seed = seed;
  o.candidates.orientation_std_scale = orientation_noise;
  o.candidates.drone = drone();
  o.scoring.camera = camera;
  o.scoring.max_range_m = scoring_range_m;
  o.scoring.discount = discount;
  o.scoring.resolution_threshold_px = resolution_threshold_px;
  o.scoring.resolution_falloff_per_px = resolution_falloff_per_px;
  o.graph.k_neighbors = k_neighbors;
  o.graph.alpha = alpha;
  o.graph.motion.check_step_m = check_step_m;
  o.graph.seed = seed;
  o.normals = normals;
  if (!seeds_file.empty()) {
    const Json j = parseJson(readFile(seeds_file, "--seeds"), seeds_file);
    if (!j.is_array()) throw InputError("--seeds", seeds_file, "must hold a JSON array of viewpoints");
    for (size_t i = 0; i < j.size(); ++i) o.seeds.push_back(viewPoseFromJson(j[i], "seeds[" + toText(i) + "]"));
    if (o.seeds.empty()) throw InputError("--seeds", seeds_file, "holds no viewpoints");
  }
  o.check();
  return o;
}

Prepared prepare(const SiteArgs& site, const ScanArgs& scan_args, const GraphArgs& graph_args,
                 const std::string& map_file, const std::string& graph_file, bool build_graph) {
  PrepareOptions o;
  o.site = site.toOptions();
  o.scan = scan_args.toOptions();
  o.graph = graph_args.toOptions(o.scan.camera);
  if (scan_args.resolution_m) {
    o.auto_resolution = false;
    o.map.resolution_m = *scan_args.resolution_m;
  }
  if (scan_args.max_range_m) {
    o.auto_max_range = false;
    o.map.max_range_m = *scan_args.max_range_m;
  }
  o.bounded_map = !scan_args.unbounded;
  o.map_file = map_file;
  o.graph_file = graph_file;
  o.build_graph = build_graph;
  return prepareJob(o, [](const std::string& stage, size_t done, size_t total) {
    if (stage == "scoring" && (done == total || done % 1024 == 0))
      std::cerr << "\rscoring " << done << "/" << total << (done == total ? "\n" : "") << std::flush;
  });
}

Json graphSummary(const Prepared& p, bool list) {
  const ViewpointGraph& g = p.graph;
  const GraphBuildStats& s = p.stats;
  Json j;
  j["scene"] = p.job.scene.name;
  j["candidates"] = g.nodeCount();
  j["edges"] = g.edges.size();
  j["rrt_edges"] = g.rrt_paths.size();
  j["connected_components"] = g.componentCount();
  j["largest_component"] = g.largestComponentSize();
  j["scoring_s"] = s.scoring.seconds;
  j["rays_per_s"] = s.scoring.raysPerSecond();
  j["motions_s"] = s.motions_s;
  j["memory_bytes"] = s.memory_bytes;
  size_t obs_bytes = 0;
  for (const auto& o : g.observations) obs_bytes += o.memoryBytes();
  j["observation_bytes_per_candidate"] = g.nodeCount() ? obs_bytes / g.nodeCount() : 0;
  j["normals"] = s.normals;
  j["surface_voxels"] = g.voxel_centers_m.size();
  j["roi_nonfree_voxels"] = g.roi_nonfree_voxels;
  j["voxel_size_m"] = g.voxel_size_m;
  j["integration_s"] = p.integration_s;
  j["timings_s"] = {{"grid", s.grid_s}, {"surface", s.surface_s}, {"candidates", s.candidates_s},
                    {"scoring", s.scoring.seconds}, {"motions", s.motions_s}};
  j["candidate_sources"] = {{"grown", s.from_growth}, {"random", s.from_random}, {"seeds_used", s.seeds_used},
                            {"seeds_dropped", s.seeds_dropped}};
  j["motion_pairs"] = {{"pairs", s.motions.pairs}, {"unmatchable", s.motions.unmatchable},
                       {"straight", s.motions.straight}, {"rrt", s.motions.rrt}, {"rrt_failed", s.motions.rrt_failed}};
  if (list) {
    Json c = Json::array();
    for (size_t i = 0; i < g.nodeCount(); ++i) {
      Json v = toJson(g.views[i]);
      v["information"] = g.observations[i].totalInformation();
      v["voxels"] = g.observations[i].voxelCount();
      v["degree"] = g.degree(static_cast<uint32_t>(i));
      c.push_back(v);
    }
    j["candidate_list"] = c;
  }
  return j;
}

}  // namespace plan3d::cli
