#pragma once
/// Seen by ROS 2 as nodes: the ros_discovery_info topic, as rmw_cyclonedds (Humble) publishes it.
///
/// ROS 2 tools learn the DDS endpoints from the builtin DCPSPublication/DCPSSubscription topics,
/// but which *node* owns them only from `ros_discovery_info`
/// (rmw_dds_common/msg/ParticipantEntitiesInfo): one sample per participant, its gid and one
/// NodeEntitiesInfo per node with the gids of that node's readers and writers. Without it
/// `ros2 node list` shows nothing and `ros2 topic info -v` says `_CREATED_BY_BARE_DDS_APP_`.
///
/// RosGraph is that writer for one participant; RosNode is one node of it. A node lists the
/// readers and writers (dds::Reader, dds::Writer, so also the endpoints of ServiceServer and
/// ServiceClient) created *on the thread that opened it* while it is that thread's innermost open
/// node, plus any given to add(). So a service constructed inside a RosNode's scope is listed
/// without knowing about ROS, and `plan3d up`'s services, each constructed on its own thread,
/// each get theirs on the one shared participant. A deleted endpoint leaves its node; every change
/// republishes the whole sample (reliable, transient local, keep last 1, as rmw_cyclonedds).
///
/// A gid is the entity's 16-byte DDS GUID (dds_get_guid) followed by 8 zero bytes: Humble's
/// rmw_gid_t has 24 bytes of storage and rmw_cyclonedds' convert_guid_to_gid() zeroes it and
/// copies the GUID in (rmw_cyclonedds_cpp/src/rmw_node.cpp). It equals the key of the
/// endpoint's DCPSPublication/DCPSSubscription sample, which is how ROS 2 joins the two.

#include <array>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "rmw_dds_common.h"
#include "services/dds/dds.hpp"

namespace plan3d::dds {

PLAN3D_DDS_TYPE(rmw_dds_common_msg_dds__ParticipantEntitiesInfo_);

/// The DDS topic (no rt/ prefix: rmw creates it with avoid_ros_namespace_conventions) and type.
constexpr const char* kRosDiscoveryTopic = "ros_discovery_info";
/// The namespace of plan3d's nodes.
constexpr const char* kRosNamespace = "/plan3d";

using Gid = std::array<uint8_t, 24>;
/// An entity's ROS 2 (Humble) gid: its DDS GUID, then zeros.
Gid gidOf(const dds_guid_t& guid);
Gid gidOf(dds_entity_t entity);

/// ROS 2's naming rules, as rmw_validate_node_name / rmw_validate_namespace check them:
/// a node name is [A-Za-z_][A-Za-z0-9_]*, at most 255 characters; a namespace is "/" or
/// "/tok/tok..." with each token [A-Za-z_][A-Za-z0-9_]* (no empty token, no trailing "/"),
/// at most 245 characters (so that node name and namespace fit into a fully qualified name).
bool isValidRosNodeName(const std::string& name);
bool isValidRosNamespace(const std::string& ns);
/// A valid node name made from any text: other characters become '_', a leading digit gets a
/// '_' in front, an empty text is "_", and it is cut at 255 characters.
std::string toRosNodeName(const std::string& text);
/// The ROS 2 topic name of a plan3d DDS topic name (rt/plan3d/x -> /plan3d/x; a service
/// name plan3d/plan -> /plan3d/plan), and whether a ROS 2 topic name is valid (absolute form:
/// "/" then tokens of [A-Za-z0-9_], none starting with a digit, no empty token, no trailing "/").
std::string rosTopicName(const std::string& dds_topic);
bool isValidRosTopicName(const std::string& name);

class RosNode;

/// The ros_discovery_info writer of one participant (at most one RosGraph per participant).
/// Thread safe. Destroy it before the participant; endpoints may outlive it (they then leave no
/// trace: the participant's disappearance tells ROS 2 the rest).
class RosGraph {
 public:
  explicit RosGraph(const Participant& p);
  ~RosGraph();
  RosGraph(const RosGraph&) = delete;
  RosGraph& operator=(const RosGraph&) = delete;

  struct NodeInfo {
    std::string ns, name;
    std::vector<Gid> readers, writers;
  };
  /// What the last published sample says (nodes in the order they were opened).
  std::vector<NodeInfo> nodes() const;
  Gid participantGid() const { return participant_gid_; }
  dds_entity_t participant() const { return participant_; }
  /// The ros_discovery_info writer itself (in no node, as in rmw_cyclonedds).
  dds_entity_t writer() const { return writer_.get(); }
  /// Samples published so far (one per change).
  size_t published() const;

 private:
  friend class RosNode;
  friend struct RosGraphRegistry;
  struct Endpoint {
    dds_entity_t entity;
    Gid gid;
  };
  struct Node {
    uint64_t id;
    std::string ns, name;
    std::vector<Endpoint> readers, writers;
  };
  uint64_t openNode(const std::string& ns, const std::string& name);
  void closeNode(uint64_t id);
  void addEndpoint(uint64_t node, dds_entity_t e, bool is_reader);
  /// Before an entity is deleted (dds.hpp's hook): drops it if it is listed.
  void entityDeleting(dds_entity_t e);
  void publishLocked();

  dds_entity_t participant_;
  Gid participant_gid_;
  Topic<rmw_dds_common_msg_dds__ParticipantEntitiesInfo_> topic_;
  Entity writer_;
  mutable std::mutex mutex_;
  std::vector<Node> nodes_;
  uint64_t next_id_ = 1;
  size_t published_ = 0;
};

/// One ROS 2 node of a RosGraph, for its lifetime. Open and close it on the same thread (it is a
/// scope: readers and writers created on that thread meanwhile join it).
class RosNode {
 public:
  /// Throws std::invalid_argument if name or namespace break ROS 2's naming rules.
  RosNode(RosGraph& graph, const std::string& name, const std::string& ns = kRosNamespace);
  ~RosNode();
  RosNode(const RosNode&) = delete;
  RosNode& operator=(const RosNode&) = delete;
  /// Lists an endpoint (reader or writer of the graph's participant) made elsewhere.
  void add(dds_entity_t endpoint, bool is_reader);
  const std::string& name() const { return name_; }
  RosGraph& graph() const { return graph_; }
  uint64_t id() const { return id_; }

 private:
  RosGraph& graph_;
  std::string name_;
  uint64_t id_;
};

}  // namespace plan3d::dds
