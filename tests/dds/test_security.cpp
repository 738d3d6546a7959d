// DDS Security with real processes (docs/DDS.md, "DDS Security"): each test case makes a new
// station's material with tools/make-security (a CA, certificates, signed governance and
// permissions) and runs `plan3d` processes with an identity's configuration after loopback.xml in
// CYCLONEDDS_URI, as a user does. Each test case has its own ROS_DOMAIN_ID.
#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

using namespace plan3d::test;
using plan3d::Json;

namespace {

const std::string kLoopback = "file://" + std::string(PLAN3D_SOURCE_DIR) + "/deploy/cyclonedds/loopback.xml";

/// A station's material in d/name, made by tools/make-security.
fs::path makeStation(const fs::path& d, const std::string& name) {
  fs::create_directories(d);
  const fs::path dir = d / name;
  const std::string command = std::string(PLAN3D_SOURCE_DIR) + "/tools/make-security " + dir.string() +
                              " --station " + name + " > " + (d / (name + ".log")).string() + " 2>&1";
  INFO(command);
  REQUIRE(std::system(command.c_str()) == 0);
  REQUIRE(fs::exists(dir / "permissions.p7s"));
  return dir;
}

/// The prefix that runs plan3d as `identity` of the station in `dir` (security after loopback).
std::vector<std::string> as(const fs::path& dir, const std::string& identity) {
  return {"env", "CYCLONEDDS_URI=" + kLoopback + ",file://" + (dir / identity / "cyclonedds.xml").string()};
}

/// plan3d run to its end (no exit code required); returns {exit code, output}.
std::pair<int, std::string> attempt(const std::vector<std::string>& args, const fs::path& log,
                                    const std::vector<std::string>& prefix = {}, int timeout_s = 120) {
  Process p(args, log, prefix);
  REQUIRE(p.waitExit(std::chrono::seconds(timeout_s)));
  return {p.exitCode(), p.output()};
}

// A small real plan (as in test_processes.cpp).
const std::vector<std::string> kCallJob = {"--scene",      "builtin:house",
                                           "--budget",     "150",
                                           "--candidates", "300",
                                           "--views",      "10",
                                           "--width",      "120",
                                           "--height",     "90",
                                           "--focal",      "69",
                                           "--seed",       "3",
                                           "--timeout",    "600"};

bool listsTopic(const std::string& topics_output, const std::string& topic) {
  return topics_output.find("\n" + topic + " ") != std::string::npos;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE(in.good());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every DDS topic plan3d uses, read from the source that names them (so a new one is seen here).
std::set<std::string> plan3dTopics() {
  const std::string src = std::string(PLAN3D_SOURCE_DIR) + "/services/dds/";
  std::set<std::string> topics;
  const std::regex constant("constexpr const char\\* k\\w+ = \"([^\"]+)\"");
  for (const char* file : {"types.hpp", "ros_graph.hpp"}) {
    const std::string text = readText(src + file);
    for (std::sregex_iterator m(text.begin(), text.end(), constant), end; m != end; ++m) {
      const std::string name = (*m)[1];
      if (name.rfind("rt/", 0) == 0 || name == "ros_discovery_info") {
        topics.insert(name);
      } else if (std::regex_match(name,
                                  std::regex("[a-z0-9_]+/[A-Za-z0-9_]+"))) {  // a service: request, reply
        topics.insert("rq/" + name + "Request");
        topics.insert("rr/" + name + "Reply");
      }
    }
  }
  return topics;
}

}  // namespace

TEST_CASE("the security templates cover exactly plan3d's topics", "[dds][security]") {
  const std::set<std::string> topics = plan3dTopics();
  REQUIRE(topics.count("rq/plan3d/planRequest") == 1);
  REQUIRE(topics.count("rt/plan3d/scoring/results") == 1);
  REQUIRE(topics.size() > 20);

  // Governance: each topic falls under a topic rule (otherwise Cyclone refuses it on a secured domain).
  const std::string governance = readText(std::string(PLAN3D_SOURCE_DIR) + "/deploy/security/governance.xml");
  std::vector<std::string> rules;
  const std::regex rule("<topic_expression>([^<]+)</topic_expression>");
  for (std::sregex_iterator m(governance.begin(), governance.end(), rule), end; m != end; ++m)
    rules.push_back((*m)[1]);
  for (const auto& t : topics) {
    INFO("topic " << t);
    CHECK(std::any_of(rules.begin(), rules.end(),
                      [&](const std::string& r) { return fnmatch(r.c_str(), t.c_str(), 0) == 0; }));
  }

  // Permissions: every topic has a writer and a reader role; every granted topic exists.
  const std::string permissions =
      readText(std::string(PLAN3D_SOURCE_DIR) + "/deploy/security/permissions.xml");
  std::map<std::string, std::set<std::string>> published, subscribed;  // topic -> roles
  const std::regex grant("<grant name=\"plan3d_(\\w+)\">([\\s\\S]*?)</grant>");
  const std::regex section("<(publish|subscribe)><topics>([\\s\\S]*?)</topics>");
  const std::regex topic("<topic>([^<]+)</topic>");
  std::set<std::string> roles;
  for (std::sregex_iterator g(permissions.begin(), permissions.end(), grant), end; g != end; ++g) {
    const std::string role = (*g)[1], body = (*g)[2];
    roles.insert(role);
    CHECK(body.find("<subject_name>CN=plan3d-" + role + ",O=@STATION@</subject_name>") != std::string::npos);
    CHECK(body.find("<default>DENY</default>") != std::string::npos);
    for (std::sregex_iterator sec(body.begin(), body.end(), section); sec != end; ++sec) {
      const std::string kind = (*sec)[1], list = (*sec)[2];
      for (std::sregex_iterator t(list.begin(), list.end(), topic); t != end; ++t) {
        INFO("grant " << role << " " << kind << " " << (*t)[1]);
        CHECK(topics.count((*t)[1]) == 1);
        (kind == "publish" ? published : subscribed)[(*t)[1]].insert(role);
      }
    }
  }
  CHECK(roles == std::set<std::string>{"mapping", "graph", "planner", "scoring", "station", "operator",
                                       "viewer", "drone"});
  for (const auto& t : topics) {
    INFO("topic " << t);
    CHECK(!published[t].empty());
    CHECK(!subscribed[t].empty());
  }
  // The rules the issue names: who may ask for plans and cancel them, who may forge results or maps.
  CHECK(published["rq/plan3d/planRequest"] == std::set<std::string>{"operator"});
  CHECK(published["rt/plan3d/cancel"] == std::set<std::string>{"operator"});
  CHECK(published["rt/plan3d/scoring/results"] == std::set<std::string>{"scoring"});
  CHECK(published["rt/plan3d/octomap"] == (std::set<std::string>{"mapping", "station"}));
  CHECK(published["rt/plan3d/path"] == (std::set<std::string>{"planner", "station"}));
  CHECK(published["rt/plan3d/geo_path"] == (std::set<std::string>{"planner", "station"}));
  CHECK(subscribed["rt/plan3d/geo_path"] == (std::set<std::string>{"operator", "viewer"}));
  CHECK(subscribed["rq/plan3d/planRequest"] == (std::set<std::string>{"planner", "station"}));
}

TEST_CASE("on a secured domain, a participant without a certificate sees none of plan3d's topics",
          "[dds][processes][security]") {
  const fs::path d = workDir("security_unauthenticated", 171);
  const fs::path station = makeStation(d, "st171");
  // The ground station in one process (mapping, graph, planner on one participant): the station's grant.
  Process ground({"up", "--site", std::string(PLAN3D_SOURCE_DIR) + "/deploy/sites/builtin_house.json",
                  "--max-range", "40"},
                 d / "up.log", as(station, "station"));

  // An authenticated viewer discovers the station's endpoints (so it is up and visible to those
  // the governance lets in). `topics` listens for a fixed time: retry until it has them.
  std::string seen;
  for (int i = 0; i < 20 && !listsTopic(seen, "rt/plan3d/status"); ++i)
    seen = run({"topics", "--seconds", "2"}, d / "topics_viewer.log", 60, as(station, "viewer"));
  INFO("viewer's plan3d topics:\n" << seen);
  REQUIRE(listsTopic(seen, "rt/plan3d/status"));
  CHECK(listsTopic(seen, "rq/plan3d/planRequest"));
  CHECK(listsTopic(seen, "rt/plan3d/plan"));
  CHECK(listsTopic(seen, "rt/plan3d/depth/image"));
  CHECK(listsTopic(seen, "rt/plan3d/graph"));

  // A drone (plan3d fly as the drone identity) sends depth images into the secured mapping
  // service and sees them integrated; a viewer then reads the map.
  run({"fly", "--scene", "builtin:house", "--pattern", "circle", "--views", "3", "--width", "80", "--height",
       "60", "--focal", "46", "--rate-hz", "0", "--wait-integrated", "120", "--json",
       (d / "fly.json").string()},
      d / "fly.log", 300, as(station, "drone"));
  CHECK(readJson(d / "fly.json").at("integrated") == 3);
  // The latched map may still be the one from before the images (the next goes out once the
  // mapping service is idle, a publish period later): read until it holds them.
  size_t map_bytes = 0;
  for (int i = 0; i < 10 && map_bytes <= 1000; ++i) {
    run({"echo", "octomap", "--timeout", "60", "--json", (d / "octomap.json").string()}, d / "echo_map.log",
        120, as(station, "viewer"));
    map_bytes = readJson(d / "octomap.json").at("bytes").get<size_t>();
  }
  CHECK(map_bytes > 1000);

  // The same domain, loopback.xml only: no endpoint of plan3d's, no sample, no service.
  const std::string plain = run({"topics", "--seconds", "4"}, d / "topics_plain.log");
  INFO("unauthenticated participant's topics:\n" << plain);
  CHECK(plain.find("plan3d") == std::string::npos);
  CHECK(plain.find("ros_discovery_info") == std::string::npos);
  const auto [echo_code, echo_out] = attempt({"echo", "status", "--timeout", "4"}, d / "echo_plain.log");
  INFO(echo_out);
  CHECK(echo_code != 0);  // no status sample reached it, though each service sends one a second
  CHECK(echo_out.find("0 of 1 samples") != std::string::npos);
  const auto [call_code, call_out] =
      attempt({"call", "plan", "--scene", "builtin:house", "--wait-service", "4"}, d / "call_plain.log");
  INFO(call_out);
  CHECK(call_code == 3);  // no planning service it may talk to: no answer
  CHECK(call_out.find("no planning service") != std::string::npos);

  // A certificate of another station's CA (same station name, same identity) does not get in either.
  const fs::path rogue = makeStation(d / "other", "st171");
  const auto [rogue_code, rogue_out] =
      attempt({"call", "plan", "--scene", "builtin:house", "--wait-service", "6"}, d / "call_rogue.log",
              as(rogue, "operator"));
  INFO(rogue_out);
  CHECK(rogue_code != 0);
  CHECK(rogue_out.find("no planning service") != std::string::npos);
  // The station refused its certificate in the handshake (Cyclone 0.10's log line).
  CHECK(ground.output().find("Certificate not valid") != std::string::npos);
  CHECK(ground.running());

  // Control: without security, the same `topics` does see a planner's topics (on its own domain).
  setenv("ROS_DOMAIN_ID", "172", 1);
  Process open_planner({"serve", "planner", "--local-scoring"}, d / "open_planner.log");
  std::string open_seen;
  for (int i = 0; i < 20 && !listsTopic(open_seen, "rt/plan3d/status"); ++i)
    open_seen = run({"topics", "--seconds", "2"}, d / "topics_open.log");
  CHECK(listsTopic(open_seen, "rt/plan3d/status"));
}

TEST_CASE("on a secured domain, a viewer cannot request a plan and an operator gets one (scored by a worker)",
          "[dds][processes][security]") {
  const fs::path d = workDir("security_permissions", 173);
  const fs::path station = makeStation(d, "st173");
  // Distributed scoring: the scoring topics pass between the planner's and a worker's identities.
  Process worker({"serve", "scoring"}, d / "worker.log", as(station, "scoring"));
  Process planner({"serve", "planner", "--wait-workers", "1"}, d / "planner.log", as(station, "planner"));

  // The viewer's grant has no rq/plan3d/planRequest: its participant may not even make the topic.
  const auto [viewer_code, viewer_out] = attempt(
      with({"call", "plan"}, with(kCallJob, {"--wait-service", "30", "--out", (d / "viewer.json").string()})),
      d / "call_viewer.log", as(station, "viewer"));
  INFO("viewer's call:\n" << viewer_out);
  CHECK(viewer_code != 0);
  CHECK(viewer_out.find("rq/plan3d/planRequest") != std::string::npos);
  CHECK(viewer_out.find("DDS Security permissions") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "viewer.json"));

  // A viewer that grants itself the request and cancel topics: its own permissions document, signed by a CA
  // of its own (another station's). Its participant accepts it; the planner, which checks a
  // peer's permissions against the station's CA, does not, so the viewer finds no service.
  const fs::path rogue = makeStation(d / "other", "st173");
  {
    std::string forged = readText(station / "permissions.xml");
    const std::string grant = "<grant name=\"plan3d_viewer\">";
    const size_t at = forged.find("<publish><topics>", forged.find(grant));
    REQUIRE(at != std::string::npos);
    forged.insert(at + std::string("<publish><topics>").size(),
                  "\n          <topic>rq/plan3d/planRequest</topic>\n          <topic>rt/plan3d/cancel</topic>");
    const size_t sub = forged.find("<subscribe><topics>", at);
    REQUIRE(sub != std::string::npos);
    forged.insert(sub + std::string("<subscribe><topics>").size(),
                  "\n          <topic>rr/plan3d/planReply</topic>");
    std::ofstream(d / "forged.xml") << forged;
    const std::string sign = "openssl smime -sign -text -in " + (d / "forged.xml").string() + " -signer " +
                             (rogue / "ca.pem").string() + " -inkey " +
                             (rogue / "private" / "ca_key.pem").string() + " -out " +
                             (d / "forged.p7s").string();
    REQUIRE(std::system(sign.c_str()) == 0);
    std::string config = readText(station / "viewer" / "cyclonedds.xml");
    config = std::regex_replace(config, std::regex("file:[^<]*/permissions.p7s"),
                                "file:" + (d / "forged.p7s").string());
    // The permissions CA signs the governance too: the forger's CA needs its own (same) governance.
    config = std::regex_replace(config, std::regex("file:[^<]*/governance.p7s"),
                                "file:" + (rogue / "governance.p7s").string());
    config = std::regex_replace(config, std::regex("<PermissionsCA>file:[^<]*</PermissionsCA>"),
                                "<PermissionsCA>file:" + (rogue / "ca.pem").string() + "</PermissionsCA>");
    std::ofstream(d / "forged_viewer.xml") << config;
  }
  const auto [forged_code, forged_out] = attempt(
      with({"call", "plan"}, with(kCallJob, {"--wait-service", "10", "--out", (d / "forged.json").string()})),
      d / "call_forged.log",
      {"env", "CYCLONEDDS_URI=" + kLoopback + ",file://" + (d / "forged_viewer.xml").string()});
  INFO("self-permitted viewer's call:\n" << forged_out);
  CHECK(forged_code != 0);
  CHECK(forged_out.find("no planning service") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "forged.json"));
  // The refusal is the planner's check of the peer's signed permissions (Cyclone 0.10's log line).
  CHECK(planner.output().find("permissions from plugin") != std::string::npos);

  // The operator's grant has it: a real plan comes back and passes its recheck.
  const std::string out =
      run(with({"call", "plan"},
               with(kCallJob, {"--wait-service", "60", "--out", (d / "operator.json").string()})),
          d / "call_operator.log", 600, as(station, "operator"));
  CHECK(out.find("recheck ok") != std::string::npos);
  const Json plan = readJson(d / "operator.json");
  CHECK(plan.at("viewpoints").size() > 1);
  CHECK(plan.at("length_m").get<double>() > 0);

  // The planner saw one request only (the operator's); the viewer's never reached it.
  const std::string log = planner.output();
  INFO("planner log:\n" << log);
  CHECK(std::regex_search(log, std::regex("request [0-9]+: [0-9]+ views")));
  CHECK(log.find("refused") == std::string::npos);

  // A viewer may read what the planner publishes: the latched plan.
  run({"echo", "plan", "--timeout", "30", "--json", (d / "echo.json").string()}, d / "echo_viewer.log", 60,
      as(station, "viewer"));
  CHECK(readJson(d / "echo.json").at("viewpoints").get<size_t>() == plan.at("viewpoints").size());
  CHECK(planner.running());
  CHECK(worker.output().find("ready in") != std::string::npos);  // the worker scored the plan's views
}

TEST_CASE("tools/make-security makes a whole station or refuses, naming the option and the value",
          "[dds][security]") {
  const fs::path d = workDir("security_script", 174);
  const std::string script = std::string(PLAN3D_SOURCE_DIR) + "/tools/make-security ";
  auto refused = [&](const std::string& args, const std::string& message) {
    const std::string command = script + args + " > " + (d / "refused.log").string() + " 2>&1";
    INFO(command);
    CHECK(std::system(command.c_str()) != 0);
    const std::string out = readText(d / "refused.log");
    INFO(out);
    CHECK(out.find(message) != std::string::npos);
  };
  refused((d / "a").string() + " --station a,b", "--station: 'a,b'");
  refused((d / "a").string() + " --station a/b", "--station: 'a/b'");
  refused((d / "a").string() + " --domains 0-232", "--domains: '0-232'");
  refused((d / "a").string() + " --domains 9-3", "--domains: '9-3'");
  refused((d / "a").string() + " --days 0", "--days: '0'");
  refused((d / "a").string() + " --plugin-dir /nonexistent", "--plugin-dir: '/nonexistent'");
  refused(std::string(PLAN3D_SOURCE_DIR) + "/deploy/security/keys", "is in the source tree");
  refused("'" + (d / "a,b").string() + "'", "DIR: '" + (d / "a,b").string() + "'");
  CHECK_FALSE(fs::exists(d / "a"));  // nothing made by a refused run
  CHECK_FALSE(fs::exists(d / "a,b"));
  CHECK_FALSE(fs::exists(std::string(PLAN3D_SOURCE_DIR) + "/deploy/security/keys"));

  const fs::path station = makeStation(d, "st174");
  refused(station.string(), "exists and is not empty");
  // Private keys for their owner only; no placeholder left; each certificate's subject is its grant's.
  const std::string permissions = readText(station / "permissions.xml");
  CHECK(permissions.find('@') == std::string::npos);
  CHECK(readText(station / "governance.xml").find('@') == std::string::npos);
  CHECK((fs::status(station / "private" / "ca_key.pem").permissions() & fs::perms::all) ==
        (fs::perms::owner_read | fs::perms::owner_write));
  for (const char* id :
       {"mapping", "graph", "planner", "scoring", "station", "operator", "viewer", "drone"}) {
    INFO("identity " << id);
    CHECK((fs::status(station / id / "key.pem").permissions() & fs::perms::all) ==
          (fs::perms::owner_read | fs::perms::owner_write));
    CHECK(readText(station / id / "cyclonedds.xml").find('@') == std::string::npos);
    CHECK(permissions.find("<subject_name>CN=plan3d-" + std::string(id) + ",O=st174</subject_name>") !=
          std::string::npos);
    const std::string subject = "openssl x509 -noout -subject -in " + (station / id / "cert.pem").string() +
                                " > " + (d / "subject.txt").string();
    REQUIRE(std::system(subject.c_str()) == 0);
    CHECK(readText(d / "subject.txt") == "subject=O = st174, CN = plan3d-" + std::string(id) + "\n");
    const std::string verify = "openssl verify -CAfile " + (station / "ca.pem").string() + " " +
                               (station / id / "cert.pem").string() + " > /dev/null";
    CHECK(std::system(verify.c_str()) == 0);
  }
  // The signed documents verify against the station's CA (as Cyclone checks them).
  for (const char* doc : {"governance", "permissions"}) {
    const std::string verify = "openssl smime -verify -text -in " +
                               (station / (std::string(doc) + ".p7s")).string() + " -CAfile " +
                               (station / "ca.pem").string() + " > /dev/null 2>&1";
    CHECK(std::system(verify.c_str()) == 0);
  }
}

TEST_CASE(
    "secured over ground-station.xml: planner on one host, operator and scoring worker on another (veth)",
    "[dds][processes][security][netns]") {
  const fs::path d = workDir("security_two_hosts", 175);
  const TwoHosts hosts;
  if (geteuid() != 0 || !hosts.ok()) {
    // Needs root and `ip netns` (iproute2); CTest reports exit code 77 as skipped.
    std::fprintf(stderr, "SKIPPED: cannot create network namespaces here (root and iproute2 needed)\n");
    std::exit(77);
  }
  const fs::path station = makeStation(d, "st175");
  auto config = [&](const char* identity) { return (station / identity / "cyclonedds.xml").string(); };
  // 1400-byte datagrams (ground-station.xml) with signed and encrypted submessages.
  Process planner({"serve", "planner", "--wait-workers", "1"}, d / "planner.log",
                  hosts.on(0, config("planner")));
  Process worker({"serve", "scoring"}, d / "worker.log", hosts.on(1, config("scoring")));
  run(with({"call", "plan"}, with(kCallJob, {"--wait-service", "60", "--out", (d / "called.json").string()})),
      d / "call.log", 600, hosts.on(1, config("operator")));
  const Json plan = readJson(d / "called.json");
  CHECK(plan.at("viewpoints").size() > 1);
  CHECK(worker.output().find("ready in") != std::string::npos);  // the worker on host b scored
  // A participant without security on host b finds no service on host a.
  const auto [code, out] = attempt({"call", "plan", "--scene", "builtin:house", "--wait-service", "5"},
                                   d / "call_plain.log", hosts.on(1));
  INFO(out);
  CHECK(code != 0);
  CHECK(out.find("no planning service") != std::string::npos);
  planner.stop();
  worker.stop();
}
