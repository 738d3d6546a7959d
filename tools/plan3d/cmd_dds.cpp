// plan3d serve | up | call | topics: the DDS services and their command-line client.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <array>
#include <map>
#include <thread>

#include "cli_common.hpp"
#include "core/timer.hpp"
#include "dds/convert.hpp"
#include "dds/service.hpp"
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
extern "C" void onSignal(int) { g_stop = true; }

void installStop() {
  g_stop = false;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

struct ServeArgs {
  std::string service;
  SiteArgs site;
  GraphArgs graph;
  ScanArgs scan;
  std::string map_file, colmap;
  double publish_period_s = 1.0;
  size_t exit_after_tasks = 0;
  bool local_scoring = false;
};

void serveOne(const std::string& name, const ServeArgs& a, const dds::Participant& p) {
  services::StatusPublisher status(p, name);
  if (name == "planner") {
    services::PlannerService s(p, status, !a.local_scoring);
    s.run(g_stop);
  } else if (name == "scoring") {
    services::ScoringWorker s(p, status, a.exit_after_tasks);
    s.run(g_stop);
  } else if (name == "mapping") {
    services::MappingOptions o;
    o.map.resolution_m = a.scan.resolution_m.value_or(MapParams::kDefaultResolution_m);
    if (a.scan.max_range_m) o.map.max_range_m = *a.scan.max_range_m;
    o.map_file = a.map_file;
    o.colmap_workspace = a.colmap;
    o.publish_period_s = a.publish_period_s;
    services::MappingService s(p, status, o);
    s.run(g_stop);
  } else if (name == "graph") {
    services::GraphServiceOptions o;
    o.site = a.site.toOptions();
    o.graph = a.graph.toOptions(a.scan.toOptions().camera);
    services::GraphService s(p, status, o);
    s.run(g_stop);
  } else {
    throw InputError("service", name, "must be mapping, graph, scoring or planner");
  }
}

void addServeCommand(CLI::App& app) {
  auto a = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand("serve", "Run one DDS service: mapping | graph | scoring | planner");
  cmd->add_option("service", a->service, "mapping | graph | scoring | planner")->required();
  a->site.add(*cmd);
  a->graph.add(*cmd);
  a->scan.add(*cmd);
  cmd->add_option("--map", a->map_file, "mapping: start from this map (.ot)");
  cmd->add_option("--colmap-workspace", a->colmap, "mapping: integrate this COLMAP workspace first");
  cmd->add_option("--publish-period", a->publish_period_s, "mapping: publish at most this often (s)")
      ->capture_default_str();
  cmd->add_option("--exit-after-tasks", a->exit_after_tasks, "scoring, for tests: exit abruptly after N tasks");
  cmd->add_flag("--local-scoring", a->local_scoring, "planner: never use scoring workers");
  cmd->callback([a] {
    installStop();
    const dds::Participant p;
    serveOne(a->service, *a, p);
  });
}

void addUpCommand(CLI::App& app) {
  auto a = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand("up", "Run all services in one process (the embedded ground-station setup)");
  a->site.add(*cmd);
  a->graph.add(*cmd);
  a->scan.add(*cmd);
  cmd->add_option("--map", a->map_file, "mapping: start from this map (.ot)");
  cmd->add_option("--publish-period", a->publish_period_s, "mapping: publish at most this often (s)")
      ->capture_default_str();
  cmd->callback([a] {
    installStop();
    const dds::Participant p;
    a->local_scoring = true;  // one machine: the planner scores itself
    std::vector<std::thread> threads;
    std::atomic<int> failed{0};
    for (const char* s : {"mapping", "graph", "planner"}) {
      threads.emplace_back([&, s] {
        try {
          serveOne(s, *a, p);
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
  services::CallArgs request;
  std::string roi, flight_box, start;
  std::vector<std::string> no_fly;
  std::string out = "out/plan.json";
  double timeout_s = 600;
  double wait_s = 30;
  bool progress = false;
};

void addCallCommand(CLI::App& app) {
  auto a = std::make_shared<CallArgs>();
  CLI::App* call = app.add_subcommand("call", "Call a plan3d DDS service");
  call->require_subcommand(1);
  CLI::App* cmd = call->add_subcommand("plan", "Request a plan from the planning service (plan3d/plan)");
  cmd->add_option("--scene", a->request.scene, "scene, as the service sees it")->capture_default_str();
  cmd->add_option("--roi", a->roi, "ROI box x0,y0,z0,x1,y1,z1");
  cmd->add_option("--no-fly", a->no_fly, "no-fly box, repeatable");
  cmd->add_option("--flight-box", a->flight_box, "flight box");
  cmd->add_option("--min-altitude", a->request.min_altitude_m, "minimum altitude (m); < 0: default");
  cmd->add_option("--budget-kind", a->request.budget_kind, "distance | time")->capture_default_str();
  cmd->add_option("--budget", a->request.budget, "budget (m or s)")->capture_default_str();
  cmd->add_option("--method", a->request.method, "planning method")->capture_default_str();
  cmd->add_option("--home", a->start, "take-off position x,y,z");
  cmd->add_option("--deadline", a->request.deadline_s, "planning deadline (s, 0: none)");
  cmd->add_option("--candidates", a->request.max_candidates, "most candidates (0: default)");
  cmd->add_option("--seed", a->request.seed, "seed (0: default)");
  cmd->add_option("--views", a->request.initial_views, "initial scan views (0: default)");
  cmd->add_option("--width", a->request.width, "camera width (0: default)");
  cmd->add_option("--height", a->request.height, "camera height");
  cmd->add_option("--focal", a->request.focal_px, "camera focal length (px)");
  cmd->add_option("--out", a->out, "plan file to write")->capture_default_str();
  cmd->add_option("--timeout", a->timeout_s, "seconds to wait for the reply")->capture_default_str();
  cmd->add_option("--wait-service", a->wait_s, "seconds to wait for the service to appear")->capture_default_str();
  cmd->add_flag("--progress", a->progress, "print the service's progress reports");
  cmd->callback([a] {
    if (!a->roi.empty()) a->request.roi = parseBox(a->roi, "--roi");
    for (size_t i = 0; i < a->no_fly.size(); ++i) a->request.no_fly.push_back(parseBox(a->no_fly[i], "--no-fly"));
    if (!a->flight_box.empty()) a->request.flight_box = parseBox(a->flight_box, "--flight-box");
    if (!a->start.empty()) {
      const Box3 b = parseBox(a->start + "," + a->start, "--home");  // x,y,z twice: a degenerate box is rejected
      a->request.start = b.min_m;
    }
    const dds::Participant p;
    dds::ServiceClient<plan3d_msgs_srv_dds__Plan_Request_, plan3d_msgs_srv_dds__Plan_Response_> client(
        p, dds::topics::kPlanService);
    const dds::Topic<plan3d_msgs_msg_dds__Progress_> progress_topic(p, dds::topics::kProgress);
    const dds::Reader<plan3d_msgs_msg_dds__Progress_> progress(p, progress_topic, dds::Qos(dds::Profile::kDefault));
    if (!client.waitForService(std::chrono::milliseconds(static_cast<int64_t>(a->wait_s * 1000))))
      throw std::runtime_error("no planning service (plan3d/plan) within " + toText(a->wait_s) + " s");
    if (a->progress) progress.waitForMatch(1, 2s);
    dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> req;
    services::toRequest(a->request, req);
    Stopwatch w;
    const int64_t seq = client.send(*req);
    bool ok = false;
    std::string error;
    Plan plan;
    bool check_ok = false;
    double compute_s = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(a->timeout_s * 1000));
    bool got = false;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      got = client.waitForReply(seq, 200ms, [&](const plan3d_msgs_srv_dds__Plan_Response_& r) {
        ok = r.ok_;
        error = dds::str(r.error_);
        compute_s = r.compute_s_;
        if (ok) {
          plan = dds::fromMsg(r.plan_);
          check_ok = r.plan_.check_ok_;
        }
      });
      if (a->progress)
        progress.take([&](const plan3d_msgs_msg_dds__Progress_& m, const dds_sample_info_t&) {
          if (m.client_ == client.guid() && m.seq_ == seq)
            say("progress: " + dds::str(m.stage_) + " " + toText(std::round(m.fraction_ * 100)) + "%");
        });
    }
    if (!got) throw std::runtime_error("no reply within " + toText(a->timeout_s) + " s");
    if (!ok) throw InputError("request", "refused", error);
    writeJsonFile(a->out, planToJson(plan, check_ok ? std::vector<std::string>{} : std::vector<std::string>{"see service"}));
    char line[512];
    std::snprintf(line, sizeof(line),
                  "plan: %s, status %s, %zu views, %.0f m, objective %.1f; round trip %.3f s (compute %.3f s, "
                  "overhead %.1f ms); wrote %s",
                  plan.method.c_str(), toString(plan.status), plan.viewpoints.size(), plan.length_m, plan.objective,
                  w.seconds(), compute_s, 1000 * (w.seconds() - compute_s), a->out.c_str());
    say(line);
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

}  // namespace

void addDdsCommands(CLI::App& app) {
  addServeCommand(app);
  addUpCommand(app);
  addCallCommand(app);
  addTopicsCommand(app);
}

}  // namespace plan3d::cli
