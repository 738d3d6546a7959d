#include "seeds.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "io/graph_file.hpp"
#include "io/plan_json.hpp"
#include "mapping/voxel_changes.hpp"
#include "pipeline/plan_job.hpp"
#include "pipeline/prepare.hpp"
#include "scene/capture.hpp"
#include "scene/raycaster.hpp"
#ifdef PLAN3D_FUZZ_DDS
#include "cdr.hpp"
#include "services/dds/convert.hpp"
#include "services/graph.hpp"
#include "services/map_snapshot.hpp"
#include "services/requests.hpp"
#endif

namespace fs = std::filesystem;

namespace plan3d::fuzz {
namespace {

void put(const std::string& dir, const std::string& target, const std::string& name, const std::string& bytes) {
  fs::create_directories(fs::path(dir) / target);
  const std::string path = (fs::path(dir) / target / name).string();
  writeFileAtomic(path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); },
                  "fuzz seed");
}

std::string bytesOf(const std::vector<uint8_t>& b) { return std::string(b.begin(), b.end()); }

// The view_observations target's layout: discount, voxel stream length, voxel stream, coarse stream.
std::string observationsInput(const ViewObservations& o) {
  std::string s(8, '\0');
  const float discount = o.discount();
  const auto n = static_cast<uint32_t>(o.encodedVoxels().size());
  std::memcpy(s.data(), &discount, 4);
  std::memcpy(s.data() + 4, &n, 4);
  return s + bytesOf(o.encodedVoxels()) + bytesOf(o.encodedCoarse());
}

}  // namespace

void writeSeeds(const std::string& dir) {
  // builtin:house at 0.8 m voxels, a 10-view initial circle of 64 x 48 images, 40 x 30 scoring
  // rays and 6 candidates: a real map, graph and plan of a few kilobytes each.
  PrepareOptions o;
  o.scan.views = 10;
  o.scan.camera = {64, 48, 37};
  o.scoring_camera = CameraSettings{40, 30, 23};
  o.resolution_m = 0.8;
  o.graph.candidates.max_count = 6;
  Preparation prep(o);
  const ViewpointGraph& graph = prep.graph();
  const std::string tmp = (fs::path(dir) / "tmp.bin").string();
  fs::create_directories(dir);

  // The map seeds: three 16 x 12 images of the scan integrated at 3.2 m (a few hundred nodes; the
  // whole house map would make every execution parse hundreds of kilobytes).
  const InitialScan& scan = prep.scan();
  const MeshRaycaster raycaster(prep.job().scene.mesh);
  const std::vector<ViewPose> tiny_views(scan.views.begin(), scan.views.begin() + 3);
  const std::vector<PosedDepth> tiny = simulateCapture(raycaster, CameraIntrinsics::make(16, 12, 9), tiny_views);
  MapParams small_params = prep.mapParams();
  small_params.resolution_m = kSeedMapResolution_m;
  OccupancyMap small(small_params);
  for (const PosedDepth& image : tiny) small.integrate(image);

  saveGraph(graph, tmp);
  put(dir, "graph_file", "house.bin", readFile(tmp));
  small.save(tmp);
  put(dir, "octomap_ot", "house.ot", readFile(tmp));
  {
    std::ostringstream bt;
    small.tree().writeBinaryConst(bt);
    put(dir, "octomap_bt", "house.bt", bt.str());
  }
  for (size_t i = 0; i < graph.observations.size() && i < 3; ++i)
    put(dir, "view_observations", "house_view" + std::to_string(i), observationsInput(graph.observations[i]));

  PlanJobOptions plan_options;
  plan_options.budget.value = 120;
  const PlanJobResult planned = planJob(prep, plan_options);
  put(dir, "plan_json", "house.json", planToJson(planned.plan, planned.check_errors).dump(1));

  for (const char* site : {"builtin_house.json", "builtin_courtyard.json"})
    put(dir, "site_json", site, readFile((fs::path(PLAN3D_SOURCE_DIR) / "deploy/sites" / site).string()));

  // A tiny image integrated into a fresh map: its voxel changes as an update's runs.
  OccupancyMap fresh(small_params);
  std::vector<OccupancyMap::VoxelChange> changes;
  fresh.integrate(tiny.front(), nullptr, &changes);
  VoxelChangeSet change_set;
  for (const auto& c : changes) change_set.add(c.key, c.after);
  size_t changed = 0;
  const std::vector<uint8_t> runs = change_set.encode(&changed);
  put(dir, "voxel_changes", "house_image0", bytesOf(runs));

#ifdef PLAN3D_FUZZ_DDS
  {
    dds::Owned<octomap_msgs_msg_dds__Octomap_> full, binary;
    dds::toMsg(small, &*full);
    dds::toBinaryMsg(small, &*binary);
    put(dir, "dds_octomap", "house_full", toCdr(*full));
    put(dir, "dds_octomap", "house_binary", toCdr(*binary));
    // The plain OcTree .ot form: OctoMap's header over the same full data.
    std::ostringstream header;
    header << "# Octomap OcTree file\nid OcTree\nsize " << small.tree().size() << "\nres " << small.resolution() << "\ndata\n";
    put(dir, "octomap_ot", "house_octree.ot", header.str() + dds::toString(full->data_));
    put(dir, "mapping_snapshot", "house.snapshot", services::encodeMapSnapshot(small, {1, 0}, {1, 1}));
  }
  {
    // A tiny camera's image of the house, as the mapping service receives it.
    const std::vector<PosedDepth>& images = tiny;
    dds::Owned<sensor_msgs_msg_dds__Image_> image;
    dds::Owned<sensor_msgs_msg_dds__CameraInfo_> info;
    dds::Owned<geometry_msgs_msg_dds__PoseStamped_> pose;
    dds::toMsgs(images.front(), &*image, &*info, &*pose);
    put(dir, "dds_image", "house_16x12", toCdr(*image));
    put(dir, "dds_camera_info", "house_16x12", toCdr(*info));
    put(dir, "dds_pose", "house_view0", toCdr(*pose));
    ScanPoints points = pointsFromDepth(images.front());
    points.points_m.resize(std::min<size_t>(points.points_m.size(), 24));
    dds::Owned<sensor_msgs_msg_dds__PointCloud2_> cloud;
    dds::toMsg(points.points_m, &*cloud);
    put(dir, "dds_point_cloud", "house_24", toCdr(*cloud));
  }
  {
    // The scoring job, task and result the coordinator and a worker exchange.
    dds::Owned<plan3d_msgs_msg_dds__ScoringJob_> job;
    job->job_ = 1;
    dds::toBinaryMsg(small, &job->map_);
    dds::toMsg(prep.job().roi, &job->roi_);
    const Box3 bounds = planningBounds(prep.job());
    dds::toMsg(bounds.min_m, &job->bounds_min_);
    dds::toMsg(bounds.max_m, &job->bounds_max_);
    TriangleMesh mesh;  // two triangles: the normals mesh's form without the house's size
    mesh.vertices_m = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0),
                       Eigen::Vector3f(1, 1, 0)};
    mesh.triangles = {{0, 1, 2}, {1, 3, 2}};
    job->use_mesh_ = true;
    dds::toMsg(mesh, &*job);
    dds::toMsg(prep.scoring().params, &*job);
    put(dir, "dds_scoring_job", "house", toCdr(*job));

    dds::Owned<plan3d_msgs_msg_dds__ScoringTask_> task;
    task->job_ = 1;
    task->task_ = 0;
    task->first_ = 0;
    task->worker_ = dds::dupString("worker-1");
    const size_t n = std::min<size_t>(graph.views.size(), 3);
    dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__ViewPose_, plan3d_msgs_msg_dds__ViewPose_>(task->views_, n);
    for (size_t i = 0; i < n; ++i) dds::toMsg(graph.views[i], &task->views_._buffer[i]);
    put(dir, "dds_scoring_task", "house_3", toCdr(*task));

    dds::Owned<plan3d_msgs_msg_dds__ScoringResult_> result;
    result->job_ = 1;
    result->task_ = 0;
    result->first_ = 0;
    result->worker_ = dds::dupString("worker-1");
    dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__ScoredView_, plan3d_msgs_msg_dds__ScoredView_>(result->views_, n);
    for (size_t i = 0; i < n; ++i) dds::toMsg(graph.observations[i], &result->views_._buffer[i]);
    put(dir, "dds_scoring_result", "house_3", toCdr(*result));
  }
  {
    dds::Owned<plan3d_msgs_msg_dds__Plan_> plan;
    dds::toMsg(planned.plan, planned.check_errors, &*plan);
    put(dir, "dds_plan", "house", toCdr(*plan));
    Plan placed = planned.plan;  // on a site with an origin (rt/plan3d/plan carries it)
    placed.origin = GeoOrigin{52.0, 4.37, 45.0};
    dds::Owned<plan3d_msgs_msg_dds__Plan_> placed_msg;
    dds::toMsg(placed, planned.check_errors, &*placed_msg);
    put(dir, "dds_plan", "house_origin", toCdr(*placed_msg));
    dds::Owned<plan3d_msgs_srv_dds__Plan_Response_> reply;
    reply->ok_ = planned.check_errors.empty();
    reply->error_ = dds::dupString("");
    reply->map_source_ = dds::dupString("scene");
    dds::toMsg(planned.plan, planned.check_errors, &reply->plan_);
    put(dir, "dds_plan_response", "house", toCdr(*reply));
    dds::Owned<plan3d_msgs_srv_dds__Plan_Response_> refused;
    refused->error_ = dds::dupString("budget = -1: must be positive");
    refused->map_source_ = dds::dupString("scene");
    dds::toMsg(Plan(), {"refused: budget = -1: must be positive"}, &refused->plan_);
    put(dir, "dds_plan_response", "refused", toCdr(*refused));

    services::PlanRequestOptions request;
    request.prepare.site.scene = "builtin:house";
    request.prepare.site.roi = prep.job().roi;
    request.prepare.site.no_fly.push_back(Region::fromBox(Box3(Vec3(-5, -5, 0), Vec3(-3, -3, 10))));
    request.prepare.scan = o.scan;
    request.prepare.graph.candidates.max_count = 6;
    request.plan = plan_options;
    request.deadline_s = 30;
    dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> rq;
    services::toRequest(request, rq);
    put(dir, "dds_plan_request", "house", toCdr(*rq));
    // A site in WGS84 (request.site): an origin, a lon/lat ROI and no-fly zone, a flight area.
    services::PlanRequestOptions geo = request;
    geo.prepare.site.roi.reset();
    geo.prepare.site.no_fly.clear();
    geo.prepare.site.inline_site = Json::parse(R"({"origin": {"latitude_deg": 52.0, "longitude_deg": 4.37, "height_m": 45.0},
      "roi": {"polygon_lonlat": [[4.3699, 51.99993], [4.3702, 51.99993], [4.3702, 52.00005], [4.3699, 52.00005]],
              "floor_m": 0, "ceiling_m": 11},
      "no_fly": [{"polygon_lonlat": [[4.3704, 52.0001], [4.3705, 52.0001], [4.3705, 52.00015]], "floor_m": 0,
                  "ceiling_m": 30, "heights": "ground"}],
      "flight_space": {"area": {"polygon_lonlat": [[4.3694, 51.9997], [4.3707, 51.9997], [4.3707, 52.0003],
                                                   [4.3694, 52.0003]], "floor_m": 0, "ceiling_m": 35},
                       "min_altitude_m": 2}})");
    dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> geo_rq;
    services::toRequest(geo, geo_rq);
    put(dir, "dds_plan_request", "house_wgs84", toCdr(*geo_rq));
  }
  {
    // What a planner asks the graph service for: its settings for the house's live map.
    services::GraphSettings settings;
    settings.site.roi = prep.job().roi;
    settings.graph = o.graph;
    settings.camera = o.scan.camera;
    settings.seeds = {graph.views.at(0)};
    settings.forLiveMap();
    dds::Owned<plan3d_msgs_srv_dds__Graph_Request_> rq;
    rq->params_ = dds::dupString(settings.key());
    rq->map_sequence_ = 3;
    put(dir, "dds_graph_request", "house", toCdr(*rq));
  }
  {
    dds::Owned<plan3d_msgs_msg_dds__OccupancyUpdate_> update;
    update->sequence_ = 1;
    update->scans_ = 1;
    update->resolution_ = fresh.resolution();
    update->voxels_ = changed;
    dds::toMsg(bytesOf(runs), &update->runs_);
    put(dir, "dds_occupancy_update", "house_image0", toCdr(*update));
  }
#endif
  fs::remove(tmp);
}

}  // namespace plan3d::fuzz
