#include "pipeline/prepare.hpp"

#include "io/graph_file.hpp"

namespace plan3d {

PreparedJob prepareJob(const PrepareOptions& o, const std::function<void(const std::string&, size_t, size_t)>& progress) {
  PreparedJob p;
  p.job = loadJob(o.site);
  o.scan.check();
  o.graph.check();
  p.scan = runInitialScan(p.job, o.scan);
  MapParams mp = o.map;
  if (o.auto_resolution) mp.resolution_m = autoResolution(p.job);
  mp = mapParamsFor(p.job, p.scan, mp, o.auto_max_range);
  if (!o.bounded_map) mp.bounded = false;
  if (!o.map_file.empty()) {
    p.map = std::make_unique<OccupancyMap>(OccupancyMap::load(o.map_file, mp));
  } else {
    p.map = std::make_unique<OccupancyMap>(buildMap(p.scan, mp, &p.integration_s));
  }
  p.space = std::make_unique<FreeSpace>(*p.map, p.job, o.graph.candidates.drone, o.graph.graph.motion.check_step_m);
  p.scoring = std::make_unique<ScoringContext>(p.job, p.scan, *p.space, o.graph);
  p.graph_options = o.graph;
  if (o.make_scorer) p.scoring->remote = o.make_scorer(p);
  if (!o.graph_file.empty()) {
    p.graph = loadGraph(o.graph_file);
    p.graph_loaded = true;
  } else if (o.build_graph) {
    p.graph = buildCandidateGraph(p.job, p.scan, *p.map, *p.space, *p.scoring, o.graph, &p.stats, progress);
  }
  return p;
}

}  // namespace plan3d
