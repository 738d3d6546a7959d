#include "services/dds/ros_graph.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace plan3d::dds {

namespace {

constexpr size_t kNodeNameMax = 255;   // RMW_NODE_NAME_MAX_NAME_LENGTH
constexpr size_t kTopicNameMax = 247;  // RMW_TOPIC_MAX_NAME_LENGTH: 255 less 8 for prefixes
constexpr size_t kNamespaceMax = 245;  // RMW_NAMESPACE_MAX_LENGTH: the topic maximum less 2

bool alnum(char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool digit(char c) { return c >= '0' && c <= '9'; }

/// rmw_validate_full_topic_name's rules without the length limit.
bool validAbsoluteName(const std::string& s) {
  if (s.empty() || s[0] != '/' || s.back() == '/') return false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (!alnum(c) && c != '_' && c != '/') return false;
    if (c == '/' && i + 1 < s.size() && (s[i + 1] == '/' || digit(s[i + 1]))) return false;
  }
  return true;
}

/// The open RosNodes of this thread, innermost last.
thread_local std::vector<RosNode*> t_open_nodes;

}  // namespace

/// Every live RosGraph, so that a deleted entity leaves the node listing it.
struct RosGraphRegistry {
  static RosGraphRegistry& get() {
    static RosGraphRegistry r;
    return r;
  }
  void entityDeleting(dds_entity_t e) {
    if (count.load() == 0) return;
    std::lock_guard<std::mutex> lock(mutex);
    for (RosGraph* g : graphs) g->entityDeleting(e);
  }
  std::mutex mutex;
  std::vector<RosGraph*> graphs;
  std::atomic<size_t> count{0};
};

Gid gidOf(const dds_guid_t& guid) {
  static_assert(sizeof(guid.v) == 16, "a DDS GUID has 16 bytes");
  Gid g{};  // zeros after the GUID, as rmw_cyclonedds' convert_guid_to_gid()
  std::memcpy(g.data(), guid.v, sizeof(guid.v));
  return g;
}

Gid gidOf(dds_entity_t entity) {
  dds_guid_t guid;
  check(dds_get_guid(entity, &guid), "get guid");
  return gidOf(guid);
}

bool isValidRosNodeName(const std::string& name) {
  if (name.empty() || name.size() > kNodeNameMax || digit(name[0])) return false;
  return std::all_of(name.begin(), name.end(), [](char c) { return alnum(c) || c == '_'; });
}

bool isValidRosNamespace(const std::string& ns) {
  if (ns == "/") return true;
  return ns.size() <= kNamespaceMax && validAbsoluteName(ns);
}

std::string toRosNodeName(const std::string& text) {
  std::string out;
  for (char c : text) out += (alnum(c) || c == '_') ? c : '_';
  if (out.empty() || digit(out[0])) out.insert(out.begin(), '_');
  if (out.size() > kNodeNameMax) out.resize(kNodeNameMax);
  return out;
}

std::string rosTopicName(const std::string& dds_topic) {
  // rmw_cyclonedds' prefixes: rt/ topics, rq/ + Request and rr/ + Reply for services.
  for (const char* prefix : {"rt/", "rq/", "rr/"})
    if (dds_topic.rfind(prefix, 0) == 0) return "/" + dds_topic.substr(3);
  return "/" + dds_topic;
}

bool isValidRosTopicName(const std::string& name) { return name.size() <= kTopicNameMax && validAbsoluteName(name); }

// --- RosGraph ---------------------------------------------------------------------------------

namespace {
dds_entity_t createDiscoveryWriter(const Participant& p, dds_entity_t topic) {
  // rmw_cyclonedds' QoS for ros_discovery_info: reliable, transient local, keep last 1 (the
  // durability service keeps what the history keeps), no autodispose.
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  dds_qset_writer_data_lifecycle(q, false);
  const dds_entity_t w = dds_create_writer(p.get(), topic, q, nullptr);
  dds_delete_qos(q);
  return check(w, "create ros_discovery_info writer");
}
}  // namespace

RosGraph::RosGraph(const Participant& p)
    : participant_(p.get()),
      participant_gid_(gidOf(p.get())),
      topic_(p, kRosDiscoveryTopic),
      writer_(createDiscoveryWriter(p, topic_.get())) {
  auto& r = RosGraphRegistry::get();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const RosGraph* g : r.graphs)
    if (g->participant_ == participant_) throw std::logic_error("a participant has one RosGraph at most");
  r.graphs.push_back(this);
  ++r.count;
  std::lock_guard<std::mutex> own(mutex_);
  publishLocked();  // the participant, no nodes yet
}

RosGraph::~RosGraph() {
  auto& r = RosGraphRegistry::get();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.graphs.erase(std::remove(r.graphs.begin(), r.graphs.end(), this), r.graphs.end());
  --r.count;
}

std::vector<RosGraph::NodeInfo> RosGraph::nodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<NodeInfo> out;
  for (const Node& n : nodes_) {
    NodeInfo i{n.ns, n.name, {}, {}};
    for (const Endpoint& e : n.readers) i.readers.push_back(e.gid);
    for (const Endpoint& e : n.writers) i.writers.push_back(e.gid);
    out.push_back(std::move(i));
  }
  return out;
}

size_t RosGraph::published() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

uint64_t RosGraph::openNode(const std::string& ns, const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const uint64_t id = next_id_++;
  nodes_.push_back({id, ns, name, {}, {}});
  publishLocked();
  return id;
}

void RosGraph::closeNode(uint64_t id) {
  std::lock_guard<std::mutex> lock(mutex_);
  nodes_.erase(std::remove_if(nodes_.begin(), nodes_.end(), [&](const Node& n) { return n.id == id; }), nodes_.end());
  publishLocked();
}

void RosGraph::addEndpoint(uint64_t node, dds_entity_t e, bool is_reader) {
  if (dds_get_participant(e) != participant_)
    throw std::invalid_argument("an endpoint of another participant cannot join this participant's node");
  const Gid gid = gidOf(e);
  std::lock_guard<std::mutex> lock(mutex_);
  for (Node& n : nodes_) {
    if (n.id != node) continue;
    auto& list = is_reader ? n.readers : n.writers;
    for (const Endpoint& x : list)
      if (x.entity == e) return;
    list.push_back({e, gid});
    publishLocked();
    return;
  }
}

void RosGraph::entityDeleting(dds_entity_t e) {
  std::lock_guard<std::mutex> lock(mutex_);
  bool changed = false;
  for (Node& n : nodes_) {
    for (auto* list : {&n.readers, &n.writers}) {
      const auto end = std::remove_if(list->begin(), list->end(), [&](const Endpoint& x) { return x.entity == e; });
      changed |= end != list->end();
      list->erase(end, list->end());
    }
  }
  if (changed) publishLocked();
}

void RosGraph::publishLocked() {
  using Info = rmw_dds_common_msg_dds__ParticipantEntitiesInfo_;
  using NodeMsg = rmw_dds_common_msg_dds__NodeEntitiesInfo_;
  using GidMsg = rmw_dds_common_msg_dds__Gid_;
  Owned<Info> m;
  std::memcpy(m->gid_.data_, participant_gid_.data(), sizeof(m->gid_.data_));
  allocSequence<dds_sequence_rmw_dds_common_msg_dds__NodeEntitiesInfo_, NodeMsg>(m->node_entities_info_seq_,
                                                                                nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    NodeMsg& out = m->node_entities_info_seq_._buffer[i];
    // Bounded strings (string<256>) are char arrays of 257 in idlc's C; names were validated.
    std::snprintf(out.node_namespace_, sizeof(out.node_namespace_), "%s", n.ns.c_str());
    std::snprintf(out.node_name_, sizeof(out.node_name_), "%s", n.name.c_str());
    auto fill = [](dds_sequence_rmw_dds_common_msg_dds__Gid_& seq, const std::vector<Endpoint>& list) {
      allocSequence<dds_sequence_rmw_dds_common_msg_dds__Gid_, GidMsg>(seq, list.size());
      for (size_t k = 0; k < list.size(); ++k) std::memcpy(seq._buffer[k].data_, list[k].gid.data(), list[k].gid.size());
    };
    fill(out.reader_gid_seq_, n.readers);
    fill(out.writer_gid_seq_, n.writers);
  }
  // Never throws: this runs on deletion paths (destructors) too.
  const dds_return_t rc = dds_write(writer_.get(), &*m);
  if (rc < 0) {
    std::fprintf(stderr, "ros_discovery_info: write failed: %s\n", dds_strretcode(rc));
    return;
  }
  ++published_;
}

// --- RosNode ----------------------------------------------------------------------------------

RosNode::RosNode(RosGraph& graph, const std::string& name, const std::string& ns) : graph_(graph), name_(name) {
  if (!isValidRosNodeName(name))
    throw std::invalid_argument("ROS 2 node name '" + name + "': must be [A-Za-z_][A-Za-z0-9_]*, at most 255 characters");
  if (!isValidRosNamespace(ns))
    throw std::invalid_argument("ROS 2 namespace '" + ns +
                                "': must be / or /token(/token)*, tokens [A-Za-z_][A-Za-z0-9_]*");
  id_ = graph_.openNode(ns, name);
  t_open_nodes.push_back(this);
}

RosNode::~RosNode() {
  // Nodes are scopes of one thread: normally the innermost; tolerate any order.
  t_open_nodes.erase(std::remove(t_open_nodes.begin(), t_open_nodes.end(), this), t_open_nodes.end());
  graph_.closeNode(id_);
}

void RosNode::add(dds_entity_t endpoint, bool is_reader) { graph_.addEndpoint(id_, endpoint, is_reader); }

// --- hooks (dds.hpp) --------------------------------------------------------------------------

namespace detail {

void endpointCreated(dds_entity_t endpoint, bool is_reader) {
  if (t_open_nodes.empty()) return;
  RosNode* node = t_open_nodes.back();
  // Only endpoints of the node's own participant (a test may run several on one thread).
  if (dds_get_participant(endpoint) != node->graph().participant()) return;
  node->add(endpoint, is_reader);
}

void entityDeleting(dds_entity_t entity) noexcept { RosGraphRegistry::get().entityDeleting(entity); }

}  // namespace detail

}  // namespace plan3d::dds
