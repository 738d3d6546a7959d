#include "services/planner.hpp"

#include "core/error.hpp"
#include "core/timer.hpp"
#include <algorithm>
#include <filesystem>

#include "geo/geo_site.hpp"
#include "io/graph_file.hpp"
#include "io/options_json.hpp"
#include "scene/scene.hpp"
#include "services/map_sync.hpp"
#include "services/dds/convert.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

PlannerService::PlannerService(const dds::Participant& p, StatusPublisher& status, const PlannerOptions& options)
    : participant_(p),
      status_(status),
      options_(options),
      server_(p, dds::topics::kPlanService),
      graph_client_(p, dds::topics::kGraphService),
      graph_topic_(p, dds::topics::kGraph),
      graphs_(p, graph_topic_, dds::Qos(dds::Profile::kLatched)),
      progress_topic_(p, dds::topics::kProgress),
      cancel_topic_(p, dds::topics::kCancel),
      plan_topic_(p, dds::topics::kPlan),
      path_topic_(p, dds::topics::kPath),
      markers_topic_(p, dds::topics::kPlanMarkers),
      geo_path_topic_(p, dds::topics::kGeoPath),
      progress_(p, progress_topic_, dds::Qos(dds::Profile::kDefault)),
      cancels_(p, cancel_topic_, dds::Qos(dds::Profile::kDefault)),
      plans_(p, plan_topic_, dds::Qos(dds::Profile::kLatched)),
      paths_(p, path_topic_, dds::Qos(dds::Profile::kLatched)),
      markers_(p, markers_topic_, dds::Qos(dds::Profile::kLatched)),
      geo_paths_(p, geo_path_topic_, dds::Qos(dds::Profile::kLatched)) {
  options_.check();
  if (!options_.site.site_file.empty()) site_origin_ = loadGeoSite(options_.site.site_file).origin;  // a bad site fails at start
  if (!options_.local_scoring) {
    monitor_ = std::make_unique<StatusMonitor>(p);
    coordinator_ = std::make_unique<ScoringCoordinator>(p, *monitor_, options_.wait_workers);
  }
  if (options_.live) live_ = std::make_unique<OccupancyMapSync>(p);
  thread_ = std::thread([this] { planningThread(); });
}

PlannerService::~PlannerService() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    for (auto& j : queue_) j->cancel = true;
    if (running_) running_->cancel = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (reaper_.joinable()) reaper_.join();
}

void PlannerService::reply(uint64_t guid, int64_t seq, dds_instance_handle_t requester, bool ok,
                           const std::string& error, const Plan* plan, const std::vector<std::string>* check_errors,
                           double compute_s, const ReplyInfo& info) {
  dds::Owned<Response> r;
  r->guid_ = guid;
  r->seq_ = seq;
  r->ok_ = ok;
  r->error_ = dds::dupString(error);
  r->compute_s_ = compute_s;
  if (plan) {
    dds::toMsg(*plan, *check_errors, &r->plan_, info.options_json);
  } else {
    // A refused request's plan says so: no status "complete", no passed check.
    dds::toMsg(Plan(), {"refused: " + error}, &r->plan_);
    dds_string_free(r->plan_.status_);
    r->plan_.status_ = dds::dupString("refused");
  }
  r->map_source_ = dds::dupString(info.map_source);
  r->map_sequence_ = info.map_sequence;
  r->map_scans_ = info.map_scans;
  r->map_free_ = info.roi_counts.free;
  r->map_occupied_ = info.roi_counts.occupied;
  r->map_unknown_ = info.roi_counts.unknown;
  r->graph_source_ = dds::dupString(info.graph_source);
  r->geo_path_published_ = info.geo_path_published;
  r->geo_path_note_ = dds::dupString(info.geo_path_note);
  const bool sent = server_.reply(*r, requester);
  if (!sent) log("planner", "reply to request " + toText(seq) + " lost: client reader gone");
}

void PlannerService::progress(const Job& job, const std::string& stage, double fraction, size_t views,
                              double objective) {
  dds::Owned<plan3d_msgs_msg_dds__Progress_> m;
  dds::setHeader(&m->header_, "world");
  m->client_ = job.guid;
  m->seq_ = job.seq;
  m->stage_ = dds::dupString(stage);
  m->fraction_ = fraction;
  m->views_ = static_cast<uint32_t>(views);
  m->objective_ = objective;
  progress_.write(*m);
}

namespace {
/// A request refused for load, not for what it says.
struct Busy : std::runtime_error {
  using std::runtime_error::runtime_error;
};
}  // namespace

namespace {

// The request's site over the planner's: its ROI, flight box and altitude win, its zones add.
SiteOptions requestSite(const SiteOptions& planner, const SiteOptions& request) {
  SiteOptions s = planner;
  if (request.roi) s.roi = request.roi;
  s.inline_site = request.inline_site;  // over the planner's site file (SiteOptions::inline_site)
  for (const Region& z : request.no_fly) s.no_fly.push_back(z);
  if (request.flight_bounds) s.flight_bounds = request.flight_bounds;
  if (request.min_altitude_m) s.min_altitude_m = request.min_altitude_m;
  return s;
}

// A file named over the network: directly inside `dir`, and there.
std::string fileInFolder(const std::string& dir_name, const std::string& name, const std::string& field,
                         const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(dir_name, ec);
  const fs::path file = fs::weakly_canonical(dir / name, ec);
  if (ec || name.empty() || file.parent_path() != dir) throw InputError(field, name, "is not in the " + folder);
  if (!fs::is_regular_file(file, ec)) throw InputError(field, name, "no such file in the " + folder);
  return file.string();
}

// A map file named by a request: inside the data folder, and there.
std::string mapInDataDir(const std::string& data_dir, const std::string& name) {
  if (data_dir.empty())
    throw InputError("request.map_file", name, "this planner has no data folder (plan3d serve planner --data-dir)");
  return fileInFolder(data_dir, name, "request.map_file", "data folder");
}

// The scene a request names: a built-in one, or a mesh file in the data folder, never any path
// on this machine (the mesh loader would parse whatever it is given). Checked before the request
// is queued too, so that a bad name neither waits for its error nor holds a place in the queue.
std::string sceneInRequest(const std::string& data_dir, const std::string& scene) {
  const std::string prefix = "builtin:";
  if (scene.rfind(prefix, 0) == 0) {
    const std::vector<std::string> known = builtinSceneNames();
    if (std::find(known.begin(), known.end(), scene.substr(prefix.size())) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + prefix + k;
      throw InputError("request.scene", scene.substr(0, 200), "unknown built-in scene (known: " + list + ")");
    }
    return scene;
  }
  if (data_dir.empty())
    throw InputError("request.scene", scene.substr(0, 200),
                     "is not a built-in scene (builtin:NAME), and this planner has no data folder (--data-dir) "
                     "for mesh files");
  return fileInFolder(data_dir, scene, "request.scene", "data folder");
}

std::chrono::milliseconds toMs(double s) { return std::chrono::milliseconds(static_cast<int64_t>(s * 1000)); }

}  // namespace

void PlannerService::run(const std::atomic<bool>& stop) {
  log("planner", "serving plan3d/plan (" + std::string(coordinator_ ? "distributed" : "local") + " scoring)");
  while (!stop) {
    server_.takeRequests([&](const Request& req, dds_instance_handle_t requester) {
      status_.handled();
      // Nothing escapes a request handler: a bad request is an error reply.
      try {
        auto job = std::make_shared<Job>();
        job->guid = req.guid_;
        job->seq = req.seq_;
        job->requester = requester;
        job->received = std::chrono::steady_clock::now();
        if (!server_.requesterParticipant(requester, &job->owner))
          throw InputError("request", "its writer", "is unknown to discovery (the client left)");
        job->options = fromRequest(req);
        if (job->options.map_source == MapSource::kScene)
          (void)sceneInRequest(options_.data_dir, job->options.prepare.site.scene);
        const double cost = requestCost(job->options);
        if (cost > options_.max_cost)
          throw InputError("request.cost", toText(cost),
                           "candidates x pixels x budget (m) is above this planner's limit " +
                               toText(options_.max_cost) + " (--max-cost)");
        std::lock_guard<std::mutex> lock(mutex_);
        size_t own = running_ && running_->owner == job->owner ? 1 : 0;
        for (const auto& j : queue_) own += j->owner == job->owner;
        if (own >= options_.max_per_client)
          throw Busy("busy: this client has " + toText(own) + " requests waiting or planned (--max-per-client " +
                     toText(options_.max_per_client) + ")");
        if (queue_.size() >= options_.max_queued)
          throw Busy("busy: " + toText(queue_.size()) + " requests are waiting (--max-queued " +
                     toText(options_.max_queued) + ")");
        for (const EarlyCancel& c : early_cancels_)
          if (c.guid == job->guid && c.seq == job->seq && c.from == job->owner) job->cancel = true;
        queue_.push_back(job);
        cv_.notify_all();
      } catch (const std::exception& e) {
        status_.error(e.what());
        log("planner", "request " + toText(req.seq_) + " refused: " + e.what());
        reply(req.guid_, req.seq_, requester, false, e.what(), nullptr, nullptr, 0, ReplyInfo{});
      }
    });
    cancels_.take([&](const plan3d_msgs_msg_dds__Cancel_& c, const dds_sample_info_t& info) {
      // A cancel applies only to requests its own participant sent (discovery says whose
      // writer it is; the guid in it anyone can read off the progress topic).
      dds::ParticipantKey from;
      if (!dds::publicationParticipant(cancels_.get(), info.publication_handle, &from)) {
        if (++ignored_cancels_ % 100 == 1)
          log("planner", "ignored cancel: client = " + toText(c.client_) + ", seq = " + toText(c.seq_) +
                             ": its writer is not known here (it left before the cancel was read)");
        return;
      }
      std::vector<std::shared_ptr<Job>> unqueued;  // answered below, outside the lock
      std::unique_lock<std::mutex> lock(mutex_);
      bool foreign = false;
      auto match = [&](const std::shared_ptr<Job>& j) {
        if (j->guid != c.client_ || (c.seq_ >= 0 && j->seq != c.seq_)) return false;
        if (j->owner != from) {
          foreign = true;
          return false;
        }
        return true;
      };
      bool matched = false;
      if (running_ && match(running_)) matched = running_->cancel = true;
      // A waiting request leaves the queue now: its client hears at once, not after the job
      // ahead of it.
      for (auto it = queue_.begin(); it != queue_.end();) {
        if (match(*it)) {
          matched = true;
          unqueued.push_back(*it);
          it = queue_.erase(it);
        } else {
          ++it;
        }
      }
      if (foreign && ++rejected_cancels_ % 100 == 1)
        log("planner", "rejected cancel: client = " + toText(c.client_) + ", seq = " + toText(c.seq_) +
                           ": from another participant than the request's");
      const auto now = std::chrono::steady_clock::now();
      constexpr auto kKeep = std::chrono::seconds(30);
      constexpr size_t kMaxEarly = 256;
      while (!early_cancels_.empty() &&
             (now - early_cancels_.front().received > kKeep || early_cancels_.size() >= kMaxEarly))
        early_cancels_.pop_front();
      if (!matched && !foreign && c.seq_ >= 0) early_cancels_.push_back({c.client_, c.seq_, from, now});
      lock.unlock();
      for (const auto& j : unqueued) {
        const std::string why = "cancelled before planning started (it waited in the queue)";
        log("planner", "request " + toText(j->seq) + ": " + why);
        reply(j->guid, j->seq, j->requester, false, why, nullptr, nullptr,
              std::chrono::duration<double>(now - j->received).count(), ReplyInfo{});
      }
    });
    server_.waitForRequest(100ms);
  }
}


double requestCost(const PlanRequestOptions& r) {
  const CameraSettings& camera = r.prepare.scoring_camera ? *r.prepare.scoring_camera : r.prepare.scan.camera;
  const double budget_m = r.plan.budget.kind == Budget::Kind::kDistance
                              ? r.plan.budget.value
                              : r.plan.budget.value * r.plan.assembly.trajectory.cruise_speed_m_s;
  return static_cast<double>(r.prepare.graph.candidates.max_count) * static_cast<double>(camera.width_px) *
         static_cast<double>(camera.height_px) * budget_m;
}

void PlannerOptions::check() const {
  requireInRange(graph_timeout_s, 0.0, 86400.0, "graph_timeout_s");
  requireInRange(live_quiet_s, 0.0, 60.0, "live_quiet_s");
  requireInRange(live_wait_s, 0.0, 3600.0, "live_wait_s");
  requireInRange(max_queued, size_t(0), size_t(100000), "max_queued");
  requireInRange(max_per_client, size_t(1), size_t(100000), "max_per_client");
  requireInRange(max_cost, 1.0, 1e18, "max_cost");
  if (!graph_dir.empty() && !std::filesystem::is_directory(graph_dir))
    throw InputError("graph_dir", graph_dir, "is not a folder");
}

std::string PlannerService::graphFromService(const std::string& key, OccupancyMapSync::Snapshot& snapshot,
                                             const Job& job, std::string* why) {
  // The latest graph on the topic: built on this map update with these settings already?
  std::string file;
  graphs_.take([&](const plan3d_msgs_msg_dds__CandidateGraph_& g, const dds_sample_info_t&) {
    latest_graph_ = {g.map_sequence_, dds::str(g.params_), dds::str(g.file_)};
  });
  if (latest_graph_ && latest_graph_->sequence == snapshot.sequence && latest_graph_->params == key &&
      !latest_graph_->file.empty()) {
    *why = "the latest on " + std::string(dds::topics::kGraph);
    return latest_graph_->file;
  }
  if (latest_graph_ && latest_graph_->sequence == snapshot.sequence) {
    // Same map, other settings: say which, so an operator can align them.
    log("planner", "request " + toText(job.seq) + ": the graph service's latest graph has other settings: " +
                       GraphSettings::differences(key, latest_graph_->params));
  }
  // Else ask for it: the graph service builds it on its map (at least at our update).
  if (!graph_client_.waitForService(0ms)) {
    *why = "no graph service";
    return "";
  }
  dds::Owned<plan3d_msgs_srv_dds__Graph_Request_> req;
  req->params_ = dds::dupString(key);
  req->map_sequence_ = snapshot.sequence;
  const int64_t seq = graph_client_.send(*req);
  const auto until = std::chrono::steady_clock::now() + toMs(options_.graph_timeout_s);
  bool got = false, ok = false;
  uint32_t sequence = 0;
  std::string error;
  const StopToken stop = job.stop();
  while (!got && std::chrono::steady_clock::now() < until) {
    stop.check("the wait for the graph service");
    got = graph_client_.waitForReply(seq, 200ms, [&](const plan3d_msgs_srv_dds__Graph_Response_& r) {
      ok = r.ok_;
      error = dds::str(r.error_);
      file = dds::str(r.file_);
      sequence = r.map_sequence_;
    });
  }
  if (!got) {
    *why = "the graph service did not answer within " + toText(options_.graph_timeout_s) + " s";
    return "";
  }
  if (!ok || file.empty()) {
    *why = ok ? "the graph service saves no graphs (its --graph-dir)" : "the graph service refused: " + error;
    return "";
  }
  if (sequence != snapshot.sequence) {
    // Built on a later update (ours was behind): plan on that one.
    live_->waitForSequence(sequence, 5s);
    OccupancyMapSync::Snapshot later = live_->snapshot();
    if (later.sequence != sequence) {
      *why = "built on map update " + toText(sequence) + ", the planner's map is at " + toText(later.sequence);
      return "";
    }
    snapshot = std::move(later);
  }
  *why = "built on request";
  return file;
}

std::unique_ptr<Preparation> PlannerService::prepare(const Job& job, ReplyInfo* info) {
  const PlanRequestOptions& request = job.options;
  info->map_source = enumName(request.map_source);
  info->graph_source = "built";
  if (request.map_source == MapSource::kScene) {
    PrepareOptions o = request.prepare;
    o.site.scene = sceneInRequest(options_.data_dir, o.site.scene);
    auto prep = std::make_unique<Preparation>(o);
    prep->setStop(job.stop());
    if (coordinator_) prep->make_scorer = [this](Preparation& p) { return coordinator_->scorerFor(p); };
    return prep;
  }
  // A real site: no scene mesh, the request's or the planner's site, normals from the map.
  const Json& given = request.prepare.site.inline_site;
  if (!given.is_null()) {
    // NOTE: the live map and saved maps are in the planner's frame, so a request's site with
    // another origin is refused rather than converted: it is most likely another site's file, and
    // planning it over this map would put its zones where the operator did not draw them. Without
    // an origin, its lon/lat polygons are placed in the planner's frame.
    if (site_origin_ && given.is_object() && given.contains("origin")) {
      const GeoOrigin asked = geoOriginFromJson(given["origin"], "request.site.origin");
      if (!sameOrigin(asked, *site_origin_))
        throw InputError("request.site.origin", originText(asked),
                         "differs from the planner's site origin (" + originText(*site_origin_) +
                             ", its --site): live and saved maps are in the planner's frame; give the site "
                             "without an origin (its lon/lat polygons are then placed in that frame) or with that one");
    }
    (void)geoSiteFromJson(given, "request.site", site_origin_);  // errors named as the request's fields
  }
  PrepareOptions o = request.prepare;
  o.site = requestSite(options_.site, request.prepare.site);
  GraphSettings settings;
  settings.site = o.site;
  settings.graph = o.graph;
  settings.camera = o.scan.camera;
  settings.forLiveMap();
  const Job* live_job = request.map_source == MapSource::kLive ? &job : nullptr;
  const std::string name = live_job ? "live map" : "map " + request.map_file;
  if (live_job && !live_)
    throw InputError("request.map_source", "live", "this planner does not follow the live map (--no-live)");
  if (!live_job) o.map_file = mapInDataDir(options_.data_dir, request.map_file);  // before the site: the map first
  const plan3d::Job site_job = loadSiteJob(o.site, name);
  // Captured views are scored where they were taken: inside the planning volume.
  const Box3 volume = planningBounds(site_job);
  for (size_t i = 0; i < request.plan.flown.size(); ++i)
    if (!volume.contains(request.plan.flown[i].position_m))
      throw InputError("request.flown[" + toText(i) + "].position",
                       toText(request.plan.flown[i].position_m.x()) + "," + toText(request.plan.flown[i].position_m.y()) +
                           "," + toText(request.plan.flown[i].position_m.z()),
                       "is outside the site's planning volume");
  std::unique_ptr<OccupancyMap> map;
  std::string graph_file, why;
  if (live_job) {
    // A mapping service is there but its map is still on its way (a planner just started): wait for it.
    const StopToken stop = job.stop();
    if (!live_->hasMap() && live_->waitForService(0ms)) {
      const Stopwatch waiting;
      while (!live_->waitForMap(200ms) && waiting.seconds() < options_.live_wait_s) stop.check("the wait for the live map");
    }
    // What the drone has just sent goes in first.
    Stopwatch waited;
    if (!live_->waitForQuiet(toMs(options_.live_quiet_s), toMs(options_.live_wait_s), stop)) {
      double sent_s = 0, in_s = 0;
      const bool caught_up = live_->caughtUp(&sent_s, &in_s);
      log("planner", "request " + toText(job.seq) + ": after " + toText(options_.live_wait_s) + " s (--live-wait) " +
                         (caught_up ? std::string("the live map still changes")
                                    : "the live map holds the drone's images up to stamp " + toText(in_s) +
                                          " s, not its newest (" + toText(sent_s) + " s)") +
                         ": planning on it as it is");
    } else if (waited.seconds() > 2 * options_.live_quiet_s) {
      log("planner", "request " + toText(job.seq) + ": waited " + toText(waited.seconds()) +
                         " s for the live map to hold the drone's images");
    }
    OccupancyMapSync::Snapshot s = live_->snapshot();
    if (!s.map || s.map->tree().size() == 0)
      throw InputError("request.map_source", "live",
                       "no map from the mapping service yet: no depth image or point cloud has arrived");
    // Candidates grow from where the drone has flown (known free), and from the views it captured.
    settings.seeds = live_->poses();
    for (const ViewPose& v : request.plan.flown)
      if (settings.seeds.size() < OccupancyMapSync::kMaxPoses) settings.seeds.push_back(v);
    // Built from what the key says, as the graph service builds it.
    const std::string key = settings.key();
    settings = GraphSettings::fromKey(key, "graph settings");
    if (!options_.graph_dir.empty()) graph_file = graphFromService(key, s, job, &why);
    info->map_sequence = s.sequence;
    info->map_scans = s.scans;
    map = std::move(s.map);
  } else {
    settings.seeds = request.plan.flown;
  }
  o.graph = settings.graph;
  auto prep = std::make_unique<Preparation>(o);
  prep->setStop(job.stop());
  if (coordinator_) prep->make_scorer = [this](Preparation& p) { return coordinator_->scorerFor(p); };
  prep->useJob(site_job);
  prep->useScan(InitialScan{name, settings.seeds, {}, {}});
  if (map) prep->useMap(std::move(map));
  info->graph_source = "built";
  if (!graph_file.empty()) {
    try {
      prep->useGraph(loadGraph(fileInFolder(options_.graph_dir, graph_file, "graph.file", "graph folder")),
                     "the graph service's " + graph_file);
      info->graph_source = "graph service (map update " + toText(info->map_sequence) + ", " + why + ")";
    } catch (const std::exception& e) {
      why = e.what();
      graph_file.clear();
    }
  }
  if (graph_file.empty() && !options_.graph_dir.empty() && live_job) {
    info->graph_source = "built (not the graph service's: " + why + ")";
    log("planner", "request " + toText(job.seq) + ": building the graph: " + why);
  }
  return prep;
}

void PlannerService::reap(std::unique_ptr<Preparation> done) {
  if (reaper_.joinable()) reaper_.join();
  reaper_ = std::thread([d = std::move(done)]() mutable { d.reset(); });
}

void PlannerService::planningThread() {
  while (true) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_ && queue_.empty()) return;
      job = queue_.front();
      queue_.pop_front();
      // A client that left (its request writer is gone from discovery: deleted, or its lease
      // expired) would get no reply: its request is not planned, for the others' sake.
      dds::ParticipantKey still;
      if (!server_.requesterParticipant(job->requester, &still)) {
        ++abandoned_requests_;
        log("planner", "request " + toText(job->seq) + " dropped: its client left before it was planned");
        continue;
      }
      running_ = job;
    }
    Stopwatch watch;
    // The service time a client sees: from the request's arrival (waiting in the queue included).
    auto service_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - job->received).count(); };
    // Cancelled while it waited (by its client, or the planner stopping): answered at once.
    if (job->cancel) {
      const std::string why = std::string("cancelled before planning started") +
                              (stopping_ ? ": the planner is stopping" : "");
      log("planner", "request " + toText(job->seq) + ": " + why);
      reply(job->guid, job->seq, job->requester, false, why, nullptr, nullptr, service_s(), ReplyInfo{});
      std::lock_guard<std::mutex> lock(mutex_);
      running_.reset();
      continue;
    }
    status_.setLoad(1.0);
    try {
      ReplyInfo info;
      progress(*job, "map and graph", 0.0, 0, 0);
      std::unique_ptr<Preparation> prepared = prepare(*job, &info);
      prepared->graph();
      progress(*job, "plan", 0.5, 0, 0);
      PlannerControl control;
      static_cast<StopToken&>(control) = job->stop();
      size_t reports = 0;
      control.progress = [&](const PlannerProgress& pr) {
        if (++reports % 16 == 0) progress(*job, "plan", 0.75, pr.views, pr.objective);
      };
      const PlanJobResult r = planJob(*prepared, job->options.plan, control);
      info.options_json = optionsToJson(job->options).dump();
      info.roi_counts = prepared->map().counts(prepared->job().roi);
      progress(*job, "done", 1.0, r.plan.captures(), r.plan.objective);
      // No plan at all (no start view, a budget too small to leave it) is an error reply too.
      const bool no_plan = r.plan.status == PlanStatus::kInvalidStart || r.plan.status == PlanStatus::kBudgetTooSmall;
      if (!r.check_errors.empty() || no_plan) {
        // A plan that fails its safety recheck never leaves: the reply says why, and nothing goes
        // on the plan, path or marker topics (an autopilot bridge flies what is there).
        std::string why = "the plan failed its safety recheck:";
        if (no_plan)
          why = r.plan.status == PlanStatus::kInvalidStart
                    ? "no plan: status invalid_start (" + toText(prepared->graph().nodeCount()) +
                          " candidate views; no start view with a path out of it in known free space)"
                    : "no plan: status budget_too_small (the budget cannot reach a first view and back)";
        for (const std::string& e : r.check_errors) why += " " + e + ";";
        status_.error(why);
        log("planner", "request " + toText(job->seq) + ": " + why);
        reply(job->guid, job->seq, job->requester, false, why, nullptr, nullptr, service_s(), info);
        reap(std::move(prepared));
        std::lock_guard<std::mutex> lock(mutex_);
        running_.reset();
        status_.setLoad(0.0);
        continue;
      }
      // Every message is made before any is written (a plan goes out on all topics or none), and
      // written before the reply, so a client holding the reply finds this plan latched there.
      dds::Owned<plan3d_msgs_msg_dds__Plan_> plan_msg;
      dds::toMsg(r.plan, r.check_errors, &*plan_msg, info.options_json);
      dds::Owned<nav_msgs_msg_dds__Path_> path;
      dds::toPath(r.plan, &*path);
      dds::Owned<visualization_msgs_msg_dds__MarkerArray_> markers;
      dds::toMarkers(r.plan, &*markers);
      dds::Owned<geographic_msgs_msg_dds__GeoPath_> geo_path;
      if (r.plan.origin) {
        dds::toGeoPath(r.plan, plan_msg->header_.stamp_, &*geo_path);  // the Plan's stamp: one plan
      } else {
        info.geo_path_note = "no WGS84 origin: the site has none (give the request's site or the planner's --site an "
                             "\"origin\"), so the plan is not on " + std::string(dds::topics::kGeoPath);
        if (!told_no_origin_) log("planner", "plans without a site origin do not go out on " +
                                                 std::string(dds::topics::kGeoPath) + " (said once)");
        told_no_origin_ = true;
      }
      plans_.write(*plan_msg);
      paths_.write(*path);
      markers_.write(*markers);
      if (r.plan.origin) {
        geo_paths_.write(*geo_path);
        info.geo_path_published = true;
      }
      reply(job->guid, job->seq, job->requester, true, "", &r.plan, &r.check_errors, service_s(), info);
      log("planner", "request " + toText(job->seq) + ": " + toText(r.plan.captures()) + " views, " +
                         toText(std::round(r.plan.length_m)) + " m, " + toString(r.plan.status) + " in " +
                         toText(watch.seconds()) + " s");
      // Freeing a job's map, Embree scenes and graph takes ~0.1 s: not in the next request's way.
      reap(std::move(prepared));
    } catch (const std::exception& e) {
      std::string why = e.what();
      if (dynamic_cast<const Stopped*>(&e) && stopping_) why += ": the planner is stopping";
      status_.error(why);
      log("planner", "request " + toText(job->seq) + " failed: " + why);
      try {
        reply(job->guid, job->seq, job->requester, false, why, nullptr, nullptr, service_s(), ReplyInfo{});
      } catch (const std::exception& e2) {
        log("planner", std::string("could not reply: ") + e2.what());
      }
    }
    status_.setLoad(0.0);
    std::lock_guard<std::mutex> lock(mutex_);
    running_.reset();
  }
}

}  // namespace plan3d::services
