// The services as separate processes on loopback (CYCLONEDDS_URI = deploy/cyclonedds/loopback.xml,
// set by CTest), driven through the real `plan3d` binary: what a user runs. Each test case uses its
// own ROS_DOMAIN_ID so that CTest can run them side by side. Processes find each other by DDS
// matching (`plan3d call` waits for the service, the planner for its workers), never by sleeps.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "forge.hpp"
#include "io/graph_file.hpp"
#include "process.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/types.hpp"

using namespace plan3d::test;
using plan3d::Json;

namespace {

// The same small job for `plan3d call plan` and `plan3d plan`.
const std::vector<std::string> kCallJob = {"--scene", "builtin:house", "--budget", "150", "--candidates", "300",
                                           "--views", "10", "--width", "120", "--height", "90", "--focal", "69",
                                           "--seed", "3", "--wait-service", "60", "--timeout", "600"};
const std::vector<std::string> kPlanJob = {"--scene", "builtin:house", "--budget-m", "150", "--candidates", "300",
                                           "--views", "10", "--width", "120", "--height", "90", "--focal", "69",
                                           "--seed", "3"};

/// Same viewpoints (position, orientation, type, in order), length and objective.
void requireSamePlan(const Json& a, const Json& b) {
  REQUIRE(a.at("viewpoints").size() == b.at("viewpoints").size());
  REQUIRE(a.at("viewpoints").size() > 0);
  for (size_t i = 0; i < a.at("viewpoints").size(); ++i) {
    const Json& va = a.at("viewpoints")[i];
    const Json& vb = b.at("viewpoints")[i];
    INFO("viewpoint " << i << ": " << va.dump() << " vs " << vb.dump());
    for (int k = 0; k < 3; ++k)
      REQUIRE(va.at("position")[k].get<double>() == Approx(vb.at("position")[k].get<double>()).margin(1e-6));
    REQUIRE(va.at("yaw_deg").get<double>() == Approx(vb.at("yaw_deg").get<double>()).margin(1e-6));
    REQUIRE(va.at("pitch_deg").get<double>() == Approx(vb.at("pitch_deg").get<double>()).margin(1e-6));
    REQUIRE(va.at("type") == vb.at("type"));
  }
  REQUIRE(a.at("length_m").get<double>() == Approx(b.at("length_m").get<double>()).margin(1e-6));
  REQUIRE(a.at("objective").get<double>() == Approx(b.at("objective").get<double>()).epsilon(1e-9));
}

}  // namespace

TEST_CASE("a plan requested from the planner process equals plan3d plan's", "[dds][processes]") {
  const fs::path d = workDir("planner", 51);
  Process planner({"serve", "planner", "--local-scoring"}, d / "planner.log");
  const std::string out = run(with({"call", "plan"}, with(kCallJob, {"--progress", "--out", (d / "called.json").string()})),
                              d / "call.log");
  CHECK(out.find("progress: plan") != std::string::npos);  // progress reports reached the client
  run(with({"plan"}, with(kPlanJob, {"--out", (d / "local.json").string()})), d / "plan.log");
  const Json called = readJson(d / "called.json"), local = readJson(d / "local.json");
  requireSamePlan(called, local);
  CHECK(called.at("method") == "portfolio");  // PlanJobOptions's default
  // The service planned with the settings plan3d plan used, and says so.
  CHECK(called.at("options") == local.at("options"));
  CHECK(called.at("seed") == local.at("seed"));

  // The planner latched its plan: a client that joins now still gets it.
  run({"echo", "plan", "--timeout", "30", "--json", (d / "echo.json").string()}, d / "echo.log");
  const Json echoed = readJson(d / "echo.json");
  CHECK(echoed.at("viewpoints").get<size_t>() == called.at("viewpoints").size());
  CHECK(echoed.at("check_ok") == true);

  // A take-off position (--home x,y,z) reaches the service, and gives the local plan.
  const Json& at = called.at("viewpoints")[1].at("position");
  char home[128];
  std::snprintf(home, sizeof(home), "%.17g,%.17g,%.17g", at[0].get<double>(), at[1].get<double>(), at[2].get<double>());
  run(with({"call", "plan"}, with(kCallJob, {"--home", home, "--out", (d / "called_home.json").string()})),
      d / "call_home.log");
  run(with({"plan"}, with(kPlanJob, {"--home", home, "--out", (d / "local_home.json").string()})), d / "plan_home.log");
  const Json called_home = readJson(d / "called_home.json");
  requireSamePlan(called_home, readJson(d / "local_home.json"));
  CHECK(called_home.at("viewpoints")[0].at("type") == "home");
  CHECK(planner.running());
}

TEST_CASE("the mapping process's latched map reaches a late joiner, the graph service builds on it, the planner plans on its graph", "[dds][processes]") {
  const fs::path d = workDir("mapping", 52);
  run({"map", "--scene", "builtin:house", "--views", "8", "--width", "160", "--height", "120", "--focal", "92",
       "--out", (d / "house.ot").string(), "--json", (d / "map.json").string()},
      d / "map.log");
  Process mapping({"serve", "mapping", "--map", (d / "house.ot").string()}, d / "mapping.log");
  // A first reader waits for the map (so it has been published) ...
  run({"echo", "octomap", "--timeout", "60", "--json", (d / "early.json").string()}, d / "early.log");
  // ... a second one joins afterwards and gets it from the writer's history.
  run({"echo", "octomap", "--timeout", "30", "--json", (d / "late.json").string()}, d / "late.log");
  const Json early = readJson(d / "early.json"), late = readJson(d / "late.json");
  CHECK(late.at("bytes") == early.at("bytes"));
  CHECK(late.at("bytes").get<size_t>() > 1000);
  CHECK(late.at("resolution_m").get<double>() == Approx(0.2));
  CHECK(late.at("binary") == false);  // the full form, for ROS consumers (docs/DDS.md)

  // The graph service builds candidates from the map it receives and latches them.
  // The site's ROI (here the house's default one): the graph service loads no scene.
  const fs::path graphs = d / "graphs";
  fs::create_directories(graphs);
  const std::vector<std::string> settings = {"--roi", "-7.5,-8,0.2,14,5.5,10.3", "--candidates", "200",
                                             "--min-candidates", "100", "--width", "120", "--height", "90",
                                             "--focal", "69"};
  Process graph(with({"serve", "graph", "--graph-dir", graphs.string()}, settings), d / "graph.log");
  run({"echo", "graph", "--timeout", "300", "--json", (d / "graph.json").string()}, d / "echo_graph.log");
  const Json g = readJson(d / "graph.json");
  CHECK(g.at("views").get<size_t>() > 50);
  CHECK(g.at("edges").get<size_t>() > 0);

  // A planner with the same graph folder plans a live request with the graph service's settings
  // on that very graph (no build), and one with other settings on a graph built on request.
  Process planner({"serve", "planner", "--local-scoring", "--graph-dir", graphs.string(), "--live-quiet", "0.2"},
                  d / "planner.log");
  run(with(with({"call", "plan", "--map", "live", "--budget", "80", "--wait-service", "60", "--timeout", "600"}, settings),
           {"--out", (d / "same.json").string()}),
      d / "call_same.log");
  const Json same = readJson(d / "same.json");
  CHECK(same.at("check").at("ok") == true);
  CHECK(same.at("map").at("graph_source") == "graph service (map update 0, the latest on rt/plan3d/graph)");
  CHECK(same.at("captures").get<size_t>() > 0);

  // Nothing unchecked leaves the service: the graph file changed behind the graph service's back
  // (every view moved to 0.5 m above the ground, into unknown space; the checksum made anew, so it
  // loads) gives a plan whose safety recheck fails. The reply is an error naming the check, the
  // client writes no plan, and the latched plan is still the last good one.
  run({"echo", "plan", "--timeout", "30", "--json", (d / "latched_before.json").string()}, d / "echo_before.log");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(graphs)) files.push_back(e.path());
  REQUIRE(files.size() == 1);
  {
    plan3d::ViewpointGraph tampered = plan3d::loadGraph(files[0].string());
    for (plan3d::ViewPose& v : tampered.views) v.position_m.z() = 0.5;
    plan3d::saveGraph(tampered, files[0].string());
  }
  {
    Process refused(with(with({"call", "plan", "--map", "live", "--budget", "80", "--wait-service", "60", "--timeout",
                               "600"},
                              settings),
                         {"--out", (d / "tampered.json").string()}),
                    d / "call_tampered.log");
    REQUIRE(refused.waitExit(std::chrono::seconds(600)));
    INFO(refused.output());
    CHECK(refused.exitCode() != 0);
    CHECK(refused.output().find("the plan failed its safety recheck") != std::string::npos);
    CHECK(refused.output().find("is not in known free space") != std::string::npos);
    CHECK_FALSE(fs::exists(d / "tampered.json"));
  }
  run({"echo", "plan", "--timeout", "30", "--json", (d / "latched_after.json").string()}, d / "echo_after.log");
  CHECK(readJson(d / "latched_after.json") == readJson(d / "latched_before.json"));
  fs::remove(files[0]);  // the next request's graph is built anew on request

  std::vector<std::string> other_settings = settings;
  other_settings[3] = "150";  // --candidates
  run(with(with({"call", "plan", "--map", "live", "--budget", "80", "--wait-service", "60", "--timeout", "600"},
                other_settings),
           {"--out", (d / "other.json").string()}),
      d / "call_other.log");
  const Json other = readJson(d / "other.json");
  CHECK(other.at("map").at("graph_source") == "graph service (map update 0, built on request)");
  CHECK(other.at("captures").get<size_t>() > 0);
  CHECK(graph.running());
  CHECK(mapping.running());
  CHECK(planner.running());
}

TEST_CASE("scoring workers in other processes give the same plan as one, and a lost worker's share is redone",
          "[dds][processes]") {
  const fs::path d = workDir("scoring", 53);
  run(with({"plan"}, with(kPlanJob, {"--out", (d / "local.json").string()})), d / "local.log");
  const Json local = readJson(d / "local.json");

  Process w1({"serve", "scoring"}, d / "w1.log");
  {
    INFO("one worker");
    Process planner({"serve", "planner", "--wait-workers", "1"}, d / "planner1.log");
    run(with({"call", "plan"}, with(kCallJob, {"--out", (d / "one.json").string()})), d / "call1.log");
    requireSamePlan(readJson(d / "one.json"), local);
    planner.stop();
    CHECK(w1.output().find("ready in") != std::string::npos);  // it did score
  }
  {
    INFO("two workers");
    Process w2({"serve", "scoring"}, d / "w2.log");
    Process planner({"serve", "planner", "--wait-workers", "2"}, d / "planner2.log");
    run(with({"call", "plan"}, with(kCallJob, {"--out", (d / "two.json").string()})), d / "call2.log");
    requireSamePlan(readJson(d / "two.json"), local);
    planner.stop();
    CHECK(w2.output().find("ready in") != std::string::npos);
  }
  {
    INFO("a worker dies after its first task");
    Process w3({"serve", "scoring", "--exit-after-tasks", "1"}, d / "w3.log");
    Process planner({"serve", "planner", "--wait-workers", "2"}, d / "planner3.log");
    run(with({"call", "plan"}, with(kCallJob, {"--out", (d / "lost.json").string()})), d / "call3.log");
    requireSamePlan(readJson(d / "lost.json"), local);
    REQUIRE(w3.waitExit(std::chrono::seconds(10)));
    CHECK(w3.exitCode() == 3);
    planner.stop();
    CHECK(planner.output().find("redone after a worker was lost") != std::string::npos);
  }
  {
    INFO("a forger on the domain: a worker's name spoofed, forged results and cancels");
    // In this process, another participant: it publishes statuses in the worker's name (which
    // makes that name contested: the planner scores alone), answers any task first in the
    // worker's name with plausible observations, and cancels every request it sees progress of
    // (the guid and seq are on the public progress topic). The plan is the same.
    const plan3d::dds::Participant forger(53);
    namespace dds = plan3d::dds;
    const dds::Topic<plan3d_msgs_msg_dds__ScoringTask_> task_topic(forger, dds::topics::kScoringTasks);
    const dds::Topic<plan3d_msgs_msg_dds__ScoringResult_> result_topic(forger, dds::topics::kScoringResults);
    const dds::Topic<plan3d_msgs_msg_dds__ServiceStatus_> status_topic(forger, dds::topics::kStatus);
    const dds::Topic<plan3d_msgs_msg_dds__Progress_> progress_topic(forger, dds::topics::kProgress);
    const dds::Topic<plan3d_msgs_msg_dds__Cancel_> cancel_topic(forger, dds::topics::kCancel);
    const dds::Reader<plan3d_msgs_msg_dds__ScoringTask_> tasks(forger, task_topic, dds::Qos(dds::Profile::kWorkQueue));
    const dds::Writer<plan3d_msgs_msg_dds__ScoringResult_> results(forger, result_topic,
                                                                   dds::Qos(dds::Profile::kWorkQueue));
    const dds::Reader<plan3d_msgs_msg_dds__ServiceStatus_> statuses(forger, status_topic, dds::Qos());
    const dds::Writer<plan3d_msgs_msg_dds__ServiceStatus_> spoofed(forger, status_topic, dds::Qos());
    const dds::Reader<plan3d_msgs_msg_dds__Progress_> progress(forger, progress_topic, dds::Qos());
    const dds::Writer<plan3d_msgs_msg_dds__Cancel_> cancels(forger, cancel_topic, dds::Qos());
    Process planner({"serve", "planner"}, d / "planner4.log");
    std::atomic<bool> stop{false};
    std::atomic<size_t> forged_results{0}, forged_cancels{0}, spoofs{0};
    std::thread forge([&] {
      std::set<std::string> workers;
      while (!stop) {
        statuses.take([&](const plan3d_msgs_msg_dds__ServiceStatus_& s, const dds_sample_info_t&) {
          if (dds::str(s.service_) == "scoring") workers.insert(dds::str(s.instance_));
        });
        for (const std::string& w : workers) {
          dds::Owned<plan3d_msgs_msg_dds__ServiceStatus_> m;
          dds::setHeader(&m->header_, "");
          m->service_ = dds::dupString("scoring");
          m->instance_ = dds::dupString(w);
          m->version_ = dds::dupString("");
          m->last_error_ = dds::dupString("");
          m->alive_ = true;
          spoofed.write(*m);
          ++spoofs;
        }
        tasks.take([&](const plan3d_msgs_msg_dds__ScoringTask_& t, const dds_sample_info_t&) {
          writeResultFor(results, t, plan3d::ViewObservations({{1, 0.5f}}, {1}, plan3d::InfoParams{}.discount));
          ++forged_results;
        });
        progress.take([&](const plan3d_msgs_msg_dds__Progress_& m, const dds_sample_info_t&) {
          cancels.write(plan3d_msgs_msg_dds__Cancel_{m.client_, m.seq_});
          cancels.write(plan3d_msgs_msg_dds__Cancel_{m.client_, -1});
          forged_cancels += 2;
        });
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    run(with({"call", "plan"}, with(kCallJob, {"--progress", "--out", (d / "forged.json").string()})), d / "call4.log");
    stop = true;
    forge.join();
    requireSamePlan(readJson(d / "forged.json"), local);
    CHECK(readJson(d / "forged.json").at("status") == "complete");  // not cancelled
    CHECK(forged_cancels > 0);
    CHECK(spoofs > 0);
    planner.stop();
    CHECK(planner.output().find("rejected cancel") != std::string::npos);
    CHECK(planner.output().find("rejected status") != std::string::npos);
  }
  CHECK(w1.running());
}

TEST_CASE("planner on one host, client and scoring worker on another (network namespaces joined by veth)",
          "[dds][processes][netns]") {
  const fs::path d = workDir("two_hosts", 54);
  const TwoHosts hosts;
  if (geteuid() != 0 || !hosts.ok()) {
    // Needs root and `ip netns` (iproute2); CTest reports exit code 77 as skipped.
    std::fprintf(stderr, "SKIPPED: cannot create network namespaces here (root and iproute2 needed)\n");
    std::exit(77);
  }
  // No loopback shortcut: the namespaces see only their own lo and the veth.
  Process planner({"serve", "planner", "--wait-workers", "1"}, d / "planner.log", hosts.on(0));
  Process worker({"serve", "scoring"}, d / "worker.log", hosts.on(1));
  run(with({"call", "plan"}, with(kCallJob, {"--out", (d / "called.json").string()})), d / "call.log", 600,
      hosts.on(1));
  run(with({"plan"}, with(kPlanJob, {"--out", (d / "local.json").string()})), d / "local.log");
  requireSamePlan(readJson(d / "called.json"), readJson(d / "local.json"));
  CHECK(worker.output().find("ready in") != std::string::npos);  // the worker on host b scored
  CHECK(planner.output().find("distributed") != std::string::npos);
  planner.stop();
  worker.stop();
}

TEST_CASE("SIGTERM stops the planner within 2 s: the running request is cancelled in its stage, the waiting one "
          "answered, both told why", "[dds][processes]") {
  const fs::path d = workDir("sigterm", 66);
  Process planner({"serve", "planner", "--local-scoring"}, d / "planner.log");
  // Full-size scoring of 3000 candidates: minutes of work on two cores, stopped within its scoring.
  const std::vector<std::string> big = {"call", "plan", "--scene", "builtin:house", "--budget", "150", "--candidates",
                                        "3000", "--seed", "3", "--wait-service", "60", "--timeout", "600", "--progress"};
  Process running(with(big, {"--out", (d / "running.json").string()}), d / "running.log");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (running.output().find("progress: ") == std::string::npos) {
    INFO("running client:\n" << running.output() << "\nplanner:\n" << planner.output());
    REQUIRE(std::chrono::steady_clock::now() < until);
    REQUIRE(running.running());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // A second client: its request waits in the queue (discovery and delivery take well under 3 s
  // on loopback), while the first one goes into its scan, map or scoring.
  Process waiting(with(big, {"--out", (d / "waiting.json").string()}), d / "waiting.log");
  std::this_thread::sleep_for(std::chrono::seconds(3));
  REQUIRE(planner.running());
  const auto sent = std::chrono::steady_clock::now();
  kill(planner.pid(), SIGTERM);
  REQUIRE(planner.waitExit(std::chrono::seconds(30)));
  const double exit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  INFO("planner output:\n" << planner.output());
  CHECK(exit_s <= 2.0);
  CHECK(planner.exitCode() == 0);
  REQUIRE(running.waitExit(std::chrono::seconds(30)));
  REQUIRE(waiting.waitExit(std::chrono::seconds(30)));
  INFO("running client:\n" << running.output() << "\nwaiting client:\n" << waiting.output());
  CHECK(running.exitCode() != 0);
  CHECK(running.output().find("cancelled during") != std::string::npos);
  CHECK(running.output().find("the planner is stopping") != std::string::npos);
  CHECK(waiting.exitCode() != 0);
  CHECK(waiting.output().find("the planner is stopping") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "running.json"));
  // With no planner left, Ctrl-C ends a call's wait for the service at once, and it sends nothing.
  Process orphan({"call", "plan", "--scene", "builtin:house", "--wait-service", "60", "--out",
                  (d / "orphan.json").string()}, d / "orphan.log");
  std::this_thread::sleep_for(std::chrono::seconds(2));  // past its start, into the wait
  orphan.sendSignal(SIGINT);
  REQUIRE(orphan.waitExit(std::chrono::seconds(5)));
  INFO("client without a planner:\n" << orphan.output());
  CHECK(orphan.exitCode() == 130);  // interrupted: 128 + SIGINT, as shells report it
  CHECK(orphan.output().find("interrupted before the request was sent") != std::string::npos);
}

TEST_CASE("a client that gives up on its request (its timeout, Ctrl-C) cancels it: the planner stops that job "
          "and answers the next request", "[dds][processes]") {
  const fs::path d = workDir("call_cancel", 67);
  Process planner({"serve", "planner", "--local-scoring"}, d / "planner.log");
  // Full-size scoring of 3000 candidates: minutes of work on two cores, unless cancelled.
  const std::vector<std::string> big = {"call", "plan", "--scene", "builtin:house", "--budget", "150", "--candidates",
                                        "3000", "--seed", "3", "--wait-service", "60", "--progress"};
  auto cancelledJobs = [&] {
    size_t n = 0;
    for (size_t at = planner.output().find("failed: cancelled during"); at != std::string::npos;
         at = planner.output().find("failed: cancelled during", at + 1))
      ++n;
    return n;
  };
  auto waitForCancelled = [&](size_t n) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (cancelledJobs() < n && std::chrono::steady_clock::now() < until && planner.running())
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return cancelledJobs() >= n;
  };
  {  // Its --timeout passes: it cancels, waits for the planner's answer, says so and writes nothing.
    Process call(with(big, {"--timeout", "5", "--out", (d / "timeout.json").string()}), d / "timeout.log");
    REQUIRE(call.waitExit(std::chrono::seconds(120)));
    INFO("client:\n" << call.output() << "\nplanner:\n" << planner.output());
    CHECK(call.exitCode() == 3);  // no answer in time: a script may call again
    CHECK(call.output().find("no reply within 5 s: cancelled request 1") != std::string::npos);
    CHECK(call.output().find("(the planner: cancelled during") != std::string::npos);
    CHECK_FALSE(fs::exists(d / "timeout.json"));
    CHECK(waitForCancelled(1));
  }
  {  // Ctrl-C (SIGINT) once the planner works on it.
    Process call(with(big, {"--timeout", "600", "--out", (d / "interrupted.json").string()}), d / "interrupted.log");
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (call.output().find("progress: ") == std::string::npos) {
      INFO("client:\n" << call.output() << "\nplanner:\n" << planner.output());
      REQUIRE(std::chrono::steady_clock::now() < until);
      REQUIRE(call.running());
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    call.sendSignal(SIGINT);
    REQUIRE(call.waitExit(std::chrono::seconds(30)));
    INFO("client:\n" << call.output() << "\nplanner:\n" << planner.output());
    CHECK(call.exitCode() == 130);
    CHECK(call.output().find("interrupted: cancelled request 1 (the planner: cancelled during") != std::string::npos);
    CHECK_FALSE(fs::exists(d / "interrupted.json"));
    CHECK(waitForCancelled(2));
  }
  {  // Ctrl-C on a request that waits behind another: the planner answers it at once, not after
     // the job ahead of it.
    Process ahead(with(big, {"--timeout", "600", "--out", (d / "ahead.json").string()}), d / "ahead.log");
    auto waitFor = [](Process& p, const std::string& text) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      while (p.output().find(text) == std::string::npos && p.running() && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      return p.output().find(text) != std::string::npos;
    };
    REQUIRE(waitFor(ahead, "progress: "));
    Process queued(with(big, {"--timeout", "600", "--out", (d / "queued.json").string()}), d / "queued.log");
    REQUIRE(waitFor(queued, "sent request 1 to the planner"));
    std::this_thread::sleep_for(std::chrono::seconds(1));  // delivered: well under 1 s on loopback
    queued.sendSignal(SIGINT);
    REQUIRE(queued.waitExit(std::chrono::seconds(30)));
    INFO("queued client:\n" << queued.output() << "\nplanner:\n" << planner.output());
    CHECK(queued.exitCode() == 130);
    CHECK(queued.output().find("interrupted: cancelled request 1 (the planner: cancelled before planning started "
                               "(it waited in the queue))") != std::string::npos);
    CHECK(ahead.running());  // the job ahead goes on
    ahead.sendSignal(SIGINT);
    REQUIRE(ahead.waitExit(std::chrono::seconds(30)));
    CHECK(waitForCancelled(3));
  }
  // The planner is free again: a small request is answered.
  run({"call", "plan", "--scene", "builtin:house", "--budget", "80", "--candidates", "200", "--views", "10", "--seed",
       "3", "--wait-service", "60", "--timeout", "600", "--out", (d / "after.json").string()},
      d / "after.log");
  CHECK(readJson(d / "after.json").at("check").at("ok") == true);
  CHECK(planner.running());
}
