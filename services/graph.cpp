#include "services/graph.hpp"

#include <chrono>
#include <filesystem>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/graph_file.hpp"
#include "io/options_json.hpp"
#include "services/dds/convert.hpp"
#include "services/requests.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

namespace {
// Runs `check`, its errors' fields named under `field` (the part of the settings they are in).
template <typename F>
void checkUnder(const std::string& field, F&& check) {
  try {
    check();
  } catch (const InputError& e) {
    const std::string what = e.what(), head = e.field() + " = " + e.value() + ": ";
    throw InputError(field + "." + e.field(), e.value(), what.rfind(head, 0) == 0 ? what.substr(head.size()) : what);
  }
}
}  // namespace

void GraphSettings::check() const {
  checkUnder("graph", [&] { graph.check(); });
  camera.intrinsics().check("camera");
  if (seeds.size() > OccupancyMapSync::kMaxPoses)
    throw InputError("seeds", toText(seeds.size()) + " views", "at most " + toText(OccupancyMapSync::kMaxPoses));
  for (size_t i = 0; i < seeds.size(); ++i) seeds[i].check("seeds[" + toText(i) + "]");
}

std::string GraphSettings::key() const { return optionsToJson(*this).dump(); }

void GraphSettings::checkFilesAgainst(const GraphSettings& own, const std::string& field) const {
  auto same = [&](const std::string& asked, const std::string& ours, const std::string& name, bool names_no_file) {
    if (asked == ours || names_no_file) return;
    throw InputError(field + "." + name, asked.substr(0, 200),
                     "names a file on the graph service's machine other than its own (" +
                         (ours.empty() ? std::string("none") : ours.substr(0, 200)) +
                         "): start the graph service with it, or send the service's own setting");
  };
  const bool builtin = site.scene.rfind("builtin:", 0) == 0;
  same(site.scene, own.site.scene, "site.scene", builtin);
  same(site.site_file, own.site.site_file, "site.site_file", site.site_file.empty());
  const bool epsg = site.scene_crs.size() > 5 && site.scene_crs.rfind("EPSG:", 0) == 0 &&
                    site.scene_crs.find_first_not_of("0123456789", 5) == std::string::npos;
  same(site.scene_crs, own.site.scene_crs, "site.scene_crs", site.scene_crs.empty() || epsg);
  same(graph.normals, own.graph.normals, "graph.normals", isNormalsKeyword(graph.normals));
}

GraphSettings GraphSettings::fromKey(const std::string& json, const std::string& field) {
  const Json j = Json::parse(json, nullptr, false);
  if (j.is_discarded()) throw InputError(field, json.substr(0, 80), "is not JSON");
  GraphSettings s;
  optionsFromJson(j, s, field);
  checkUnder(field, [&] { s.check(); });
  return s;
}

namespace {
void jsonDiff(const Json& a, const Json& b, const std::string& path, std::vector<std::string>& out, size_t max) {
  if (out.size() >= max || a == b) return;
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      jsonDiff(it.value(), b.contains(it.key()) ? b[it.key()] : Json(), path + "." + it.key(), out, max);
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) jsonDiff(Json(), it.value(), path + "." + it.key(), out, max);
  } else if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (size_t i = 0; i < a.size(); ++i) jsonDiff(a[i], b[i], path + "[" + toText(i) + "]", out, max);
  } else {
    out.push_back(path + " (" + a.dump().substr(0, 40) + " vs " + b.dump().substr(0, 40) + ")");
  }
}
}  // namespace

std::string GraphSettings::differences(const std::string& a, const std::string& b, size_t max) {
  std::vector<std::string> out;
  jsonDiff(Json::parse(a, nullptr, false), Json::parse(b, nullptr, false), "", out, max);
  std::string s;
  for (const std::string& d : out) s += (s.empty() ? "" : ", ") + d.substr(1);
  return s;
}

std::unique_ptr<Preparation> GraphSettings::prepare(std::unique_ptr<OccupancyMap> map, const std::string& name) const {
  PrepareOptions po;
  po.site = site;
  po.graph = graph;
  po.scan.camera = camera;
  auto prep = std::make_unique<Preparation>(po);
  prep->useJob(loadSiteJob(site, name));  // a bad site fails here: no scene is loaded
  prep->useScan(InitialScan{name, seeds, {}, {}});
  prep->useMap(std::move(map));
  return prep;
}

void GraphServiceOptions::check() const {
  graph.check();
  requireInRange(rebuild_fraction, 0.0, 1.0, "rebuild_fraction");
  requireInRange(rebuild_quiet_s, 0.0, 3600.0, "rebuild_quiet_s");
  if (keep_graphs < 1 || keep_graphs > 1000) throw InputError("keep_graphs", toText(keep_graphs), "must be within [1, 1000]");
  if (!graph_dir.empty() && !std::filesystem::is_directory(graph_dir))
    throw InputError("graph_dir", graph_dir, "is not a folder");
}

GraphService::GraphService(const dds::Participant& p, StatusPublisher& status, const GraphServiceOptions& o)
    : status_(status),
      options_(o),
      job_(loadSiteJob(o.site, "live map")),  // a bad or missing site fails here, at start: no scene is loaded
      sync_(p),
      server_(p, dds::topics::kGraphService),
      graph_topic_(p, dds::topics::kGraph),
      markers_topic_(p, dds::topics::kCandidateMarkers),
      graphs_(p, graph_topic_, dds::Qos(dds::Profile::kLatched)),
      markers_(p, markers_topic_, dds::Qos(dds::Profile::kLatched)) {
  options_.check();
  own_.site = options_.site;
  own_.graph = options_.graph;
  own_.camera = options_.camera;
  own_.forLiveMap();
}

bool GraphService::changedEnough(const OccupancyMap& map) {
  // Compare the ROI's voxel states with those of the last build on change.
  const VoxelGrid roi_grid = VoxelGrid::fromMap(map, job_.roi.bounds());
  std::vector<VoxelState> states(roi_grid.voxelCount());
  const Eigen::Vector3i n = roi_grid.dims();
  for (int z = 0; z < n.z(); ++z)
    for (int y = 0; y < n.y(); ++y)
      for (int x = 0; x < n.x(); ++x) states[roi_grid.index(x, y, z)] = roi_grid.at(x, y, z);
  if (!last_states_.empty() && last_states_.size() == states.size()) {
    size_t changed = 0;
    for (size_t i = 0; i < states.size(); ++i) changed += states[i] != last_states_[i];
    if (changed < options_.rebuild_fraction * static_cast<double>(states.size())) return false;
  }
  last_states_ = std::move(states);
  return true;
}

GraphService::Built GraphService::build(OccupancyMapSync::Snapshot snapshot, const std::string& key) {
  Stopwatch w;
  const GraphSettings settings = GraphSettings::fromKey(key, "graph settings");
  Built b;
  b.sequence = snapshot.sequence;
  b.scans = snapshot.scans;
  b.key = key;
  std::unique_ptr<Preparation> prep = settings.prepare(std::move(snapshot.map), "live map");
  const ViewpointGraph& g = prep->graph();
  b.views = g.nodeCount();
  b.edges = g.edges.size();
  if (!options_.graph_dir.empty()) {
    // Saved before it is announced: a planner told of it finds it whole (saveGraph is atomic).
    const std::string name = "graph-" + toText(b.sequence) + "-" + toText(builds_ + 1) + ".bin";
    saveGraph(g, (std::filesystem::path(options_.graph_dir) / name).string());
    b.file = name;
    saved_.push_back(name);
    while (saved_.size() > options_.keep_graphs) {
      std::error_code ec;
      std::filesystem::remove(std::filesystem::path(options_.graph_dir) / saved_.front(), ec);
      saved_.pop_front();
    }
  }
  b.build_s = w.seconds();
  const GraphBuildStats& stats = prep->stats();
  dds::Owned<plan3d_msgs_msg_dds__CandidateGraph_> msg;
  dds::toMsg(g, stats.scoring.seconds, stats.motions_s, &*msg);
  msg->map_sequence_ = b.sequence;
  msg->map_scans_ = b.scans;
  msg->params_ = dds::dupString(b.key);
  msg->file_ = dds::dupString(b.file);
  graphs_.write(*msg);
  dds::Owned<visualization_msgs_msg_dds__MarkerArray_> markers;
  dds::toMarkers(g, &*markers);
  markers_.write(*markers);
  last_ = b;
  // A graph on this update exists now (on request or on change): no rebuild on change for it.
  checked_sequence_ = b.sequence;
  ++builds_;
  status_.handled();
  log("graph", "graph of " + toText(b.views) + " candidates, " + toText(b.edges) + " edges on map update " +
                   toText(b.sequence) + " in " + toText(b.build_s) + " s");
  return b;
}

void GraphService::refuse(const Asked& a, const std::string& error) {
  status_.error(error);
  log("graph", "request " + toText(a.seq) + " refused: " + error);
  dds::Owned<Response> r;
  r->guid_ = a.guid;
  r->seq_ = a.seq;
  r->ok_ = false;
  r->error_ = dds::dupString(error);
  r->file_ = dds::dupString("");
  server_.reply(*r, a.requester);
}

void GraphService::take(const Request& req, dds_instance_handle_t requester) {
  Asked a;
  a.guid = req.guid_;
  a.seq = req.seq_;
  a.map_sequence = req.map_sequence_;
  a.requester = requester;
  try {
    a.key = dds::str(req.params_);
    if (a.key.size() > 1 << 20) throw InputError("request.params", toText(a.key.size()) + " bytes", "at most 1 MiB");
    const GraphSettings settings = GraphSettings::fromKey(a.key, "request.params");
    // The service is shared and the request anyone's: no file of ours but our own, bounded work.
    settings.checkFilesAgainst(own_, "request.params");
    checkGraphWork(settings.graph, settings.camera, "request.params.graph", "request.params.camera");
    checkSiteSize(settings.site.inline_site, "request.params.site.inline_site");
    loadSiteJob(settings.site, "live map");  // the request's site, checked before any wait
  } catch (const std::exception& e) {
    refuse(a, e.what());
    return;
  }
  if (sync_.waitForSequence(a.map_sequence, std::chrono::milliseconds(0))) {
    answer(a);
    return;
  }
  // The requester's map may be ahead of ours by the updates in flight: it waits for them, but
  // not in the loop (any client could stall the service with a sequence that never comes).
  if (waiting_.size() >= kMaxWaiting) {
    refuse(a, InputError("request.map_sequence", toText(a.map_sequence),
                         "our map has not reached it, and " + toText(waiting_.size()) +
                             " requests already wait for their map updates")
                  .what());
    return;
  }
  a.deadline = std::chrono::steady_clock::now() + 10s;
  waiting_.push_back(std::move(a));
}

void GraphService::serveWaiting() {
  const auto now = std::chrono::steady_clock::now();
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    if (sync_.waitForSequence(it->map_sequence, std::chrono::milliseconds(0))) {
      const Asked a = std::move(*it);
      it = waiting_.erase(it);
      answer(a);
    } else if (now >= it->deadline) {
      refuse(*it, InputError("request.map_sequence", toText(it->map_sequence),
                             "the graph service's map has not reached this update within 10 s")
                      .what());
      it = waiting_.erase(it);
    } else {
      ++it;
    }
  }
}

void GraphService::answer(const Asked& a) {
  try {
    OccupancyMapSync::Snapshot snap = sync_.snapshot();
    Built b;
    dds::Owned<Response> r;
    if (last_ && last_->sequence == snap.sequence && last_->key == a.key) {
      b = *last_;
      r->reused_ = true;
    } else {
      if (last_ && last_->sequence == snap.sequence)
        log("graph", "request " + toText(a.seq) + ": other settings than the latest graph's: " +
                         GraphSettings::differences(a.key, last_->key));
      status_.setLoad(1.0);
      b = build(std::move(snap), a.key);
      status_.setLoad(0.0);
    }
    r->guid_ = a.guid;
    r->seq_ = a.seq;
    r->ok_ = true;
    r->map_sequence_ = b.sequence;
    r->map_scans_ = b.scans;
    r->file_ = dds::dupString(b.file);
    r->views_ = static_cast<uint32_t>(b.views);
    r->edges_ = static_cast<uint32_t>(b.edges);
    r->build_s_ = b.build_s;
    r->error_ = dds::dupString("");
    server_.reply(*r, a.requester);
  } catch (const std::exception& e) {
    status_.setLoad(0.0);
    refuse(a, e.what());
  }
}

void GraphService::run(const std::atomic<bool>& stop) {
  log("graph", "waiting for maps on " + std::string(dds::topics::kOctomap) + " and requests on " +
                   dds::topics::kGraphService);
  GraphSettings own = own_;
  while (!stop) {
    server_.takeRequests([&](const Request& req, dds_instance_handle_t requester) { take(req, requester); });
    serveWaiting();
    // A new map update, and none since for rebuild_quiet_s: rebuild with our own settings if the
    // ROI changed enough.
    bool due = false;
    const auto now = std::chrono::steady_clock::now();
    const bool caught_up = sync_.caughtUp();  // (before withMap: it takes the same lock)
    sync_.withMap([&](const OccupancyMap& map, uint32_t sequence, uint32_t) {
      if (!seen_sequence_ || sequence != *seen_sequence_) {
        seen_sequence_ = sequence;
        seen_at_ = now;
      }
      if (sequence == checked_sequence_ || map.tree().size() == 0) return;
      if (now - seen_at_ < std::chrono::duration<double>(options_.rebuild_quiet_s)) return;
      // Not while the mapping service is behind the drone (a flight under way): the next
      // update is coming, and a build now would slow it.
      if (!caught_up) return;
      checked_sequence_ = sequence;
      due = changedEnough(map);
    });
    if (due) {
      double sent_s = 0, in_s = 0;
      sync_.caughtUp(&sent_s, &in_s);
      log("graph", "rebuilding: the map changed and has been quiet for " + toText(options_.rebuild_quiet_s) +
                       " s, holding the drone's images up to stamp " + toText(in_s) + " s (the newest sent: " +
                       toText(sent_s) + " s)");
      status_.setLoad(1.0);
      try {
        own.seeds = sync_.poses();
        build(sync_.snapshot(), own.key());
      } catch (const std::exception& e) {
        status_.error(e.what());
        log("graph", std::string("graph failed: ") + e.what());
      }
      status_.setLoad(0.0);
    }
    server_.waitForRequest(200ms);
  }
}

}  // namespace plan3d::services
