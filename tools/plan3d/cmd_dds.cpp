// plan3d serve | up | call | topics: the DDS services and their command-line client.
#include <array>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "cli_common.hpp"
#include "geo/geo_site.hpp"
#include "core/timer.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/ros_graph.hpp"
#include "services/dds/service.hpp"
#include "mapping/voxel_changes.hpp"
#include "io/plan_json.hpp"
#include "services/graph.hpp"
#include "services/mapping.hpp"
#include "services/planner.hpp"
#include "services/requests.hpp"
#include "services/scoring.hpp"

namespace plan3d::cli {
namespace {

using namespace std::chrono_literals;
std::atomic<bool> g_stop{false};
// The first SIGINT/SIGTERM asks for a clean stop; a second one ends the process at once.
extern "C" void onSignal(int sig) {
  if (g_stop.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}
static_assert(std::atomic<bool>::is_always_lock_free, "g_stop is set in a signal handler");

void installStop() {
  g_stop = false;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

// Each service's settings; `serve NAME` and `up` bind only those of the services they run.
struct ServeArgs {
  services::MappingOptions mapping;
  services::GraphServiceOptions graph;
  services::PlannerOptions planner;
  size_t exit_after_tasks = 0;
};

// The ROS 2 node a service appears as (docs/DDS.md "Seen by ROS 2"): /plan3d/<service> for the
// single ones, and a name made unique by the instance for scoring workers, of which several run.
std::string rosNodeName(const std::string& service, const std::string& instance) {
  return service == "scoring" ? dds::toRosNodeName(instance) : service;
}

void serveOne(const std::string& name, const ServeArgs& a, const dds::Participant& p, dds::RosGraph& graph) {
  const std::string instance = services::instanceName(name);
  // Every reader and writer the service makes on this thread (its status writer too) is this node's.
  const dds::RosNode node(graph, rosNodeName(name, instance));
  services::StatusPublisher status(p, name, instance);
  if (name == "planner") {
    services::PlannerService s(p, status, a.planner);
    s.run(g_stop);
  } else if (name == "scoring") {
    services::ScoringWorker s(p, status, a.exit_after_tasks);
    s.run(g_stop);
  } else if (name == "mapping") {
    services::MappingService s(p, status, a.mapping);
    s.run(g_stop);
  } else {
    services::GraphService s(p, status, a.graph);
    s.run(g_stop);
  }
}

void addServeCommand(CLI::App& app) {
  CLI::App* serve = app.add_subcommand("serve", "Run one DDS service: mapping | graph | scoring | planner");
  serve->require_subcommand(1);
  auto a = std::make_shared<ServeArgs>();
  auto run = [a](const std::string& name) {
    return [a, name] {
      installStop();
      const dds::Participant p;
      dds::RosGraph graph(p);
      serveOne(name, *a, p, graph);
    };
  };
  CLI::App* mapping = serve->add_subcommand("mapping", "Integrate depth images and point clouds into the live map");
  bindFields(*mapping, a->mapping);
  mapping->callback(run("mapping"));
  CLI::App* graph = serve->add_subcommand("graph", "Build the candidate graph from the live map");
  bindFields(*graph, a->graph);
  graph->callback(run("graph"));
  CLI::App* scoring = serve->add_subcommand("scoring", "Score views for the planner (a scoring worker)");
  scoring->add_option("--exit-after-tasks", a->exit_after_tasks, "for tests: exit abruptly after N tasks");
  scoring->callback(run("scoring"));
  CLI::App* planner = serve->add_subcommand("planner", "Answer plan requests (plan3d/plan)");
  bindFields(*planner, a->planner);
  planner->callback(run("planner"));
}

void addUpCommand(CLI::App& app) {
  auto a = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "up", "Run mapping, graph and planner in one process (the ground station): --site site.json, then "
            "`plan3d call plan --map live` plans on what the drone has sent");
  bindFields(*cmd, a->mapping);
  bindFields(*cmd, a->graph);
  bindFields(*cmd, a->planner, {"data_dir", "graph_timeout_s", "live_quiet_s", "live_wait_s"});
  cmd->callback([a] {
    installStop();
    const dds::Participant p;
    dds::RosGraph graph(p);  // one participant: all three nodes in its ros_discovery_info
    a->planner.local_scoring = true;  // one machine: the planner scores itself
    a->planner.site = a->graph.site;  // one site for the graph service and the planner
    // One graph folder: the planner plans on the graph service's graphs (a private one if none given).
    std::optional<TempFolder> graphs;
    if (a->graph.graph_dir.empty()) {
      graphs.emplace("plan3d-graphs");
      a->graph.graph_dir = graphs->path();
    }
    a->planner.graph_dir = a->graph.graph_dir;
    std::vector<std::thread> threads;
    std::atomic<int> failed{0};
    for (const char* s : {"mapping", "graph", "planner"}) {
      threads.emplace_back([&, s] {
        try {
          serveOne(s, *a, p, graph);
        } catch (const std::exception& e) {
          services::log(s, std::string("stopped: ") + e.what());
          ++failed;
          g_stop = true;
        }
      });
    }
    for (auto& t : threads) t.join();
    if (failed) throw std::runtime_error("a service failed (see above)");
  });
}

struct CallArgs {
  services::PlanRequestOptions request;
  std::optional<Vec3> flown_end;  ///< where the last --flown plan ended: the start, unless --home
  std::string out = "out/plan.json";
  double timeout_s = 600;
  double wait_s = 30;
  bool progress = false;
};

// The settings a request carries: those of `plan3d plan`, less the files on this machine.
void bindRequest(CLI::App& cmd, services::PlanRequestOptions& r, std::optional<Vec3>& flown_end) {
  cmd.add_option_function<std::string>(
      "--map",
      [&r](const std::string& s) {
        r.map_source = s == "live" ? services::MapSource::kLive
                                   : s == "scene" ? services::MapSource::kScene : services::MapSource::kFile;
        r.map_file = r.map_source == services::MapSource::kFile ? s : "";
      },
      "the map to plan on: scene (simulate --scene's initial scan; the default) | live (the mapping "
      "service's map: what the drone has sent) | NAME (a map file in the planner's --data-dir)");
  cmd.add_option_function<std::vector<std::string>>(
      "--flown",
      [&r, &flown_end](const std::vector<std::string>& files) {
        for (const std::string& f : files) {
          const Plan p = loadPlan(f);
          for (const PlanViewpoint& v : p.viewpoints)
            if (v.type != PlanViewpoint::Type::kHome) r.plan.flown.push_back(v.pose);
          if (!p.viewpoints.empty()) flown_end = p.viewpoints.back().pose.position_m;
        }
      },
      "plan.json of a flight made: its views count as captured, and the plan starts where it ended (unless "
      "--home); repeatable");
  cmd.add_option_function<std::string>(
      "--site",
      [&r](const std::string& path) { r.prepare.site.inline_site = selfContainedSiteJson(path); },
      "site file (JSON, GeoJSON, KML, any OGR source; docs/FORMATS.md): sent in the request as its JSON in WGS84 "
      "(zones files inlined); the planner places it in its East-North-Up frame");
  bindFields(cmd, r.prepare.site, {"scene", "mesh", "roi", "no_fly", "flight_bounds", "min_altitude_m"});
  bindFields(cmd, r.prepare.scan, {"pattern", "views", "radius_m", "altitude_m", "extent_m", "camera"});
  bindFields(cmd, r.prepare, {"resolution_m", "max_range_m", "bounded_map", "graph"});
  bindFields(cmd, r.plan);
  addBudgetAliases(cmd, r.plan.budget);
  cmd.get_option("--method")->description(planMethodHelp());
  cmd.get_option("--time-limit")->description("planning deadline (s, 0: none); the service's reply deadline too");
}

void addCallCommand(CLI::App& app) {
  auto a = std::make_shared<CallArgs>();
  CLI::App* call = app.add_subcommand("call", "Call a plan3d DDS service");
  call->require_subcommand(1);
  CLI::App* cmd = call->add_subcommand("plan", "Request a plan from the planning service (plan3d/plan)");
  bindRequest(*cmd, a->request, a->flown_end);
  cmd->add_option("--out", a->out, "plan file to write")->capture_default_str();
  cmd->add_option("--timeout", a->timeout_s,
                  "seconds to wait for the reply, then cancel the request (a planner that leaves the DDS domain "
                  "before it replies, e.g. killed, ends the wait with an error once discovery loses it: within the "
                  "DDS lease, 10 s by default); Ctrl-C cancels it too")
      ->capture_default_str();
  cmd->add_option("--wait-service", a->wait_s, "seconds to wait for the service to appear")->capture_default_str();
  cmd->add_flag("--progress", a->progress, "print the service's progress reports");
  cmd->callback([a] {
    installStop();
    a->request.deadline_s = a->request.plan.time_limit_s;
    if (!a->request.plan.home_m && a->flown_end) a->request.plan.home_m = a->flown_end;
    a->request.prepare.check();
    a->request.plan.check();
    const dds::Participant p;
    dds::RosGraph graph(p);
    const dds::RosNode node(graph, dds::toRosNodeName(services::instanceName("call")));
    dds::ServiceClient<plan3d_msgs_srv_dds__Plan_Request_, plan3d_msgs_srv_dds__Plan_Response_> client(
        p, dds::topics::kPlanService);
    const dds::Topic<plan3d_msgs_msg_dds__Progress_> progress_topic(p, dds::topics::kProgress);
    const dds::Reader<plan3d_msgs_msg_dds__Progress_> progress(p, progress_topic, dds::Qos(dds::Profile::kDefault));
    // A request this call gives up on (timeout, Ctrl-C) is cancelled, so the planner does not
    // go on computing a plan nobody waits for; it honours cancels from the request's participant.
    const dds::Topic<plan3d_msgs_msg_dds__Cancel_> cancel_topic(p, dds::topics::kCancel);
    const dds::Writer<plan3d_msgs_msg_dds__Cancel_> cancels(p, cancel_topic, dds::Qos());
    // Waits in short slices, so Ctrl-C ends them at once; nothing is sent once it came.
    auto waitUntil = [](const std::function<bool()>& done, std::chrono::steady_clock::time_point until) {
      while (!done() && !g_stop && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(20ms);
      return done();
    };
    const auto service_until =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(a->wait_s * 1000));
    const bool found = waitUntil([&] { return client.serviceMatched(); }, service_until);
    if (g_stop) throw Unanswered(Unanswered::kInterrupted, "interrupted before the request was sent");
    if (!found)
      throw Unanswered(Unanswered::kNoAnswer,
                       "no planning service (plan3d/plan) within " + toText(a->wait_s) + " s");
    // The planner's cancel reader and progress writer are discovered apart from its service
    // endpoints; on a loaded machine that can take seconds, and a sample sent before the match
    // is lost (a cancel that never arrives, reports the client never sees).
    const auto match_until = std::chrono::steady_clock::now() + 10s;
    waitUntil([&] { return cancels.matched() > 0 && (!a->progress || progress.matched() > 0); }, match_until);
    if (g_stop) throw Unanswered(Unanswered::kInterrupted, "interrupted before the request was sent");
    dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> req;
    services::toRequest(a->request, req);
    Stopwatch w;
    const int64_t seq = client.send(*req);
    if (a->progress) say("sent request " + toText(seq) + " to the planner");
    bool ok = false;
    std::string error, options;
    Json map_info, geo_path;
    Plan plan;
    std::vector<std::string> check_errors;
    double compute_s = 0, round_trip_s = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(a->timeout_s * 1000));
    bool got = false, gone = false;
    auto take = [&](const plan3d_msgs_srv_dds__Plan_Response_& r) {
      round_trip_s = w.seconds();
      ok = r.ok_;
      error = dds::str(r.error_);
      compute_s = r.compute_s_;
      if (ok) {
        plan = dds::fromMsg(r.plan_, &check_errors);
        options = dds::str(r.plan_.options_);
        map_info = {{"source", dds::str(r.map_source_)}, {"sequence", r.map_sequence_}, {"scans", r.map_scans_},
                    {"roi_voxels", {{"free", r.map_free_}, {"occupied", r.map_occupied_}, {"unknown", r.map_unknown_}}},
                    {"graph_source", dds::str(r.graph_source_)}};
        geo_path = {{"published", r.geo_path_published_}, {"note", dds::str(r.geo_path_note_)}};
      }
    };
    while (!got && !g_stop && std::chrono::steady_clock::now() < deadline) {
      got = client.waitForReply(seq, 20ms, take);
      // A planner that went away (killed, crashed) never replies: say so at once rather than
      // at the timeout. Once more for a reply that came as it left.
      if (!got && !client.serviceMatched()) {
        got = client.waitForReply(seq, 0ms, take);
        gone = !got;
        break;
      }
      if (a->progress)
        progress.take([&](const plan3d_msgs_msg_dds__Progress_& m, const dds_sample_info_t&) {
          if (m.client_ == client.guid() && m.seq_ == seq)
            say("progress: " + dds::str(m.stage_) + " " + toText(std::round(m.fraction_ * 100)) + "%");
        });
    }
    if (gone)
      throw Unanswered(Unanswered::kNoAnswer,
                       "the planner went away before replying (its request reader and reply writer "
                       "left the DDS domain after " +
                           toText(w.seconds()) +
                           " s): it stopped or was killed; call again once a planner runs");
    if (!got) got = client.waitForReply(seq, 0ms, take);  // a reply that came with the deadline
    std::string late_note;
    if (!got) {
      const std::string why = g_stop ? "interrupted" : "no reply within " + toText(a->timeout_s) + " s";
      const Unanswered::Code unanswered = g_stop ? Unanswered::kInterrupted : Unanswered::kNoAnswer;
      plan3d_msgs_msg_dds__Cancel_ cancel{client.guid(), seq};
      cancels.write(cancel);
      // The planner honours a cancel only from the request's participant, which it looks up
      // when it takes the sample: this one stays until the planner has answered the request.
      constexpr auto kConfirmWait = 10s;
      const auto until = std::chrono::steady_clock::now() + kConfirmWait;
      bool answered = false;
      while (!answered && std::chrono::steady_clock::now() < until && client.serviceMatched())
        answered = client.waitForReply(seq, 20ms, take);
      if (!answered)
        throw Unanswered(unanswered, why + ": cancelled request " + toText(seq) +
                                         "; the planner did not confirm within " +
                                         toText(std::chrono::duration<double>(kConfirmWait).count()) + " s" +
                                         (client.serviceMatched() ? "" : " (it left the domain)"));
      if (!ok)
        throw Unanswered(unanswered,
                         why + ": cancelled request " + toText(seq) + " (the planner: " + error + ")");
      // The plan was done before the cancel arrived, and the planner has published it on its
      // topics already: it is written too, so what the client says matches what others see.
      late_note = why + ": cancelled request " + toText(seq) + ", but the plan came first (the planner had "
                  "published it); written";
    }
    if (!ok) throw InputError("request", "refused", error);
    Json pj = planToJson(plan, check_errors);
    if (!options.empty()) pj["options"] = parseJson(options, "reply.plan.options");
    pj["map"] = map_info;
    pj["geo_path"] = geo_path;
    writeJsonFile(a->out, pj);
    char line[512];
    std::snprintf(line, sizeof(line),
                  "plan: %s, status %s, %zu views, %.0f m, objective %.1f; round trip %.3f s (compute %.3f s, "
                  "overhead %.1f ms); recheck %s; map %s (sequence %u, %u scans); wrote %s",
                  plan.method.c_str(), toString(plan.status), plan.viewpoints.size(), plan.length_m, plan.objective,
                  round_trip_s, compute_s, 1000 * (round_trip_s - compute_s), check_errors.empty() ? "ok" : "FAILED",
                  map_info["source"].get<std::string>().c_str(), map_info["sequence"].get<unsigned>(),
                  map_info["scans"].get<unsigned>(), a->out.c_str());
    say(line);
    if (!late_note.empty()) say(late_note);
    say(plan.origin ? "origin " + originText(*plan.origin) + (geo_path["published"].get<bool>()
                                                                    ? "; the plan is also on rt/plan3d/geo_path (WGS84)"
                                                                    : "")
                    : "no origin: " + geo_path["note"].get<std::string>());
    if (!check_errors.empty()) {
      for (const auto& e : check_errors) std::fprintf(stderr, "recheck: %s\n", e.c_str());
      throw std::runtime_error("the service's plan failed its recheck");
    }
  });
}

void addTopicsCommand(CLI::App& app) {
  auto seconds = std::make_shared<double>(2.0);
  CLI::App* cmd = app.add_subcommand("topics", "List the DDS topics seen on the domain (endpoints, types, QoS)");
  cmd->add_option("--seconds", *seconds, "discovery time")->capture_default_str();
  cmd->callback([seconds] {
    const dds::Participant p;
    const dds::Entity pubs(dds::check(dds_create_reader(p.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                                      "builtin publication reader"));
    const dds::Entity subs(dds::check(dds_create_reader(p.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                                      "builtin subscription reader"));
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(*seconds * 1000)));  // discovery
    std::map<std::string, std::array<int, 2>> counts;
    std::map<std::string, std::string> types, qos;
    for (int k = 0; k < 2; ++k) {
      void* buf[256] = {nullptr};
      dds_sample_info_t info[256];
      const dds_return_t n = dds_read(k == 0 ? pubs.get() : subs.get(), buf, info, 256, 256);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(buf[i]);
        const std::string t = ep->topic_name ? ep->topic_name : "";
        if (t.rfind("DCPS", 0) == 0) continue;
        counts[t][k]++;
        types[t] = ep->type_name ? ep->type_name : "";
        dds_durability_kind_t d;
        dds_reliability_kind_t r;
        dds_duration_t blocking;
        std::string q;
        if (dds_qget_reliability(ep->qos, &r, &blocking)) q += r == DDS_RELIABILITY_RELIABLE ? "reliable" : "best-effort";
        if (dds_qget_durability(ep->qos, &d)) q += d == DDS_DURABILITY_TRANSIENT_LOCAL ? ", latched" : "";
        qos[t] = q;
      }
      if (n > 0) dds_return_loan(k == 0 ? pubs.get() : subs.get(), buf, n);
    }
    std::printf("%-36s %-48s %4s %4s  %s\n", "topic", "type", "pub", "sub", "qos");
    for (const auto& [t, c] : counts)
      std::printf("%-36s %-48s %4d %4d  %s\n", t.c_str(), types[t].c_str(), c[0], c[1], qos[t].c_str());
  });
}

double stampSeconds(const std_msgs_msg_dds__Header_& h) { return h.stamp_.sec_ + 1e-9 * h.stamp_.nanosec_; }

// One summary line (and a JSON object) per sample of a known topic stamped at or after since_s.
template <typename T>
size_t echoTopic(const dds::Participant& p, const std::string& name, dds::Profile profile, size_t count,
                 double timeout_s, double since_s, const std::function<Json(const T&)>& summarize,
                 Json* last) {
  const dds::Topic<T> topic(p, name);
  const dds::Reader<T> reader(p, topic, dds::Qos(profile));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  size_t seen = 0;
  while (seen < count) {
    reader.take([&](const T& sample, const dds_sample_info_t&) {
      if (seen >= count || stampSeconds(sample.header_) < since_s) return;
      ++seen;
      *last = summarize(sample);
      std::printf("%s %s\n", name.c_str(), last->dump().c_str());
      std::fflush(stdout);
    });
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (seen >= count || left.count() <= 0) break;
    reader.waitForData(left);
  }
  return seen;
}

void addEchoCommand(CLI::App& app) {
  struct EchoArgs {
    std::string topic;
    size_t count = 1;
    double timeout_s = 10;
    std::string json;
    std::string save;
    std::optional<double> since_s;
  };
  auto a = std::make_shared<EchoArgs>();
  CLI::App* cmd = app.add_subcommand("echo", "Print samples of a plan3d topic (a one-line JSON summary each)");
  cmd->add_option("topic", a->topic,
                  "octomap | occupancy_updates | graph | plan | path | geo_path | progress | status (or the DDS name, "
                  "rt/plan3d/...)")
      ->required();
  cmd->add_option("--count", a->count, "samples to print, then exit")->capture_default_str();
  cmd->add_option("--timeout", a->timeout_s, "give up after this many seconds")->capture_default_str();
  cmd->add_option("--json", a->json, "write the last sample's summary here");
  cmd->add_option(
      "--since", a->since_s,
      "skip samples stamped before this time (s since the epoch, as the header's stamp; e.g. fly's "
      "integrated_stamp_s)");
  cmd->add_option("--save", a->save, "octomap: write the last map received to this .ot file (atomically)");
  cmd->callback([a] {
    std::string t = a->topic;
    if (t.rfind("rt/plan3d/", 0) == 0) t = t.substr(10);
    if (!a->save.empty() && t != "octomap")
      throw InputError("save", a->save, "only the octomap topic holds a map to save");
    if (a->since_s) requireFinite(*a->since_s, "since");
    const double since = a->since_s ? *a->since_s : -HUGE_VAL;
    const dds::Participant p;
    dds::RosGraph graph(p);
    const dds::RosNode node(graph, dds::toRosNodeName(services::instanceName("echo")));
    Json last;
    size_t n = 0;
    const std::string name = "rt/plan3d/" + t;
    using namespace dds;
    if (t == "octomap") {
      n = echoTopic<octomap_msgs_msg_dds__Octomap_>(
          p, name, Profile::kLatched, a->count, a->timeout_s, since,
          [save = a->save](const octomap_msgs_msg_dds__Octomap_& m) {
            Json j{{"stamp_s", stampSeconds(m.header_)},
                   {"frame", str(m.header_.frame_id_)},
                   {"id", str(m.id_)},
                   {"binary", m.binary_},
                   {"resolution_m", m.resolution_},
                   {"bytes", m.data_._length}};
            if (!save.empty()) {
              dds::fromMsg(m, MapParams()).save(save);  // through a temporary file and a rename
              j["saved"] = save;
            }
            return j;
          },
          &last);
    } else if (t == "occupancy_updates") {
      n = echoTopic<plan3d_msgs_msg_dds__OccupancyUpdate_>(
          p, name, Profile::kDefault, a->count, a->timeout_s, since,
          [](const plan3d_msgs_msg_dds__OccupancyUpdate_& m) {
            size_t by_state[3] = {0, 0, 0};
            const size_t voxels = VoxelChangeSet::decode(m.runs_._buffer, m.runs_._length, "occupancy_update.runs",
                                                         [&](const octomap::OcTreeKey&, VoxelState st) {
                                                           by_state[static_cast<int>(st)]++;
                                                         });
            return Json{{"stamp_s", stampSeconds(m.header_)}, {"sequence", m.sequence_}, {"scans", m.scans_},
                        {"voxels", voxels}, {"run_bytes", m.runs_._length}, {"unknown", by_state[0]},
                        {"free", by_state[1]}, {"occupied", by_state[2]}};
          },
          &last);
    } else if (t == "graph") {
      n = echoTopic<plan3d_msgs_msg_dds__CandidateGraph_>(
          p, name, Profile::kLatched, a->count, a->timeout_s, since,
          [](const plan3d_msgs_msg_dds__CandidateGraph_& m) {
            return Json{{"views", m.views_._length}, {"edges", m.edge_a_._length}, {"rrt_edges", m.rrt_edges_},
                        {"components", m.components_}, {"largest_component", m.largest_component_},
                        {"voxel_size_m", m.voxel_size_m_}, {"scoring_s", m.scoring_s_}, {"motions_s", m.motions_s_}};
          },
          &last);
    } else if (t == "plan") {
      n = echoTopic<plan3d_msgs_msg_dds__Plan_>(
          p, name, Profile::kLatched, a->count, a->timeout_s, since,
          [](const plan3d_msgs_msg_dds__Plan_& m) {
            Json j{{"stamp_s", stampSeconds(m.header_)}, {"method", str(m.method_)}, {"status", str(m.status_)},
                   {"viewpoints", m.viewpoints_._length}, {"length_m", m.length_m_},
                   {"flight_time_s", m.flight_time_s_}, {"objective", m.objective_}, {"check_ok", m.check_ok_}};
            if (m.has_origin_)
              j["origin"] = {{"latitude_deg", m.origin_latitude_deg_}, {"longitude_deg", m.origin_longitude_deg_},
                             {"height_m", m.origin_height_m_}};
            return j;
          },
          &last);
    } else if (t == "path") {
      n = echoTopic<nav_msgs_msg_dds__Path_>(
          p, name, Profile::kLatched, a->count, a->timeout_s, since,
          [](const nav_msgs_msg_dds__Path_& m) {
            return Json{{"frame", str(m.header_.frame_id_)}, {"poses", m.poses_._length}};
          },
          &last);
    } else if (t == "geo_path") {
      n = echoTopic<geographic_msgs_msg_dds__GeoPath_>(
          p, name, Profile::kLatched, a->count, a->timeout_s, since,
          [](const geographic_msgs_msg_dds__GeoPath_& m) {
            std::map<std::string, size_t> kinds;
            Json poses = Json::array();
            for (uint32_t i = 0; i < m.poses_._length; ++i) {
              const auto& ps = m.poses_._buffer[i];
              const std::string kind = str(ps.header_.frame_id_);
              ++kinds[kind];
              const auto& g = ps.pose_.position_;
              const auto& q = ps.pose_.orientation_;
              poses.push_back({{"kind", kind},
                               {"latitude_deg", g.latitude_},
                               {"longitude_deg", g.longitude_},
                               {"height_m", g.altitude_},
                               {"orientation_xyzw", {q.x_, q.y_, q.z_, q.w_}}});
            }
            return Json{{"stamp_s", stampSeconds(m.header_)}, {"frame", str(m.header_.frame_id_)},
                        {"poses", m.poses_._length}, {"kinds", kinds}, {"path", poses}};
          },
          &last);
    } else if (t == "progress") {
      n = echoTopic<plan3d_msgs_msg_dds__Progress_>(
          p, name, Profile::kDefault, a->count, a->timeout_s, since,
          [](const plan3d_msgs_msg_dds__Progress_& m) {
            return Json{{"client", m.client_}, {"seq", m.seq_}, {"stage", str(m.stage_)}, {"fraction", m.fraction_},
                        {"views", m.views_}, {"objective", m.objective_}};
          },
          &last);
    } else if (t == "status") {
      n = echoTopic<plan3d_msgs_msg_dds__ServiceStatus_>(
          p, name, Profile::kDefault, a->count, a->timeout_s, since,
          [](const plan3d_msgs_msg_dds__ServiceStatus_& m) {
            return Json{{"service", str(m.service_)}, {"instance", str(m.instance_)}, {"version", str(m.version_)},
                        {"alive", m.alive_}, {"load", m.load_}, {"handled", m.handled_},
                        {"last_error", str(m.last_error_)}};
          },
          &last);
    } else {
      throw InputError("topic", a->topic,
                       "must be octomap, occupancy_updates, graph, plan, path, geo_path, progress or status");
    }
    if (!a->json.empty() && n > 0) writeJsonFile(a->json, last);
    if (n < a->count)
      throw std::runtime_error("topic " + name + ": " + toText(n) + " of " + toText(a->count) + " samples within " +
                               toText(a->timeout_s) + " s");
  });
}

}  // namespace

void addDdsCommands(CLI::App& app) {
  addServeCommand(app);
  addUpCommand(app);
  addCallCommand(app);
  addTopicsCommand(app);
  addEchoCommand(app);
}

}  // namespace plan3d::cli
