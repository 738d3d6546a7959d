#include "pipeline/prepare.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/graph_file.hpp"

namespace plan3d {

void PrepareOptions::check() const {
  scan.check();
  graph.check();
  if (resolution_m) requirePositive(*resolution_m, "resolution");
  if (max_range_m) requirePositive(*max_range_m, "max_range");
  if (scoring_camera) scoring_camera->intrinsics().check("scoring_camera");
}

Preparation::Preparation(PrepareOptions options, Progress progress)
    : options_(std::move(options)), progress_(std::move(progress)) {
  options_.check();
  graph_options_ = options_.graph;
  graph_options_.scoring.camera = (options_.scoring_camera ? *options_.scoring_camera : options_.scan.camera).intrinsics();
  graph_options_.graph.seed = graph_options_.candidates.seed;  // one --seed for candidates and RRT*
  graph_options_.check();
}

Preparation::~Preparation() = default;

const Job& Preparation::job() {
  if (!job_) {
    stop_.check("the job (scene and site)");
    job_ = loadJob(options_.site);
  }
  return *job_;
}

const InitialScan& Preparation::scan() {
  if (!scan_) {
    const Job& j = job();
    if (progress_) progress_("the initial scan", 0, 0);
    scan_ = runInitialScan(j, options_.scan, stop_);
  }
  return *scan_;
}

const MapParams& Preparation::mapParams() {
  if (!map_params_) {
    MapParams mp;
    mp.resolution_m = options_.resolution_m ? *options_.resolution_m : autoResolution(job());
    if (options_.max_range_m) mp.max_range_m = *options_.max_range_m;
    mp = mapParamsFor(job(), scan(), mp, !options_.max_range_m.has_value());
    if (!options_.bounded_map) mp.bounded = false;
    map_params_ = mp;
  }
  return *map_params_;
}

void Preparation::useJob(Job job) {
  if (job_) throw std::logic_error("Preparation::useJob after the job was made");
  job_ = std::move(job);
}

void Preparation::useScan(InitialScan scan) {
  if (scan_) throw std::logic_error("Preparation::useScan after the scan was made");
  scan_ = std::move(scan);
}

void Preparation::useMap(std::unique_ptr<OccupancyMap> map) {
  if (map_) throw std::logic_error("Preparation::useMap after the map was made");
  map_ = std::move(map);
}

const OccupancyMap& Preparation::map() {
  if (map_) return *map_;
  stop_.check("the map");
  if (!options_.map_file.empty()) {
    // A saved map needs no scan: its resolution is the file's, and nothing more is integrated.
    map_ = std::make_unique<OccupancyMap>(OccupancyMap::load(options_.map_file, MapParams()));
  } else {
    const InitialScan& s = scan();
    const MapParams& mp = mapParams();
    if (progress_) progress_("the map", 0, s.images.size());
    map_ = std::make_unique<OccupancyMap>(buildMap(s, mp, &integration_s_, stop_));
  }
  return *map_;
}

const FreeSpace& Preparation::space() {
  if (!space_) {
    const OccupancyMap& m = map();
    stop_.check("the free space");
    Stopwatch w;
    space_ = std::make_unique<FreeSpace>(m, job(), graph_options_.candidates.drone,
                                         graph_options_.graph.motion.check_step_m);
    stats_.grid_s = w.seconds();
  }
  return *space_;
}

const ObservableSurface& Preparation::surface() {
  if (!surface_) {
    const VoxelGrid& grid = space().grid;
    stop_.check("the surface");
    Stopwatch w;
    surface_ = std::make_unique<ObservableSurface>(grid, job().roi);
    stats_.surface_s = w.seconds();
  }
  return *surface_;
}

ScoringContext& Preparation::scoring() {
  if (!scoring_) {
    const ObservableSurface& s = surface();
    stop_.check("the normals");
    NormalsMesh normals = makeNormalsMesh(graph_options_, job().scene, [this]() -> const InitialScan& { return scan(); });
    scoring_ = std::make_unique<ScoringContext>(s, std::move(normals), graph_options_.scoring);
    if (make_scorer) scoring_->remote = make_scorer(*this);
  }
  return *scoring_;
}

void checkGraphMatchesMap(const ViewpointGraph& g, const VoxelGrid& grid, const ObservableSurface& surface,
                          const Box3& bounds, const std::string& source) {
  if (std::abs(g.voxel_size_m - grid.resolution()) > 1e-9)
    throw InputError(source, toText(g.voxel_size_m) + " m voxels",
                     "was built on another map: this map's voxels are " + toText(grid.resolution()) + " m");
  if (g.voxel_centers_m.size() != surface.size())
    throw InputError(source, toText(g.voxel_centers_m.size()) + " surface voxels",
                     "was built on another map: this map's ROI surface has " + toText(surface.size()));
  const float tolerance = static_cast<float>(1e-3 * grid.resolution());
  for (uint32_t id = 0; id < surface.size(); ++id) {
    if ((g.voxel_centers_m[id] - surface.centerOf(id).cast<float>()).cwiseAbs().maxCoeff() > tolerance)
      throw InputError(source, "surface voxel " + toText(id),
                       "was built on another map: its centre differs from this map's");
  }
  const Box3 around = bounds.expanded(grid.resolution());
  for (size_t i = 0; i < g.views.size(); ++i) {
    if (!around.contains(g.views[i].position_m))
      throw InputError(source, "view " + toText(i),
                       "lies outside this job's planning volume: built for another site");
  }
}

void Preparation::useGraph(ViewpointGraph graph, const std::string& source) {
  checkGraphMatchesMap(graph, space().grid, surface(), planningBounds(job()), source);
  graph_ = std::move(graph);
}

const ViewpointGraph& Preparation::graph() {
  if (graph_) return *graph_;
  if (!options_.graph_file.empty()) {
    useGraph(loadGraph(options_.graph_file), "graph file " + options_.graph_file);
    graph_loaded_ = true;
    return *graph_;
  }
  const std::vector<ViewPose> seeds = graph_options_.seeds.empty() ? scan().views : std::vector<ViewPose>{};
  const ScoringContext& s = scoring();
  const GraphBuildStats before = stats_;
  graph_ = buildCandidateGraph(job(), seeds, map(), space(), s, graph_options_, &stats_, progress_, stop_);
  stats_.grid_s = before.grid_s;
  stats_.surface_s = before.surface_s;
  return *graph_;
}

}  // namespace plan3d
