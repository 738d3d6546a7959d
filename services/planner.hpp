#pragma once
/// The planning service: answers plan requests (service plan3d/plan), one at a time in a
/// planning thread; reports progress; can be cancelled; publishes every plan (own type, a
/// nav_msgs/Path, RViz markers and, when its site has a WGS84 origin, a geographic_msgs/GeoPath)
/// before it replies. Malformed requests get an error reply; nothing escapes.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "services/dds/service.hpp"
#include "services/dds/types.hpp"
#include "services/graph.hpp"
#include "services/map_sync.hpp"
#include "services/requests.hpp"
#include "services/scoring.hpp"
#include "services/status.hpp"

namespace plan3d::services {

struct PlannerOptions {
  bool local_scoring = false;  ///< never share scoring with the scoring workers on the status topic
  size_t wait_workers = 0;     ///< before the first scoring job, wait up to 30 s for this many workers
  /// The folder of the maps (map_source file) and scene mesh files a request may name; empty: none.
  std::string data_dir;
  /// The site of live and saved maps (ROI, no-fly zones, flight space) where a request gives none.
  SiteOptions site;
  bool live = true;  ///< follow the mapping service's map, for map_source live
  /// Where the graph service saves its graphs (its --graph-dir): a live request plans on the
  /// graph service's graph of the same map update and settings instead of building it; empty:
  /// the planner builds every graph itself.
  std::string graph_dir;
  /// How long a live request waits for the graph service's graph (built on request) (s).
  double graph_timeout_s = 600;
  /// Before a live plan, wait until the map holds every image the drone sent (the mapping
  /// service's stamps reach the newest pose's) and no map sample came for this long (s): above
  /// the mapping service's publish period (1 s by default), for images still on their way.
  double live_quiet_s = 1.5;
  /// But at most this long (s): a mapping service that integrates a burst of full-size images
  /// on a loaded ground station can be a minute behind the drone; an image it dropped never
  /// comes in.
  double live_wait_s = 180;
  /// Requests waiting at most (besides the one planned): a full queue gets an immediate "busy"
  /// reply, so a flood cannot grow memory or delay an operator's request for hours.
  size_t max_queued = 16;
  /// Requests one participant may have waiting or planned at once; more get "busy".
  size_t max_per_client = 4;
  /// A request's cost, candidates x scoring pixels x budget (m; a time budget at the cruise
  /// speed), at most this: the defaults (10000 x 600 x 450 x 900 m) cost 2.4e12, the paper's
  /// largest settings (10000 candidates, 3 km) 8.1e12.
  double max_cost = 2e13;
  void check() const;
  /// A planner that scores alone (tests, one-machine setups).
  static PlannerOptions localScoring() {
    PlannerOptions o;
    o.local_scoring = true;
    return o;
  }
  template <class V>
  void fields(V&& v) {
    v(Field{"local_scoring", "local-scoring", "never use scoring workers"}, local_scoring);
    v(Field{"wait_workers", "wait-workers",
            "before the first scoring job, wait up to 30 s for this many scoring workers (0: use those alive)"},
      wait_workers);
    v(Field{"data_dir", "data-dir", "folder of the maps (map_source file) and scene meshes a request may name"}, data_dir);
    v(Field{"site", "", "site of live and saved maps"}, site);
    v(Field{"live", "no-live", "do not follow the mapping service's map (no map_source live)"}, live);
    v(Field{"graph_dir", "graph-dir",
            "the graph service's graph folder: plan live requests on its graphs instead of building them"},
      graph_dir);
    v(Field{"graph_timeout_s", "graph-timeout", "wait this long for the graph service's graph (s)"}, graph_timeout_s);
    v(Field{"live_quiet_s", "live-quiet",
            "before a live plan, wait until the map holds the drone's images and no map sample came for this "
            "long (s)"},
      live_quiet_s);
    v(Field{"live_wait_s", "live-wait", "but at most this long (s)"}, live_wait_s);
    v(Field{"max_queued", "max-queued", "requests waiting at most; more get a busy reply"}, max_queued);
    v(Field{"max_per_client", "max-per-client", "requests one client may have waiting or planned at once"},
      max_per_client);
    v(Field{"max_cost", "max-cost", "a request's cost (candidates x pixels x budget m) at most this"}, max_cost);
  }
};


/// What a request asks of the planner: candidates x scoring pixels x budget (m; a time budget
/// at the cruise speed). Scoring grows with the first two, the search with the last.
double requestCost(const PlanRequestOptions& request);

class PlannerService {
 public:
  PlannerService(const dds::Participant& p, StatusPublisher& status, const PlannerOptions& options = {});
  ~PlannerService();
  /// Cancels ignored: they named a request of another participant (the guid is no secret: it is
  /// on the public progress topic).
  size_t rejectedCancels() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return rejected_cancels_;
  }
  /// Requests not planned because their client had left when their turn came.
  size_t abandonedRequests() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return abandoned_requests_;
  }
  void run(const std::atomic<bool>& stop);

 private:
  using Request = plan3d_msgs_srv_dds__Plan_Request_;
  using Response = plan3d_msgs_srv_dds__Plan_Response_;
  struct Job {
    uint64_t guid;
    int64_t seq;
    dds_instance_handle_t requester;
    dds::ParticipantKey owner{};  ///< the participant that sent it: only its cancels apply
    std::chrono::steady_clock::time_point received;
    PlanRequestOptions options;
    std::atomic<bool> cancel{false};
    /// Its cancel flag and deadline (deadline_s from its arrival: the client's clock starts then).
    StopToken stop() const {
      StopToken t{StopToken::Clock::time_point::max(), &cancel};
      if (options.deadline_s > 0)
        t.deadline = received + std::chrono::duration_cast<StopToken::Clock::duration>(
                                    std::chrono::duration<double>(options.deadline_s));
      return t;
    }
  };
  /// What a reply says besides the plan: the settings and the map it was planned with.
  struct ReplyInfo {
    std::string options_json;
    std::string map_source;
    uint32_t map_sequence = 0, map_scans = 0;
    VoxelCounts roi_counts;
    std::string graph_source;
    bool geo_path_published = false;
    std::string geo_path_note;  ///< why the plan did not go out on rt/plan3d/geo_path
  };
  void reply(uint64_t guid, int64_t seq, dds_instance_handle_t requester, bool ok, const std::string& error,
             const Plan* plan, const std::vector<std::string>* check_errors, double compute_s,
             const ReplyInfo& info);
  /// The request's stages, on the map its source names (throws InputError for a bad source).
  std::unique_ptr<Preparation> prepare(const Job& job, ReplyInfo* info);
  /// The graph service's graph file for `settings` on the map `snapshot` (which may move on to
  /// the update the graph was built on); "" if there is none (then the planner builds it).
  std::string graphFromService(const std::string& key, OccupancyMapSync::Snapshot& snapshot, const Job& job,
                               std::string* why);
  void progress(const Job& job, const std::string& stage, double fraction, size_t views, double objective);
  void planningThread();
  void reap(std::unique_ptr<Preparation> done);

  const dds::Participant& participant_;
  StatusPublisher& status_;
  PlannerOptions options_;
  std::unique_ptr<OccupancyMapSync> live_;
  struct LatestGraph {
    uint32_t sequence = 0;
    std::string params, file;
  };
  std::optional<LatestGraph> latest_graph_;  // the graph service's latest graph (rt/plan3d/graph)
  std::unique_ptr<StatusMonitor> monitor_;
  std::unique_ptr<ScoringCoordinator> coordinator_;
  dds::ServiceServer<Request, Response> server_;
  dds::ServiceClient<plan3d_msgs_srv_dds__Graph_Request_, plan3d_msgs_srv_dds__Graph_Response_> graph_client_;
  dds::Topic<plan3d_msgs_msg_dds__CandidateGraph_> graph_topic_;
  dds::Reader<plan3d_msgs_msg_dds__CandidateGraph_> graphs_;
  dds::Topic<plan3d_msgs_msg_dds__Progress_> progress_topic_;
  dds::Topic<plan3d_msgs_msg_dds__Cancel_> cancel_topic_;
  dds::Topic<plan3d_msgs_msg_dds__Plan_> plan_topic_;
  dds::Topic<nav_msgs_msg_dds__Path_> path_topic_;
  dds::Topic<visualization_msgs_msg_dds__MarkerArray_> markers_topic_;
  dds::Topic<geographic_msgs_msg_dds__GeoPath_> geo_path_topic_;
  dds::Writer<plan3d_msgs_msg_dds__Progress_> progress_;
  dds::Reader<plan3d_msgs_msg_dds__Cancel_> cancels_;
  dds::Writer<plan3d_msgs_msg_dds__Plan_> plans_;
  dds::Writer<nav_msgs_msg_dds__Path_> paths_;
  dds::Writer<visualization_msgs_msg_dds__MarkerArray_> markers_;
  dds::Writer<geographic_msgs_msg_dds__GeoPath_> geo_paths_;
  /// The origin of the planner's own site (--site), if it has one: live and saved maps are in its
  /// frame, so a request's site must have no other.
  std::optional<GeoOrigin> site_origin_;
  bool told_no_origin_ = false;  // the planning thread's: "no GeoPath" is logged once
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::shared_ptr<Job> running_;
  // Cancels that matched no job yet: request and cancel travel on different topics, so a cancel
  // sent right after its request can be read first. Kept briefly and applied when it arrives
  // (only cancels of one request: a "cancel all" applies to what is already there).
  size_t rejected_cancels_ = 0;  // from another participant than the request's (under mutex_)
  size_t ignored_cancels_ = 0;   // whose writer discovery no longer knows (the serving thread's)
  size_t abandoned_requests_ = 0;  // under mutex_
  struct EarlyCancel {
    uint64_t guid;
    int64_t seq;
    dds::ParticipantKey from;
    std::chrono::steady_clock::time_point received;
  };
  std::deque<EarlyCancel> early_cancels_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  std::thread reaper_;  // frees the previous job while the next one runs
};

}  // namespace plan3d::services
