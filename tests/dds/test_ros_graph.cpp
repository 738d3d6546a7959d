// plan3d's services seen by ROS 2 as nodes: the ros_discovery_info samples name the nodes, and
// their gids are those of the real endpoints, as ROS 2 finds them in the builtin
// DCPSPublication / DCPSSubscription topics (rmw_dds_common's graph cache joins the two on the
// gid: the endpoint's GUID, then 8 zeros). Checked in one process with `plan3d up`'s layout (several
// services on one participant, each constructed on its own thread) and across processes with a
// real `plan3d serve scoring`.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "services/dds/ros_graph.hpp"
#include "services/dds/types.hpp"
#include "services/mapping.hpp"
#include "services/planner.hpp"
#include "services/scoring.hpp"
#include "services/status.hpp"

using namespace plan3d;
using namespace std::chrono_literals;
using dds::Gid;

namespace {

constexpr dds_domainid_t kDomain = 151;         // distinct from the other DDS tests
constexpr dds_domainid_t kProcessDomain = 152;  // the cross-process case
using Info = rmw_dds_common_msg_dds__ParticipantEntitiesInfo_;

Gid gidOf(const rmw_dds_common_msg_dds__Gid_& g) {
  Gid out;
  std::memcpy(out.data(), g.data_, out.size());
  return out;
}

struct NodeSeen {
  std::string ns, name;
  std::set<Gid> readers, writers;
};
struct InfoSeen {
  bool seen = false;
  std::vector<NodeSeen> nodes;
};

/// What a ROS 2 process learns: ros_discovery_info samples (per participant gid, the newest) and
/// the builtin endpoints (gid -> topic, per participant gid).
class Observer {
 public:
  explicit Observer(dds_domainid_t domain)
      : p_(domain),
        topic_(p_, dds::kRosDiscoveryTopic),
        // As rmw_cyclonedds' own reader: reliable, transient local; deep enough for several writers.
        infos_(p_, topic_, dds::Qos(dds::Profile::kLatched).history(100)),
        pubs_(dds::check(dds_create_reader(p_.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr), "pubs")),
        subs_(dds::check(dds_create_reader(p_.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr), "subs")),
        parts_(dds::check(dds_create_reader(p_.get(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr), "parts")) {}

  /// Takes the pending ros_discovery_info samples.
  void poll() {
    infos_.take([&](const Info& m, const dds_sample_info_t&) {
      InfoSeen& s = latest_[gidOf(m.gid_)];
      s.seen = true;
      s.nodes.clear();
      for (uint32_t i = 0; i < m.node_entities_info_seq_._length; ++i) {
        const auto& n = m.node_entities_info_seq_._buffer[i];
        NodeSeen ns{n.node_namespace_, n.node_name_, {}, {}};
        for (uint32_t k = 0; k < n.reader_gid_seq_._length; ++k) ns.readers.insert(gidOf(n.reader_gid_seq_._buffer[k]));
        for (uint32_t k = 0; k < n.writer_gid_seq_._length; ++k) ns.writers.insert(gidOf(n.writer_gid_seq_._buffer[k]));
        s.nodes.push_back(std::move(ns));
      }
    });
  }
  const std::map<Gid, InfoSeen>& infos() const { return latest_; }

  /// The alive endpoints of participant `participant` (gid -> topic), as DCPSPublication
  /// (writers) or DCPSSubscription (readers) show them: keyed by their GUID, as rmw does.
  std::map<Gid, std::string> endpoints(const Gid& participant, bool readers) const {
    std::map<Gid, std::string> out;
    const dds_entity_t r = readers ? subs_.get() : pubs_.get();
    void* buf[512] = {nullptr};
    dds_sample_info_t info[512];
    const dds_return_t n = dds_read(r, buf, info, 512, 512);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data || info[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(buf[i]);
      if (dds::gidOf(ep->participant_key) == participant) out[dds::gidOf(ep->key)] = ep->topic_name;
    }
    if (n > 0) dds_return_loan(r, buf, n);
    return out;
  }

  /// The USER_DATA of participant `participant` as DCPSParticipant shows it.
  std::string participantUserData(const Gid& participant) const {
    std::string out;
    void* buf[64] = {nullptr};
    dds_sample_info_t info[64];
    const dds_return_t n = dds_read(parts_.get(), buf, info, 64, 64);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* pp = static_cast<const dds_builtintopic_participant_t*>(buf[i]);
      void* ud = nullptr;
      size_t size = 0;
      if (dds::gidOf(pp->key) == participant && dds_qget_userdata(pp->qos, &ud, &size)) {
        out.assign(static_cast<const char*>(ud), size);
        dds_free(ud);
      }
    }
    if (n > 0) dds_return_loan(parts_.get(), buf, n);
    return out;
  }

  /// Polls until pred() holds or the timeout; waits on DDS data between tries.
  bool waitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      poll();
      if (pred()) return true;
      if (std::chrono::steady_clock::now() > deadline) return false;
      // New discovery info or builtin endpoint data, whichever comes first.
      infos_.waitForData(50ms);
    }
  }

 private:
  dds::Participant p_;
  dds::Topic<Info> topic_;
  dds::Reader<Info> infos_;
  dds::Entity pubs_, subs_, parts_;
  std::map<Gid, InfoSeen> latest_;
};

/// A service built on its own thread inside a RosNode (as `plan3d up` does), kept until stop().
class NodeThread {
 public:
  NodeThread(dds::RosGraph& graph, std::string node, std::function<std::shared_ptr<void>()> make)
      : thread_([this, &graph, node, make] {
          const dds::RosNode n(graph, node);
          std::shared_ptr<void> service = make();
          std::unique_lock<std::mutex> lock(mutex_);
          built_ = true;
          cv_.notify_all();
          cv_.wait(lock, [&] { return stop_; });
          service.reset();  // its endpoints leave the node, then the node leaves the graph
        }) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return built_; });
  }
  ~NodeThread() { stop(); }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool built_ = false, stop_ = false;
  std::thread thread_;
};

template <class S, class... Args>
std::function<std::shared_ptr<void>()> service(const dds::Participant& p, const std::string& name, Args... args) {
  struct Held {
    services::StatusPublisher status;
    S service;
    Held(const dds::Participant& p, const std::string& name, Args... a) : status(p, name), service(p, status, a...) {}
  };
  return [&p, name, args...] { return std::static_pointer_cast<void>(std::make_shared<Held>(p, name, args...)); };
}

std::set<std::string> topicsOf(const std::set<Gid>& gids, const std::map<Gid, std::string>& endpoints) {
  std::set<std::string> out;
  for (const Gid& g : gids) out.insert(endpoints.count(g) ? endpoints.at(g) : "<not an endpoint>");
  return out;
}

const NodeSeen* findNode(const InfoSeen& info, const std::string& name) {
  for (const NodeSeen& n : info.nodes)
    if (n.name == name) return &n;
  return nullptr;
}

}  // namespace

TEST_CASE("ros_discovery_info lists each service's node with the gids of its real endpoints", "[dds][ros]") {
  const dds::Participant p(kDomain);
  dds::RosGraph graph(p);
  const Gid pgid = dds::gidOf(p.get());
  // The GID rule: the 16-byte GUID, then 8 zero bytes.
  dds_guid_t guid;
  REQUIRE(dds_get_guid(p.get(), &guid) == DDS_RETCODE_OK);
  CHECK(std::equal(guid.v, guid.v + 16, pgid.begin()));
  CHECK(std::all_of(pgid.begin() + 16, pgid.end(), [](uint8_t b) { return b == 0; }));

  // `plan3d up`'s layout, with a scoring worker as well: one participant, each service built on
  // its own thread (the planner with distributed scoring: its status monitor and coordinator are
  // its endpoints too).
  auto mapping = std::make_unique<NodeThread>(graph, "mapping",
                                              service<services::MappingService>(p, "mapping", services::MappingOptions()));
  auto planner = std::make_unique<NodeThread>(graph, "planner", service<services::PlannerService>(p, "planner", services::PlannerOptions()));
  const std::string scoring_name = dds::toRosNodeName(services::instanceName("scoring"));
  auto scoring = std::make_unique<NodeThread>(graph, scoring_name, service<services::ScoringWorker>(p, "scoring", size_t(0)));

  Observer ros(kDomain);
  // Everything the sample lists is discovered, and everything discovered is listed (but the
  // ros_discovery_info writer, which rmw_cyclonedds puts in no node either).
  auto consistent = [&](size_t nodes) {
    if (!ros.infos().count(pgid)) return false;
    const InfoSeen& info = ros.infos().at(pgid);
    if (info.nodes.size() != nodes) return false;
    const auto readers = ros.endpoints(pgid, true), writers = ros.endpoints(pgid, false);
    size_t listed_readers = 0, listed_writers = 0;
    for (const NodeSeen& n : info.nodes) {
      for (const Gid& g : n.readers) listed_readers += readers.count(g);
      for (const Gid& g : n.writers) listed_writers += writers.count(g);
    }
    return listed_readers == readers.size() && listed_writers + 1 == writers.size();
  };
  REQUIRE(ros.waitUntil([&] { return consistent(3); }, 20s));

  const InfoSeen& info = ros.infos().at(pgid);
  const auto readers = ros.endpoints(pgid, true), writers = ros.endpoints(pgid, false);
  std::set<Gid> all;
  for (const NodeSeen& n : info.nodes) {
    INFO(n.name);
    CHECK(n.ns == "/plan3d");
    CHECK(dds::isValidRosNodeName(n.name));
    for (const Gid& g : n.readers) {
      CHECK(readers.count(g) == 1);  // a reader's gid is its DCPSSubscription key
      CHECK(all.insert(g).second);   // in one node only
    }
    for (const Gid& g : n.writers) {
      CHECK(writers.count(g) == 1);  // a writer's gid is its DCPSPublication key
      CHECK(all.insert(g).second);
      CHECK(writers.at(g) != dds::kRosDiscoveryTopic);
    }
  }
  // The node's endpoints are its service's own: each thread's endpoints went to its node only.
  const NodeSeen* m = findNode(info, "mapping");
  const NodeSeen* pl = findNode(info, "planner");
  const NodeSeen* sc = findNode(info, scoring_name);
  REQUIRE(m);
  REQUIRE(pl);
  REQUIRE(sc);
  CHECK(topicsOf(m->readers, readers) ==
        std::set<std::string>{"rt/plan3d/depth/image", "rt/plan3d/depth/camera_info", "rt/plan3d/depth/pose",
                              "rt/plan3d/points", "rt/plan3d/points/origin"});
  CHECK(topicsOf(m->writers, writers) ==
        std::set<std::string>{"rt/plan3d/octomap", "rt/plan3d/octomap/sequence", "rt/plan3d/occupancy_updates",
                              "rt/plan3d/status"});
  // The planner follows the live map (its map sync's readers are its own).
  CHECK(topicsOf(pl->readers, readers) ==
        std::set<std::string>{"rq/plan3d/planRequest", "rt/plan3d/cancel", "rt/plan3d/status", "rt/plan3d/scoring/results",
                              "rt/plan3d/octomap", "rt/plan3d/octomap/sequence", "rt/plan3d/occupancy_updates",
                              "rt/plan3d/depth/pose", "rt/plan3d/points/origin", "rt/plan3d/graph",
                              "rr/plan3d/graphReply"});
  CHECK(topicsOf(pl->writers, writers) ==
        std::set<std::string>{"rr/plan3d/planReply", "rt/plan3d/progress", "rt/plan3d/plan", "rt/plan3d/path",
                              "rt/plan3d/geo_path", "rq/plan3d/graphRequest",
                              "rt/plan3d/plan_markers", "rt/plan3d/status", "rt/plan3d/scoring/jobs",
                              "rt/plan3d/scoring/tasks"});
  CHECK(topicsOf(sc->readers, readers) == std::set<std::string>{"rt/plan3d/scoring/jobs", "rt/plan3d/scoring/tasks"});
  CHECK(topicsOf(sc->writers, writers) == std::set<std::string>{"rt/plan3d/scoring/results", "rt/plan3d/status"});
  CHECK(pl->writers.size() == 10);  // one status writer per service, each in its own node
  CHECK(m->writers.size() == 4);

  // The writer's own view is the published one.
  const auto local = graph.nodes();
  REQUIRE(local.size() == 3);
  for (const auto& n : local) {
    const NodeSeen* seen = findNode(info, n.name);
    REQUIRE(seen);
    CHECK(std::set<Gid>(n.readers.begin(), n.readers.end()) == seen->readers);
    CHECK(std::set<Gid>(n.writers.begin(), n.writers.end()) == seen->writers);
  }

  SECTION("a service that stops leaves the graph, and the sample is republished without it") {
    const std::set<Gid> gone_readers = sc->readers, gone_writers = sc->writers;
    scoring.reset();
    REQUIRE(ros.waitUntil([&] { return consistent(2); }, 20s));
    const InfoSeen& after = ros.infos().at(pgid);
    CHECK(findNode(after, scoring_name) == nullptr);
    CHECK(findNode(after, "mapping") != nullptr);
    for (const NodeSeen& n : after.nodes) {
      for (const Gid& g : gone_readers) CHECK(n.readers.count(g) == 0);
      for (const Gid& g : gone_writers) CHECK(n.writers.count(g) == 0);
    }
  }
  SECTION("an endpoint made on another thread stays out of a node, unless added") {
    const size_t before = graph.published();
    const dds::Topic<plan3d_msgs_msg_dds__Cancel_> t(p, dds::topics::kCancel);
    const dds::Writer<plan3d_msgs_msg_dds__Cancel_> stray(p, t, dds::Qos());
    CHECK(graph.published() == before);
    for (const auto& n : graph.nodes())
      CHECK(std::find(n.writers.begin(), n.writers.end(), dds::gidOf(stray.get())) == n.writers.end());
  }
}

TEST_CASE("RosNode scopes: nested, per thread, per participant, and names checked", "[dds][ros]") {
  const dds::Participant p(kDomain), other(kDomain);
  dds::RosGraph graph(p);
  CHECK_THROWS_AS(dds::RosGraph(p), std::logic_error);  // one per participant
  CHECK_THROWS_AS(dds::RosNode(graph, "9lives"), std::invalid_argument);
  CHECK_THROWS_AS(dds::RosNode(graph, "map-ping"), std::invalid_argument);
  CHECK_THROWS_AS(dds::RosNode(graph, "mapping", "plan3d"), std::invalid_argument);
  CHECK_THROWS_AS(dds::RosNode(graph, "mapping", "/plan3d/"), std::invalid_argument);
  CHECK(graph.nodes().empty());

  const dds::Topic<plan3d_msgs_msg_dds__Cancel_> t(p, dds::topics::kCancel);
  const dds::Topic<plan3d_msgs_msg_dds__Cancel_> t_other(other, dds::topics::kCancel);
  {
    const dds::RosNode outer(graph, "outer");
    const dds::Reader<plan3d_msgs_msg_dds__Cancel_> r(p, t, dds::Qos());
    {
      const dds::RosNode inner(graph, "inner", "/plan3d/sub");
      const dds::Writer<plan3d_msgs_msg_dds__Cancel_> w(p, t, dds::Qos());
      const dds::Writer<plan3d_msgs_msg_dds__Cancel_> elsewhere(other, t_other, dds::Qos());  // other participant
      const auto nodes = graph.nodes();
      REQUIRE(nodes.size() == 2);
      CHECK(nodes[0].name == "outer");
      CHECK(nodes[0].readers == std::vector<Gid>{dds::gidOf(r.get())});
      CHECK(nodes[0].writers.empty());
      CHECK(nodes[1].ns == "/plan3d/sub");
      CHECK(nodes[1].writers == std::vector<Gid>{dds::gidOf(w.get())});
    }
    // The inner node and its writer are gone; the outer node goes on collecting.
    const dds::Writer<plan3d_msgs_msg_dds__Cancel_> w2(p, t, dds::Qos());
    const auto nodes = graph.nodes();
    REQUIRE(nodes.size() == 1);
    CHECK(nodes[0].writers == std::vector<Gid>{dds::gidOf(w2.get())});
  }
  CHECK(graph.nodes().empty());
}

namespace {

/// `plan3d serve scoring` on its own domain; SIGTERM at the end of the scope.
class ScoringProcess {
 public:
  ScoringProcess() {
    pid_ = fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      setenv("ROS_DOMAIN_ID", std::to_string(kProcessDomain).c_str(), 1);
      const std::string bin = std::string(PLAN3D_BINARY_DIR) + "/bin/plan3d";
      execl(bin.c_str(), bin.c_str(), "serve", "scoring", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~ScoringProcess() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }

 private:
  pid_t pid_;
};

}  // namespace

TEST_CASE("a plan3d process is seen as a ROS 2 node by another process (gids of its endpoints)", "[dds][ros]") {
  Observer ros(kProcessDomain);
  const ScoringProcess worker;
  Gid pgid{};
  const NodeSeen* node = nullptr;
  REQUIRE(ros.waitUntil(
      [&] {
        for (const auto& [gid, info] : ros.infos()) {
          if (info.nodes.size() != 1 || info.nodes[0].name.rfind("scoring_", 0) != 0) continue;
          const auto readers = ros.endpoints(gid, true), writers = ros.endpoints(gid, false);
          if (readers.size() != 2 || writers.size() != 3) continue;  // not all discovered yet
          pgid = gid;
          node = &info.nodes[0];
          return true;
        }
        return false;
      },
      30s));
  const auto readers = ros.endpoints(pgid, true), writers = ros.endpoints(pgid, false);
  CHECK(node->ns == "/plan3d");
  CHECK(topicsOf(node->readers, readers) == std::set<std::string>{"rt/plan3d/scoring/jobs", "rt/plan3d/scoring/tasks"});
  CHECK(topicsOf(node->writers, writers) == std::set<std::string>{"rt/plan3d/scoring/results", "rt/plan3d/status"});
  std::set<std::string> all_writer_topics;
  for (const auto& [g, topic] : writers) all_writer_topics.insert(topic);
  CHECK(all_writer_topics.count(dds::kRosDiscoveryTopic) == 1);
  // As an rmw_cyclonedds participant: the enclave in its user data.
  CHECK(ros.participantUserData(pgid) == "enclave=/;");
}
