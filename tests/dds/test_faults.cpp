// Faults survived, nothing lost: services killed with SIGKILL (no clean-up of their own, as in a
// crash) while they work, as processes on loopback (CYCLONEDDS_URI = deploy/cyclonedds/loopback.xml,
// set by CTest), each test case on its own ROS_DOMAIN_ID (58, 59). A scoring worker's death is
// test_processes.cpp's ("a lost worker's share is redone").
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/files.hpp"
#include "core/timer.hpp"
#include "process.hpp"
#include "services/dds/convert.hpp"
#include "services/map_snapshot.hpp"

using namespace plan3d;
using namespace plan3d::test;

namespace {

const std::vector<std::string> kCamera = {"--width", "120", "--height", "90", "--focal", "69"};

/// Waits until `p`'s output holds `text` (the process's own pace: no time of its work is tested).
bool waitForOutput(Process& p, const std::string& text, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (p.output().find(text) == std::string::npos) {
    if (!p.running() || std::chrono::steady_clock::now() > until) return p.output().find(text) != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

void killHard(Process& p) {
  p.sendSignal(SIGKILL);
  REQUIRE(p.waitExit(std::chrono::seconds(10)));
  CHECK(p.exitCode() == 128 + SIGKILL);
}

}  // namespace

TEST_CASE("a planner killed with SIGKILL mid-request: the client says the planner went away, well within its "
          "timeout, and a restarted planner answers the next request",
          "[dds][processes][faults]") {
  const fs::path d = workDir("fault_planner", 58);
  const std::vector<std::string> job = with({"--scene", "builtin:house", "--budget", "150", "--candidates", "300",
                                             "--views", "10", "--seed", "3", "--wait-service", "60"},
                                            kCamera);
  auto planner = std::make_unique<Process>(std::vector<std::string>{"serve", "planner", "--local-scoring"},
                                           d / "planner1.log");
  constexpr int kTimeoutS = 600;
  Process call(with(with({"call", "plan"}, job),
                    {"--progress", "--timeout", std::to_string(kTimeoutS), "--out", (d / "lost.json").string()}),
               d / "call1.log");
  // The planner works on it: the client has its first progress report (map and graph, 0%).
  REQUIRE(waitForOutput(call, "progress: ", std::chrono::seconds(120)));
  killHard(*planner);
  Stopwatch since_kill;
  // It notices once discovery drops the planner's endpoints (its lease, 10 s by default), not at
  // its timeout.
  REQUIRE(call.waitExit(std::chrono::seconds(kTimeoutS / 4)));
  INFO(call.output());
  CHECK(call.exitCode() == 3);  // no answer: the planner left
  CHECK(call.output().find("the planner went away before replying") != std::string::npos);
  CHECK(!fs::exists(d / "lost.json"));
  WARN("the client gave up " << since_kill.seconds() << " s after the kill (timeout " << kTimeoutS << " s)");

  planner = std::make_unique<Process>(std::vector<std::string>{"serve", "planner", "--local-scoring"},
                                      d / "planner2.log");
  run(with(with({"call", "plan"}, job), {"--timeout", "600", "--out", (d / "after.json").string()}),
      d / "call2.log");
  const Json after = readJson(d / "after.json");
  CHECK(after.at("check").at("ok") == true);
  CHECK(after.at("captures").get<size_t>() > 0);
  CHECK(planner->running());
}

TEST_CASE("the mapping service killed with SIGKILL resumes from its snapshot: the same map, a late joiner gets it, "
          "a planner that followed the first service plans on the restarted one's",
          "[dds][processes][faults]") {
  const fs::path d = workDir("fault_mapping", 59);
  const std::string snapshot = (d / "map.snapshot").string();
  const std::vector<std::string> serve = {"serve",      "mapping", "--snapshot", snapshot, "--snapshot-period", "0.5",
                                          "--publish-period", "0.2", "--map-period", "1"};
  auto mapping = std::make_unique<Process>(serve, d / "mapping1.log");
  Process planner({"serve", "planner", "--local-scoring", "--live-quiet", "0.5"}, d / "planner.log");
  const std::vector<std::string> fly = {"fly", "--scene", "builtin:house", "--pattern", "circle", "--rate-hz", "0",
                                        "--wait-integrated", "120"};
  run(with(with(fly, kCamera), {"--views", "4", "--json", (d / "fly1.json").string()}), d / "fly1.log", 300);
  const Json fly1 = readJson(d / "fly1.json");
  REQUIRE(fly1.at("integrated") == 4);

  // The snapshot holds the four images once its period has passed after the last (it is read
  // while the service renames new ones into place: always whole).
  size_t saved_scans = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (saved_scans < 4 && std::chrono::steady_clock::now() < until) {
    saved_scans = services::readMapSnapshot(snapshot, MapParams{}).map.scans();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  REQUIRE(saved_scans == 4);
  // The map before the kill, as a client gets it.
  char since[64];
  std::snprintf(since, sizeof(since), "%.17g", fly1.at("integrated_stamp_s").get<double>());
  run({"echo", "octomap", "--timeout", "60", "--since", since, "--save", (d / "before.ot").string()},
      d / "echo_before.log");

  killHard(*mapping);
  mapping = std::make_unique<Process>(serve, d / "mapping2.log");
  // A late joiner gets the map again, from the restarted service: the map the first one had,
  // which is the snapshot's (the same bytes as the snapshot's map sent as a message and saved),
  // stamped on from the snapshot's data stamp (the sensor's clock, not the restart's).
  run({"echo", "octomap", "--timeout", "60", "--since", since, "--save", (d / "after.ot").string()},
      d / "echo_after.log");
  CHECK(mapping->output().find("resumed from snapshot " + snapshot) != std::string::npos);
  const std::string after = readFile((d / "after.ot").string());
  CHECK(after == readFile((d / "before.ot").string()));
  const services::MapSnapshot saved = services::readMapSnapshot(snapshot, MapParams{});
  CHECK(saved.map.scans() == 4);
  dds::Owned<octomap_msgs_msg_dds__Octomap_> message;
  dds::toMsg(saved.map, &*message);
  CHECK(dds::fromMsg(*message, MapParams()).fileBytes() == after);
  CHECK(after.size() > 10000);

  // The planner's copy of the map follows the restarted service: two more images, then a live
  // plan on all six.
  run(with(with(fly, kCamera), {"--views", "2", "--json", (d / "fly2.json").string()}), d / "fly2.log", 300);
  const Json fly2 = readJson(d / "fly2.json");
  CHECK(fly2.at("scans_before") == 4);  // resumed, not a new map
  CHECK(fly2.at("scans_after") == 6);
  run(with({"call", "plan", "--map", "live", "--roi", "-7.5,-8,0.2,14,5.5,10.3", "--budget", "80", "--candidates",
            "200", "--min-candidates", "100", "--wait-service", "60", "--timeout", "600", "--out",
            (d / "live.json").string()},
           kCamera),
      d / "call.log");
  const Json live = readJson(d / "live.json");
  CHECK(live.at("check").at("ok") == true);
  CHECK(live.at("map").at("source") == "live");
  CHECK(live.at("map").at("scans") == 6);
  CHECK(live.at("captures").get<size_t>() > 0);
  CHECK(planner.output().find("the mapping service restarted") != std::string::npos);
  CHECK(mapping->running());
  CHECK(planner.running());
}
