#pragma once
/// The graph service: builds the candidate graph of the live map (kept in sync from the mapping
/// service's topics, services/map_sync.hpp) and the site's ROI (--site or --roi: required, no
/// scene is loaded), and publishes it (latched) with RViz markers. It builds when the map changed
/// enough, with its own settings, and on request (service plan3d/graph), with the request's. Each
/// graph names the map update it was built on and its settings, and is saved in the graph folder
/// (if set), so a planner on the same machine plans on it instead of building it again.

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <optional>

#include "services/dds/service.hpp"
#include "services/dds/types.hpp"
#include "pipeline/prepare.hpp"
#include "services/map_sync.hpp"
#include "services/status.hpp"

namespace plan3d::services {

/// What a graph of a live map is built with, besides the map: the key a planner and the graph
/// service compare (its JSON form) to tell whether a graph is the one a request needs.
struct GraphSettings {
  SiteOptions site;
  GraphOptions graph;
  CameraSettings camera;  ///< the flight camera: one scoring ray per pixel
  /// Where the drone has flown (known free): where candidates grow from, unless graph.seeds.
  std::vector<ViewPose> seeds;
  template <class V>
  void fields(V&& v) {
    v(Field{"site", "", "the site"}, site);
    v(Field{"graph", "", "candidate graph"}, graph);
    v(Field{"camera", "", "camera"}, camera);
    v(Field{"seeds", "", "where the drone has flown"}, seeds);
  }
  /// A live map has no initial scan: normals from the map unless a mesh file is named.
  void forLiveMap() {
    if (graph.normals == "initial-scan") graph.normals = "map";
  }
  void check() const;
  /// The JSON form, compact. Compared as text: build from fromKey(key), label with key (a
  /// second round trip through JSON may move a converted number by an ulp).
  std::string key() const;
  static GraphSettings fromKey(const std::string& json, const std::string& field);
  /// A request's settings come from anyone on the domain, and some name a file the loaders would
  /// open on this machine (a scene mesh, a site or any OGR source, a CRS definition, a normals
  /// mesh): each may only repeat what this service was started with (`own`). Built-in scenes,
  /// EPSG codes and the normals keywords name no file. Throws InputError naming field.path.
  void checkFilesAgainst(const GraphSettings& own, const std::string& field) const;
  /// Where two keys differ (JSON paths, at most `max`), to say why a graph was not reused.
  static std::string differences(const std::string& a, const std::string& b, size_t max = 4);
  /// The stages that build this graph on `map` (a live map: no scene, no scan images).
  std::unique_ptr<Preparation> prepare(std::unique_ptr<OccupancyMap> map, const std::string& name) const;
};

struct GraphServiceOptions {
  SiteOptions site;
  GraphOptions graph;
  CameraSettings camera;  ///< the flight camera: one scoring ray per pixel
  /// Rebuild when this share of the ROI's voxels changed state since the last build.
  double rebuild_fraction = 0.01;
  /// ... once the map has had no new update for this long (s): not mid-flight, where each
  /// build would take the cores the mapping service needs while images arrive.
  double rebuild_quiet_s = 5.0;
  /// Where built graphs are saved (graph-<map update>-<build>.bin), for planners on this machine
  /// (their --graph-dir) to plan on; empty: not saved (a planner then builds its own).
  std::string graph_dir;
  size_t keep_graphs = 4;  ///< saved graphs kept (the newest); older ones are deleted
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"site", "", "the site"}, site);
    v(Field{"graph", "", "candidate graph"}, graph);
    v(Field{"camera", "", "camera"}, camera);
    v(Field{"rebuild_fraction", "rebuild-fraction", "rebuild when this share of the ROI's voxels changed"},
      rebuild_fraction);
    v(Field{"rebuild_quiet_s", "rebuild-quiet", "rebuild once the map had no new update for this long (s)"},
      rebuild_quiet_s);
    v(Field{"graph_dir", "graph-dir", "save built graphs here, for planners on this machine to plan on"},
      graph_dir);
    v(Field{"keep_graphs", "keep-graphs", "saved graphs kept (the newest)"}, keep_graphs);
  }
};

class GraphService {
 public:
  GraphService(const dds::Participant& p, StatusPublisher& status, const GraphServiceOptions& options);
  void run(const std::atomic<bool>& stop);
  size_t builds() const { return builds_; }

 private:
  using Request = plan3d_msgs_srv_dds__Graph_Request_;
  using Response = plan3d_msgs_srv_dds__Graph_Response_;
  struct Built {
    uint32_t sequence = 0, scans = 0;
    std::string key, file;
    size_t views = 0, edges = 0;
    double build_s = 0;
  };
  /// Builds, publishes and saves the graph of `snapshot` with the settings `key` (their JSON:
  /// a graph is built from what its key says, and labelled with that very text).
  Built build(OccupancyMapSync::Snapshot snapshot, const std::string& key);
  /// Whether enough of the ROI changed since the last build on change (and notes the states).
  bool changedEnough(const OccupancyMap& map);
  /// A request, copied out of its sample and checked, that may wait for its map update.
  struct Asked {
    uint64_t guid = 0;
    int64_t seq = 0;
    std::string key;  // its settings' JSON
    uint32_t map_sequence = 0;
    dds_instance_handle_t requester = 0;
    std::chrono::steady_clock::time_point deadline;
  };
  /// Checks a request: refused at once if bad, answered if our map has its update, else it
  /// waits (while the loop serves others) until the update comes or for 10 s.
  void take(const Request& request, dds_instance_handle_t requester);
  /// Answers the waiting requests whose update came, refuses those out of time.
  void serveWaiting();
  void answer(const Asked& asked);
  void refuse(const Asked& asked, const std::string& error);
  /// Requests waiting for their map update, oldest first; at most kMaxWaiting (more are refused).
  std::deque<Asked> waiting_;
  static constexpr size_t kMaxWaiting = 16;

  StatusPublisher& status_;
  GraphServiceOptions options_;
  GraphSettings own_;  // what a graph on change is built with; a request's files must repeat its
  Job job_;
  OccupancyMapSync sync_;
  dds::ServiceServer<Request, Response> server_;
  dds::Topic<plan3d_msgs_msg_dds__CandidateGraph_> graph_topic_;
  dds::Topic<visualization_msgs_msg_dds__MarkerArray_> markers_topic_;
  dds::Writer<plan3d_msgs_msg_dds__CandidateGraph_> graphs_;
  dds::Writer<visualization_msgs_msg_dds__MarkerArray_> markers_;
  std::vector<VoxelState> last_states_;  // ROI voxel states at the last build on change
  std::optional<uint32_t> checked_sequence_;  // the map update last looked at for a change
  std::optional<uint32_t> seen_sequence_;     // the newest map update seen, and when it came
  std::chrono::steady_clock::time_point seen_at_{};
  std::optional<Built> last_;            // the latest graph
  std::deque<std::string> saved_;        // graph files, oldest first
  size_t builds_ = 0;
};

}  // namespace plan3d::services
