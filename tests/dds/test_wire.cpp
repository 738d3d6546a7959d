// Byte-level checks of the ROS 2 layouts: what our idlc types put on the wire must equal what
// rmw_cyclonedds writes for the same message (../shared/ROS2_WIRE.md): the XCDR1 encapsulation
// 00 01 00 00 (CDR, little endian), then the members in order, each aligned to its own size (at
// most 8) counted from the start of the payload; strings as uint32 length (with the NUL) + bytes +
// NUL; sequences as uint32 count + elements; service messages start with uint64 guid, int64 seq.
//
// The expected bytes are built by hand by CdrBytes below (an independent writer of those rules),
// never by Cyclone; the sample's bytes come from Cyclone's own serializer (dds_takecdr).
#include <dds/ddsi/ddsi_serdata.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "geo/enu.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/ros_graph.hpp"
#include "services/dds/types.hpp"

using namespace plan3d;
using namespace plan3d::dds;

namespace {

constexpr dds_domainid_t kDomain = 41;  // in-process only; distinct from the other DDS tests

/// ROS 2's CDR as rmw_cyclonedds writes it (little-endian host).
class CdrBytes {
 public:
  CdrBytes() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  template <typename T>
  CdrBytes& put(T v) {
    align(sizeof(T) > 8 ? 8 : sizeof(T));
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  CdrBytes& str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  /// A fixed array of octets (no count, alignment 1), e.g. rmw_dds_common's Gid data[24].
  CdrBytes& array(const uint8_t* o, size_t n) {
    bytes_.insert(bytes_.end(), o, o + n);
    return *this;
  }
  CdrBytes& octets(const std::vector<uint8_t>& o) {
    put<uint32_t>(static_cast<uint32_t>(o.size()));
    bytes_.insert(bytes_.end(), o.begin(), o.end());
    return *this;
  }
  CdrBytes& time(int32_t sec, uint32_t nsec) { return put(sec).put(nsec); }
  CdrBytes& header(int32_t sec, uint32_t nsec, const std::string& frame) { return time(sec, nsec).str(frame); }
  CdrBytes& point(double x, double y, double z) { return put(x).put(y).put(z); }
  CdrBytes& region(uint8_t kind, const Vec3& mn, const Vec3& mx, const std::vector<double>& xy, double z0, double z1) {
    put(kind).point(mn.x(), mn.y(), mn.z()).point(mx.x(), mx.y(), mx.z());
    put<uint32_t>(static_cast<uint32_t>(xy.size()));
    for (double v : xy) put(v);
    return put(z0).put(z1);
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  void align(size_t a) {
    while ((bytes_.size() - 4) % a) bytes_.push_back(0);
  }
  std::vector<uint8_t> bytes_;
};

std::string hex(const std::vector<uint8_t>& b) {
  std::string s;
  char buf[4];
  for (size_t i = 0; i < b.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%02x", b[i]);
    s += buf;
    s += (i % 16 == 15) ? '\n' : ' ';
  }
  return s;
}

/// Cyclone's serialization of `sample` (through a writer and a local reader), and the sertype.
template <typename T>
std::vector<uint8_t> serialize(const Participant& p, const T& sample, const std::string& topic,
                               std::vector<uint8_t>* reparsed_out = nullptr, T* decoded = nullptr) {
  const Topic<T> t(p, topic);
  const Writer<T> w(p, t, Qos());
  const Reader<T> r(p, t, Qos());
  w.write(sample);
  REQUIRE(r.waitForData(std::chrono::seconds(5)));
  ddsi_serdata* d[1] = {nullptr};
  dds_sample_info_t info[1];
  REQUIRE(dds_takecdr(r.get(), d, 1, info, DDS_ANY_STATE) == 1);
  std::vector<uint8_t> bytes(ddsi_serdata_size(d[0]));
  ddsi_serdata_to_ser(d[0], 0, bytes.size(), bytes.data());
  if (reparsed_out && decoded) {
    // The other direction: bytes as rmw writes them, read into our C type.
    ddsrt_iovec_t iov;
    iov.iov_base = reparsed_out->data();
    iov.iov_len = static_cast<ddsrt_iov_len_t>(reparsed_out->size());
    ddsi_serdata* in = ddsi_serdata_from_ser_iov(d[0]->type, SDK_DATA, 1, &iov, reparsed_out->size());
    REQUIRE(in != nullptr);
    REQUIRE(ddsi_serdata_to_sample(in, decoded, nullptr, nullptr));
    ddsi_serdata_unref(in);
  }
  ddsi_serdata_unref(d[0]);
  return bytes;
}

/// Cyclone pads the serialized size to a multiple of 4 (and says so in the encapsulation options'
/// low bits); rmw readers ignore the options and the padding. Compare the payload proper.
void requireSameWire(const std::vector<uint8_t>& cyclone, const std::vector<uint8_t>& expected) {
  INFO("cyclone:\n" << hex(cyclone) << "\nexpected (rmw layout):\n" << hex(expected));
  REQUIRE(cyclone.size() >= expected.size());
  REQUIRE(cyclone.size() - expected.size() < 4);
  REQUIRE(cyclone[0] == 0x00);
  REQUIRE(cyclone[1] == 0x01);  // CDR_LE, XCDR1: what ROS 2 endpoints use
  const size_t pad = cyclone[3] & 0x3;
  REQUIRE(pad == cyclone.size() - expected.size());
  REQUIRE(std::equal(expected.begin() + 4, expected.end(), cyclone.begin() + 4));
  for (size_t i = expected.size(); i < cyclone.size(); ++i) REQUIRE(cyclone[i] == 0);
}

}  // namespace

TEST_CASE("geometry_msgs/PoseStamped has the rmw_cyclonedds byte layout", "[dds][wire]") {
  const Participant p(kDomain);
  Owned<geometry_msgs_msg_dds__PoseStamped_> s;
  s->header_.stamp_.sec_ = 1700000000;
  s->header_.stamp_.nanosec_ = 123456789;
  s->header_.frame_id_ = dupString("map");
  s->pose_.position_ = {1.5, -2.25, 30.0};
  s->pose_.orientation_ = {0.0, 0.0, 0.38268343236508984, 0.9238795325112867};
  CdrBytes e;
  e.header(1700000000, 123456789, "map").point(1.5, -2.25, 30.0);
  e.put(0.0).put(0.0).put(0.38268343236508984).put(0.9238795325112867);
  // The header is 4 + 4 + (4 + 4) = 16 bytes, so the first double starts at payload offset 16.
  REQUIRE(e.bytes().size() == 4 + 16 + 7 * 8);
  std::vector<uint8_t> rmw = e.bytes();
  Owned<geometry_msgs_msg_dds__PoseStamped_> decoded;
  requireSameWire(serialize(p, *s, "rt/wire/pose", &rmw, &*decoded), e.bytes());
  CHECK(decoded->header_.stamp_.sec_ == 1700000000);
  CHECK(std::string(decoded->header_.frame_id_) == "map");
  CHECK(decoded->pose_.position_.y_ == -2.25);
  CHECK(decoded->pose_.orientation_.w_ == 0.9238795325112867);

  SECTION("a frame id whose length makes the doubles need padding") {
    Owned<geometry_msgs_msg_dds__PoseStamped_> s2;
    s2->header_.frame_id_ = dupString("world");  // 4 + 6 bytes: pad to 8
    s2->pose_.position_.x_ = 7;
    CdrBytes e2;
    e2.header(0, 0, "world").point(7, 0, 0).put(0.0).put(0.0).put(0.0).put(0.0);
    REQUIRE(e2.bytes().size() == 4 + 24 + 7 * 8);
    requireSameWire(serialize(p, *s2, "rt/wire/pose2"), e2.bytes());
  }
}

TEST_CASE("octomap_msgs/Octomap of a real map has the rmw_cyclonedds byte layout", "[dds][wire]") {
  // rt/plan3d/octomap carries OctoMap's full form (binary_ = false): see the semantics test below.
  const Participant p(kDomain);
  MapParams params;
  OccupancyMap map(params);
  ScanPoints scan;
  scan.origins_m = {Eigen::Vector3f(0, 0, 5)};
  for (int i = 0; i < 50; ++i) scan.points_m.emplace_back(0.1f * i, 1.0f, 0.0f);
  map.integrate(scan);
  Owned<octomap_msgs_msg_dds__Octomap_> m;
  toMsg(map, &*m);
  const std::string data = toString(m->data_);
  REQUIRE(data.size() > 10);
  REQUIRE(!m->binary_);
  CdrBytes e;
  e.header(m->header_.stamp_.sec_, m->header_.stamp_.nanosec_, str(m->header_.frame_id_));
  e.put<uint8_t>(0).str(str(m->id_)).put(m->resolution_);
  e.octets(std::vector<uint8_t>(data.begin(), data.end()));
  CHECK(str(m->id_) == "OcTree");  // what octomap_msgs' fullMapToMsg writes for an OcTree, so RViz reads it
  CHECK(str(m->header_.frame_id_) == "world");
  std::vector<uint8_t> rmw = e.bytes();
  Owned<octomap_msgs_msg_dds__Octomap_> decoded;
  requireSameWire(serialize(p, *m, "rt/wire/octomap", &rmw, &*decoded), e.bytes());
  // The bytes ROS writes decode into the same map.
  const OccupancyMap back = fromMsg(*decoded, params);
  CHECK(back.tree().getNumLeafNodes() == map.tree().getNumLeafNodes());
  CHECK(back.tree().size() == map.tree().size());
  // And every voxel in the planner's state: the log-odds came back exactly.
  size_t leaves = 0, differ = 0;
  for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it, ++leaves)
    differ += back.state(it.getKey()) != map.state(it.getKey());
  CHECK(leaves > 10);
  CHECK(differ == 0);
}

namespace {

/// What a ROS 2 consumer (RViz's octomap display, octomap_server's tools) does with the message:
/// octomap_msgs::msgToMap, i.e. binaryMsgToMap (an OcTree with OctoMap's defaults, readBinaryData)
/// for binary maps, fullMsgToMap (AbstractOcTree::createTree(id, resolution), readData) otherwise.
std::unique_ptr<octomap::OcTree> rosMsgToMap(const octomap_msgs_msg_dds__Octomap_& m) {
  std::stringstream data(toString(m.data_));
  if (m.binary_) {
    auto tree = std::make_unique<octomap::OcTree>(m.resolution_);
    if (m.data_._length) tree->readBinaryData(data);
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::createTree(str(m.id_), m.resolution_));
  REQUIRE(tree);
  if (m.data_._length) tree->readData(data);
  auto* oc = dynamic_cast<octomap::OcTree*>(tree.get());
  REQUIRE(oc);
  tree.release();
  return std::unique_ptr<octomap::OcTree>(oc);
}

enum class RosState { kUnknown, kFree, kOccupied };
RosState rosState(const octomap::OcTree& t, const octomap::point3d& p) {
  const octomap::OcTreeNode* n = t.search(p);
  if (!n) return RosState::kUnknown;
  return t.isNodeOccupied(n) ? RosState::kOccupied : RosState::kFree;
}

}  // namespace

TEST_CASE("the published octomap reads as ROS assumes (OctoMap's 0.5 threshold) and as the planner's states in plan3d",
          "[dds][wire]") {
  MapParams params;  // the planner's: a voxel below 0.25 is free
  REQUIRE(params.free_below == 0.25);
  OccupancyMap map(params);
  const octomap::point3d at_030(1.1f, 0.1f, 0.1f), at_085(3.1f, 0.1f, 0.1f), at_015(5.1f, 0.1f, 0.1f),
      unseen(7.1f, 0.1f, 0.1f);
  map.tree().setNodeValue(at_030, octomap::logodds(0.30));  // seen once or twice: not free for the planner
  map.tree().setNodeValue(at_085, octomap::logodds(0.85));
  map.tree().setNodeValue(at_015, octomap::logodds(0.15));
  const auto state = [](const OccupancyMap& m, const octomap::point3d& p) {
    return m.state(Vec3(p.x(), p.y(), p.z()));
  };
  REQUIRE(state(map, at_030) == VoxelState::kOccupied);

  Owned<octomap_msgs_msg_dds__Octomap_> m;
  toMsg(map, &*m);
  CHECK(!m->binary_);
  CHECK(str(m->id_) == "OcTree");

  // A ROS consumer: OctoMap's default threshold 0.5, so the 0.3 voxel is free.
  const auto ros = rosMsgToMap(*m);
  CHECK(ros->getOccupancyThres() == Approx(0.5));
  CHECK(rosState(*ros, at_030) == RosState::kFree);
  CHECK(rosState(*ros, at_085) == RosState::kOccupied);
  CHECK(rosState(*ros, at_015) == RosState::kFree);
  CHECK(rosState(*ros, unseen) == RosState::kUnknown);
  CHECK(ros->search(at_030)->getOccupancy() == Approx(0.30).epsilon(1e-6));  // the probability itself
  // Our writer writes exactly what OctoMap's OcTree::writeData writes for that tree.
  std::ostringstream rewritten;
  ros->writeData(rewritten);
  CHECK(rewritten.str() == toString(m->data_));

  // plan3d's own reader (graph service, map sync) gets the planner's states back.
  const OccupancyMap back = fromMsg(*m, MapParams());
  CHECK(state(back, at_030) == VoxelState::kOccupied);
  CHECK(state(back, at_085) == VoxelState::kOccupied);
  CHECK(state(back, at_015) == VoxelState::kFree);
  CHECK(state(back, unseen) == VoxelState::kUnknown);

  SECTION("the binary form (scoring jobs) bakes in the planner's states, which a ROS reader takes as they are") {
    Owned<octomap_msgs_msg_dds__Octomap_> b;
    toBinaryMsg(map, &*b);
    CHECK(b->binary_);
    CHECK(rosState(*rosMsgToMap(*b), at_030) == RosState::kOccupied);  // why ROS topics do not use it
    const OccupancyMap from_binary = fromMsg(*b, MapParams());
    CHECK(state(from_binary, at_030) == VoxelState::kOccupied);
    CHECK(state(from_binary, at_015) == VoxelState::kFree);
    CHECK(state(from_binary, unseen) == VoxelState::kUnknown);
  }
  SECTION("malformed full maps are refused, naming the field") {
    const std::string data = toString(m->data_);
    Owned<octomap_msgs_msg_dds__Octomap_> bad;
    bad->binary_ = false;
    bad->resolution_ = m->resolution_;
    bad->id_ = dupString("OcTree");
    toMsg(data.substr(0, data.size() - 3), &bad->data_);
    CHECK_THROWS_WITH(fromMsg(*bad, MapParams()), Catch::Contains("octomap.data"));
    dds_free(bad->data_._buffer);
    toMsg(data + "x", &bad->data_);
    CHECK_THROWS_WITH(fromMsg(*bad, MapParams()), Catch::Contains("trailing bytes"));
    dds_free(bad->data_._buffer);
    // A node claiming children at every level below the tree's depth (16).
    std::string deep;
    for (int i = 0; i < 20; ++i) deep += std::string("\0\0\0\0\x01", 5);
    toMsg(deep, &bad->data_);
    CHECK_THROWS_WITH(fromMsg(*bad, MapParams()), Catch::Contains("below the tree's depth"));
    dds_free(bad->id_);
    bad->id_ = dupString("ColorOcTree");
    CHECK_THROWS_WITH(fromMsg(*bad, MapParams()), Catch::Contains("octomap.id"));
  }
}

TEST_CASE("rmw_dds_common/ParticipantEntitiesInfo (ros_discovery_info) has the rmw_cyclonedds byte layout",
          "[dds][wire][ros]") {
  const Participant p(kDomain);
  using Info = rmw_dds_common_msg_dds__ParticipantEntitiesInfo_;
  using NodeMsg = rmw_dds_common_msg_dds__NodeEntitiesInfo_;
  using GidMsg = rmw_dds_common_msg_dds__Gid_;
  // Gids as rmw_cyclonedds makes them: a 16-byte GUID, then 8 zero bytes.
  auto gid = [](uint8_t entity) {
    dds_guid_t g;
    for (int i = 0; i < 12; ++i) g.v[i] = static_cast<uint8_t>(0xa0 + i);  // the participant's prefix
    g.v[12] = 0;
    g.v[13] = 0;
    g.v[14] = entity;
    g.v[15] = entity == 1 ? 0xc1 : 0x07;  // entity kind: participant, else a reader
    return gidOf(g);
  };
  const Gid participant = gid(1), r1 = gid(0x12), r2 = gid(0x13), w1 = gid(0x22), w2 = gid(0x23);
  Owned<Info> s;
  std::memcpy(s->gid_.data_, participant.data(), 24);
  allocSequence<dds_sequence_rmw_dds_common_msg_dds__NodeEntitiesInfo_, NodeMsg>(s->node_entities_info_seq_, 2);
  auto fill = [](NodeMsg& n, const char* ns, const char* name, const std::vector<Gid>& readers,
                 const std::vector<Gid>& writers) {
    std::snprintf(n.node_namespace_, sizeof(n.node_namespace_), "%s", ns);
    std::snprintf(n.node_name_, sizeof(n.node_name_), "%s", name);
    allocSequence<dds_sequence_rmw_dds_common_msg_dds__Gid_, GidMsg>(n.reader_gid_seq_, readers.size());
    for (size_t i = 0; i < readers.size(); ++i) std::memcpy(n.reader_gid_seq_._buffer[i].data_, readers[i].data(), 24);
    allocSequence<dds_sequence_rmw_dds_common_msg_dds__Gid_, GidMsg>(n.writer_gid_seq_, writers.size());
    for (size_t i = 0; i < writers.size(); ++i) std::memcpy(n.writer_gid_seq_._buffer[i].data_, writers[i].data(), 24);
  };
  fill(s->node_entities_info_seq_._buffer[0], "/plan3d", "mapping", {r1, r2}, {w1});
  fill(s->node_entities_info_seq_._buffer[1], "/plan3d", "graph", {}, {w2});

  CdrBytes e;
  e.array(participant.data(), 24).put<uint32_t>(2);
  e.str("/plan3d").str("mapping").put<uint32_t>(2).array(r1.data(), 24).array(r2.data(), 24);
  e.put<uint32_t>(1).array(w1.data(), 24);
  // "graph" (4 + 6 bytes) leaves the next count 2 bytes of padding.
  e.str("/plan3d").str("graph").put<uint32_t>(0).put<uint32_t>(1).array(w2.data(), 24);
  REQUIRE(e.bytes().size() == 4 + 24 + 4 + (12 + 12 + 4 + 48 + 4 + 24) + (12 + 10 + 2 + 4 + 4 + 24));
  std::vector<uint8_t> rmw = e.bytes();
  Owned<Info> decoded;
  requireSameWire(serialize(p, *s, "wire/ros_discovery_info", &rmw, &*decoded), e.bytes());
  CHECK(std::equal(participant.begin(), participant.end(), decoded->gid_.data_));
  REQUIRE(decoded->node_entities_info_seq_._length == 2);
  const NodeMsg& n0 = decoded->node_entities_info_seq_._buffer[0];
  CHECK(std::string(n0.node_namespace_) == "/plan3d");
  CHECK(std::string(n0.node_name_) == "mapping");
  REQUIRE(n0.reader_gid_seq_._length == 2);
  CHECK(std::equal(r2.begin(), r2.end(), n0.reader_gid_seq_._buffer[1].data_));
  const NodeMsg& n1 = decoded->node_entities_info_seq_._buffer[1];
  CHECK(std::string(n1.node_name_) == "graph");
  CHECK(n1.reader_gid_seq_._length == 0);
  REQUIRE(n1.writer_gid_seq_._length == 1);
  CHECK(std::equal(w2.begin(), w2.end(), n1.writer_gid_seq_._buffer[0].data_));
}

TEST_CASE("the plan service request has the rmw_cyclonedds request layout (guid, seq first)", "[dds][wire]") {
  const Participant p(kDomain);
  Owned<plan3d_msgs_srv_dds__Plan_Request_> r;
  r->guid_ = 0x0123456789abcdefULL;
  r->seq_ = 42;
  r->scene_ = dupString("builtin:house");
  r->has_roi_ = true;
  toMsg(Region::fromBox(Box3(Vec3(-10, -8, 0), Vec3(10, 8, 9))), &r->roi_);
  allocSequence<dds_sequence_plan3d_msgs_msg_dds__Region_, plan3d_msgs_msg_dds__Region_>(r->no_fly_, 1);
  toMsg(Region::fromBox(Box3(Vec3(20, 20, 0), Vec3(25, 25, 40))), &r->no_fly_._buffer[0]);
  r->has_flight_box_ = false;
  r->min_altitude_m_ = 2.5;
  r->budget_kind_ = dupString("distance");
  r->budget_ = 900;
  r->method_ = dupString("recursive");
  r->has_start_ = true;
  r->start_ = {-30, 0, 10};
  r->deadline_s_ = 120;
  const std::string options = R"({"prepare":{"graph":{"candidates":{"max_count":3000}}}})";
  r->options_ = dupString(options);
  r->map_source_ = dupString("live");
  r->map_file_ = dupString("");
  allocSequence<dds_sequence_plan3d_msgs_msg_dds__ViewPose_, plan3d_msgs_msg_dds__ViewPose_>(r->flown_, 1);
  r->flown_._buffer[0] = {{1.5, -2, 12}, 90, -30};
  const std::string site = R"({"origin":{"latitude_deg":52.0,"longitude_deg":4.37,"height_m":45.0}})";
  r->site_ = dupString(site);

  CdrBytes e;
  e.put<uint64_t>(0x0123456789abcdefULL).put<int64_t>(42);  // the 16-byte request header
  e.str("builtin:house").put<uint8_t>(1);
  e.region(0, Vec3(-10, -8, 0), Vec3(10, 8, 9), {}, 0, 0);
  e.put<uint32_t>(1).region(0, Vec3(20, 20, 0), Vec3(25, 25, 40), {}, 0, 0);
  e.put<uint8_t>(0).point(0, 0, 0).point(0, 0, 0);
  e.put(2.5).str("distance").put(900.0).str("recursive");
  e.put<uint8_t>(1).point(-30, 0, 10).put(120.0);
  e.str(options).str("live").str("");
  e.put<uint32_t>(1).point(1.5, -2, 12).put(90.0).put(-30.0);  // flown: one ViewPose
  e.str(site);                                                    // appended: the site's JSON
  // The first 16 payload bytes are exactly the guid and seq, little endian.
  const std::vector<uint8_t> head(e.bytes().begin() + 4, e.bytes().begin() + 20);
  CHECK(head == std::vector<uint8_t>{0xef, 0xcd, 0xab, 0x89, 0x67, 0x45, 0x23, 0x01, 42, 0, 0, 0, 0, 0, 0, 0});
  std::vector<uint8_t> rmw = e.bytes();
  Owned<plan3d_msgs_srv_dds__Plan_Request_> decoded;
  requireSameWire(serialize(p, *r, "rq/wire/planRequest", &rmw, &*decoded), e.bytes());
  CHECK(decoded->guid_ == 0x0123456789abcdefULL);
  CHECK(decoded->seq_ == 42);
  CHECK(std::string(decoded->method_) == "recursive");
  CHECK(std::string(decoded->options_) == options);
  CHECK(std::string(decoded->map_source_) == "live");
  REQUIRE(decoded->flown_._length == 1);
  CHECK(decoded->flown_._buffer[0].pitch_deg_ == -30.0);
  CHECK(std::string(decoded->site_) == site);
}

TEST_CASE("the plan's origin (Plan_, Plan_Response_) and the reply's GeoPath note have the rmw_cyclonedds layout",
          "[dds][wire][geo]") {
  const Participant p(kDomain);
  Plan plan;
  plan.method = "circle";
  plan.seed = "circle";
  plan.objective_model = "paper";
  plan.origin = GeoOrigin{52.0, 4.37, 45.25};
  Owned<plan3d_msgs_msg_dds__Plan_> m;
  toMsg(plan, {}, &*m, "{}");
  m->header_.stamp_ = {1700000000, 5};
  // Every member before the origin, of an empty plan (checked member by member elsewhere: the
  // .msg test), then the four appended ones.
  auto planBytes = [&](CdrBytes& e, bool has_origin, double lat, double lon, double h) {
    e.header(1700000000, 5, "world").str("circle").str("complete").str("distance");
    e.put(0.0).put(0.0).put(0.0).put(0.0).put(0.0);   // budget, length, flight and total time, objective
    e.put<uint32_t>(0).put<uint32_t>(0);               // surface and observed voxels
    e.put<uint32_t>(0).put<uint32_t>(0);               // viewpoints, segments: none
    e.put<uint8_t>(1).put<uint32_t>(0).put(0.0);       // check ok, no errors, planning_s
    e.str("paper").put<uint32_t>(0).put<uint64_t>(0).str("circle").str("{}");
    e.put<uint8_t>(has_origin ? 1 : 0).put(lat).put(lon).put(h);
  };
  CdrBytes e;
  planBytes(e, true, 52.0, 4.37, 45.25);
  std::vector<uint8_t> rmw = e.bytes();
  Owned<plan3d_msgs_msg_dds__Plan_> decoded;
  requireSameWire(serialize(p, *m, "rt/wire/plan", &rmw, &*decoded), e.bytes());
  const Plan back = fromMsg(*decoded);
  REQUIRE(back.origin.has_value());
  CHECK(*back.origin == *plan.origin);

  // The reply: its plan_ carries the origin; then the GeoPath flag and note, appended.
  Owned<plan3d_msgs_srv_dds__Plan_Response_> r;
  r->guid_ = 9;
  r->seq_ = 2;
  r->ok_ = true;
  r->error_ = dupString("");
  r->compute_s_ = 1.5;
  plan.origin.reset();
  toMsg(plan, {}, &r->plan_, "{}");
  r->plan_.header_.stamp_ = {1700000000, 5};
  r->map_source_ = dupString("scene");
  r->graph_source_ = dupString("built");
  r->geo_path_published_ = false;
  const std::string note = "no WGS84 origin";
  r->geo_path_note_ = dupString(note);
  CdrBytes er;
  er.put<uint64_t>(9).put<int64_t>(2).put<uint8_t>(1).str("").put(1.5);
  planBytes(er, false, 0.0, 0.0, 0.0);
  er.str("scene").put<uint32_t>(0).put<uint32_t>(0).put<uint64_t>(0).put<uint64_t>(0).put<uint64_t>(0).str("built");
  er.put<uint8_t>(0).str(note);
  rmw = er.bytes();
  Owned<plan3d_msgs_srv_dds__Plan_Response_> dr;
  requireSameWire(serialize(p, *r, "rr/wire/planReply", &rmw, &*dr), er.bytes());
  CHECK_FALSE(dr->plan_.has_origin_);
  CHECK_FALSE(fromMsg(dr->plan_).origin.has_value());
  CHECK(std::string(dr->geo_path_note_) == note);

  SECTION("an origin out of range is refused at the boundary, naming the field") {
    decoded->origin_latitude_deg_ = 91;
    CHECK_THROWS_WITH(fromMsg(*decoded), Catch::Contains("plan.origin.latitude_deg = 91"));
    decoded->origin_latitude_deg_ = std::nan("");
    CHECK_THROWS_WITH(fromMsg(*decoded), Catch::Contains("plan.origin.latitude_deg"));
  }
}

TEST_CASE("geographic_msgs/GeoPath has the rmw_cyclonedds byte layout", "[dds][wire][geo]") {
  const Participant p(kDomain);
  Owned<geographic_msgs_msg_dds__GeoPath_> g;
  g->header_.stamp_ = {1700000000, 123456789};
  g->header_.frame_id_ = dupString("wgs84");
  allocSequence<dds_sequence_geographic_msgs_msg_dds__GeoPoseStamped_, geographic_msgs_msg_dds__GeoPoseStamped_>(
      g->poses_, 2);
  g->poses_._buffer[0].header_.stamp_ = {1700000000, 123456789};
  g->poses_._buffer[0].header_.frame_id_ = dupString("capture");
  g->poses_._buffer[0].pose_.position_ = {52.0001, 4.3702, 57.5};
  g->poses_._buffer[0].pose_.orientation_ = {0.0, 0.25881904510252074, 0.0, 0.9659258262890683};
  g->poses_._buffer[1].header_.stamp_ = {1700000000, 123456789};
  g->poses_._buffer[1].header_.frame_id_ = dupString("path");  // 4 + 5 bytes: the doubles need padding
  g->poses_._buffer[1].pose_.position_ = {-33.5, -70.25, -12.0};
  g->poses_._buffer[1].pose_.orientation_ = {0.0, 0.0, 0.0, 1.0};
  CdrBytes e;
  e.header(1700000000, 123456789, "wgs84").put<uint32_t>(2);
  e.header(1700000000, 123456789, "capture").put(52.0001).put(4.3702).put(57.5);  // latitude, longitude, altitude
  e.put(0.0).put(0.25881904510252074).put(0.0).put(0.9659258262890683);         // orientation x, y, z, w
  e.header(1700000000, 123456789, "path").put(-33.5).put(-70.25).put(-12.0);
  e.put(0.0).put(0.0).put(0.0).put(1.0);
  std::vector<uint8_t> rmw = e.bytes();
  Owned<geographic_msgs_msg_dds__GeoPath_> decoded;
  requireSameWire(serialize(p, *g, "rt/wire/geo_path", &rmw, &*decoded), e.bytes());
  REQUIRE(decoded->poses_._length == 2);
  CHECK(std::string(decoded->poses_._buffer[1].header_.frame_id_) == "path");
  CHECK(decoded->poses_._buffer[1].pose_.position_.longitude_ == -70.25);
  CHECK(decoded->poses_._buffer[0].pose_.orientation_.y_ == 0.25881904510252074);
}

TEST_CASE("the graph service call and the graph's new members have the rmw_cyclonedds layout", "[dds][wire]") {
  const Participant p(kDomain);
  Owned<plan3d_msgs_srv_dds__Graph_Request_> r;
  r->guid_ = 7;
  r->seq_ = 3;
  const std::string params = R"({"camera":{"width_px":120}})";
  r->params_ = dupString(params);
  r->map_sequence_ = 12;
  CdrBytes e;
  e.put<uint64_t>(7).put<int64_t>(3).str(params).put<uint32_t>(12);
  std::vector<uint8_t> rmw = e.bytes();
  Owned<plan3d_msgs_srv_dds__Graph_Request_> decoded;
  requireSameWire(serialize(p, *r, "rq/wire/graphRequest", &rmw, &*decoded), e.bytes());
  CHECK(std::string(decoded->params_) == params);
  CHECK(decoded->map_sequence_ == 12);

  Owned<plan3d_msgs_srv_dds__Graph_Response_> a;
  a->guid_ = 7;
  a->seq_ = 3;
  a->ok_ = true;
  a->error_ = dupString("");
  a->map_sequence_ = 13;
  a->map_scans_ = 20;
  a->file_ = dupString("graph-13-2.bin");
  a->views_ = 500;
  a->edges_ = 2000;
  a->build_s_ = 4.5;
  a->reused_ = true;
  CdrBytes ea;
  ea.put<uint64_t>(7).put<int64_t>(3).put<uint8_t>(1).str("").put<uint32_t>(13).put<uint32_t>(20);
  ea.str("graph-13-2.bin").put<uint32_t>(500).put<uint32_t>(2000).put(4.5).put<uint8_t>(1);
  rmw = ea.bytes();
  Owned<plan3d_msgs_srv_dds__Graph_Response_> da;
  requireSameWire(serialize(p, *a, "rr/wire/graphReply", &rmw, &*da), ea.bytes());
  CHECK(std::string(da->file_) == "graph-13-2.bin");
  CHECK(da->reused_);

  // CandidateGraph: the members after motions_s_ (an empty graph otherwise).
  Owned<plan3d_msgs_msg_dds__CandidateGraph_> g;
  g->header_.frame_id_ = dupString("world");
  g->map_sequence_ = 13;
  g->map_scans_ = 20;
  g->params_ = dupString(params);
  g->file_ = dupString("graph-13-2.bin");
  CdrBytes eg;
  eg.put<int32_t>(0).put<uint32_t>(0).str("world");  // header: stamp, frame
  for (int i = 0; i < 5; ++i) eg.put<uint32_t>(0);   // views, information, edges a/b/length: empty
  eg.put<uint32_t>(0).put<uint32_t>(0).put<uint32_t>(0).put(0.0).put<uint32_t>(0).put<uint32_t>(0).put(0.0).put(0.0);
  eg.put<uint32_t>(13).put<uint32_t>(20).str(params).str("graph-13-2.bin");
  rmw = eg.bytes();
  Owned<plan3d_msgs_msg_dds__CandidateGraph_> dg;
  requireSameWire(serialize(p, *g, "rt/wire/graph", &rmw, &*dg), eg.bytes());
  CHECK(dg->map_sequence_ == 13);
  CHECK(std::string(dg->params_) == params);
}

TEST_CASE("topic and type names follow ROS 2's mapping", "[dds][wire]") {
  CHECK(std::string(geometry_msgs_msg_dds__PoseStamped__desc.m_typename) == "geometry_msgs::msg::dds_::PoseStamped_");
  CHECK(std::string(octomap_msgs_msg_dds__Octomap__desc.m_typename) == "octomap_msgs::msg::dds_::Octomap_");
  CHECK(std::string(nav_msgs_msg_dds__Path__desc.m_typename) == "nav_msgs::msg::dds_::Path_");
  CHECK(std::string(geographic_msgs_msg_dds__GeoPath__desc.m_typename) == "geographic_msgs::msg::dds_::GeoPath_");
  CHECK(std::string(topics::kGeoPath) == "rt/plan3d/geo_path");
  CHECK(std::string(plan3d_msgs_srv_dds__Plan_Request__desc.m_typename) == "plan3d_msgs::srv::dds_::Plan_Request_");
  CHECK(std::string(plan3d_msgs_srv_dds__Plan_Response__desc.m_typename) == "plan3d_msgs::srv::dds_::Plan_Response_");
  CHECK(std::string(topics::kOctomap) == "rt/plan3d/octomap");
  CHECK(std::string(topics::kPlanService) == "plan3d/plan");  // rq/plan3d/planRequest, rr/plan3d/planReply
  CHECK(std::string(rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc.m_typename) ==
        "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  CHECK(std::string(kRosDiscoveryTopic) == "ros_discovery_info");  // no rt/: rmw's own topic
}

TEST_CASE("plan3d's names follow ROS 2's naming rules (nodes, namespace, topics)", "[dds][wire][ros]") {
  CHECK(isValidRosNamespace(kRosNamespace));
  for (const char* n : {"mapping", "graph", "planner", "scoring", "_x", "a1_b2"}) CHECK(isValidRosNodeName(n));
  for (const char* n : {"", "1st", "map-ping", "a.b", "a/b", "scoring@host:42", "n\xc3\xa4me"})
    CHECK_FALSE(isValidRosNodeName(n));
  CHECK(isValidRosNodeName(std::string(255, 'a')));
  CHECK_FALSE(isValidRosNodeName(std::string(256, 'a')));
  for (const char* ns : {"/", "/plan3d", "/a/b_c", "/_9"}) CHECK(isValidRosNamespace(ns));
  for (const char* ns : {"", "plan3d", "/plan3d/", "//a", "/a//b", "/9a", "/a-b", "/a/1"}) CHECK_FALSE(isValidRosNamespace(ns));
  CHECK(isValidRosNamespace("/" + std::string(244, 'a')));
  CHECK_FALSE(isValidRosNamespace("/" + std::string(245, 'a')));
  // Instance names (service@host:pid.k-tag) become valid node names.
  CHECK(toRosNodeName("scoring@gs-1.local:4242.2-ab12") == "scoring_gs_1_local_4242_2_ab12");
  CHECK(toRosNodeName("42") == "_42");
  CHECK(toRosNodeName("") == "_");
  CHECK(toRosNodeName(std::string(300, 'x')).size() == 255);
  for (const std::string t : {"scoring@h:1-0a0a", "9", "-", "ä"}) CHECK(isValidRosNodeName(toRosNodeName(t)));
  // Every plan3d topic is a valid ROS 2 topic name once rmw's prefix is taken off.
  for (const char* t : {topics::kOctomap, topics::kOccupancyUpdates, topics::kDepthImage, topics::kDepthCameraInfo,
                        topics::kDepthPose, topics::kPoints, topics::kPointsOrigin, topics::kGraph,
                        topics::kCandidateMarkers, topics::kPlan, topics::kPath, topics::kPlanMarkers, topics::kGeoPath,
                        topics::kProgress, topics::kCancel, topics::kStatus, topics::kScoringJobs,
                        topics::kScoringTasks, topics::kScoringResults, topics::kPlanService}) {
    INFO(t);
    CHECK(isValidRosTopicName(rosTopicName(t)));
    CHECK(rosTopicName(t).rfind("/plan3d/", 0) == 0);
  }
  CHECK(rosTopicName("rq/plan3d/planRequest") == "/plan3d/planRequest");
  CHECK_FALSE(isValidRosTopicName("/plan3d/3d"));
  CHECK_FALSE(isValidRosTopicName("/plan3d/a b"));
  CHECK_FALSE(isValidRosTopicName("/" + std::string(247, 'a')));
}

// idl/ros2/plan3d_msgs (.msg/.srv for ROS 2 nodes) must generate exactly our IDL's layout: same
// members, same order, same types. Checked by translating each field as rosidl does.
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string idlTypeOf(std::string ros) {
  std::string seq;
  if (ros.size() > 2 && ros.compare(ros.size() - 2, 2, "[]") == 0) {
    ros = ros.substr(0, ros.size() - 2);
    seq = "sequence";
  }
  static const std::map<std::string, std::string> prim = {
      {"float64", "double"}, {"float32", "float"}, {"uint8", "octet"},   {"bool", "boolean"},
      {"uint32", "uint32"},  {"int32", "int32"},   {"uint64", "uint64"}, {"int64", "int64"},
      {"string", "string"},  {"uint16", "uint16"},  {"char", "octet"}};  // char is uint8 in .msg
  std::string t;
  if (ros.rfind("string<=", 0) == 0) {
    t = "string<" + ros.substr(8) + ">";  // a bounded string
  } else if (prim.count(ros)) {
    t = prim.at(ros);
  } else if (ros.find('/') != std::string::npos) {
    t = ros.substr(0, ros.find('/')) + "::msg::dds_::" + ros.substr(ros.find('/') + 1) + "_";
  } else {
    t = ros + "_";  // a type of this package: unqualified, as the IDL names it
  }
  return seq.empty() ? t : "sequence<" + t + ">";
}

/// (type, name) of each member of a .msg (or one half of a .srv).
std::vector<std::pair<std::string, std::string>> msgFields(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream l(line);
    std::string type, name;
    if (!(l >> type >> name)) continue;
    // T[N] is an array: IDL writes the size after the member name.
    std::string size;
    const size_t bracket = type.find('[');
    if (bracket != std::string::npos && type.compare(type.size() - 2, 2, "[]") != 0) {
      size = type.substr(bracket);
      type = type.substr(0, bracket);
    }
    out.emplace_back(idlTypeOf(type), name + "_" + size);
  }
  return out;
}

/// (type, name) of each member of struct `name` in an IDL text ("@final struct name { T a_; ... };").
std::vector<std::pair<std::string, std::string>> idlFields(const std::string& idl, const std::string& name) {
  const size_t at = idl.find("struct " + name + " {");
  REQUIRE(at != std::string::npos);
  const size_t open = idl.find('{', at), close = idl.find("};", at);
  std::string body = idl.substr(open + 1, close - open - 1);
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream members(body);
  std::string m;
  while (std::getline(members, m, ';')) {
    m = std::regex_replace(m, std::regex("\\s+"), " ");
    m = std::regex_replace(m, std::regex("^ | $"), "");
    m = std::regex_replace(m, std::regex("< "), "<");
    m = std::regex_replace(m, std::regex("plan3d_msgs::msg::dds_::"), "");  // qualified or not: the same type
    if (m.empty()) continue;
    const size_t space = m.rfind(' ');
    out.emplace_back(m.substr(0, space), m.substr(space + 1));
  }
  return out;
}

}  // namespace

TEST_CASE("the ROS 2 package's .msg and .srv files match the IDL member by member", "[dds][wire]") {
  const std::string root = PLAN3D_SOURCE_DIR;
  const std::string idl = readText(root + "/idl/plan3d/plan3d_msgs.idl");
  size_t checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(root + "/idl/ros2/plan3d_msgs/msg")) {
    const std::string type = e.path().stem().string();
    INFO(type << ".msg");
    CHECK(msgFields(readText(e.path().string())) == idlFields(idl, type + "_"));
    ++checked;
  }
  CHECK(checked == 14);
  for (const std::string service : {"Plan", "Graph"}) {
    INFO(service << ".srv");
    const std::string srv = readText(root + "/idl/ros2/plan3d_msgs/srv/" + service + ".srv");
    const size_t split = srv.find("\n---");
    REQUIRE(split != std::string::npos);
    // rmw_cyclonedds puts its 16-byte header in front of both halves.
    std::vector<std::pair<std::string, std::string>> request = {{"uint64", "guid_"}, {"int64", "seq_"}};
    std::vector<std::pair<std::string, std::string>> response = request;
    for (const auto& f : msgFields(srv.substr(0, split))) request.push_back(f);
    for (const auto& f : msgFields(srv.substr(split + 4))) response.push_back(f);
    CHECK(request == idlFields(idl, service + "_Request_"));
    CHECK(response == idlFields(idl, service + "_Response_"));
  }
}

TEST_CASE("geographic_msgs' .msg files (ros2 branch, Humble) match idl/ros/geographic_msgs.idl member by member",
          "[dds][wire][ros][geo]") {
  // geographic_msgs/msg/*.msg on the ros2 branch of ros-geographic-info/geographic_info, comments left out.
  const std::map<std::string, std::string> msgs = {
      {"GeoPoint", "float64 latitude\nfloat64 longitude\nfloat64 altitude\n"},
      {"GeoPose", "GeoPoint position\ngeometry_msgs/Quaternion orientation\n"},
      {"GeoPoseStamped", "std_msgs/Header header\ngeographic_msgs/GeoPose pose\n"},
      {"GeoPath", "std_msgs/Header header\ngeographic_msgs/GeoPoseStamped[] poses\n"}};
  std::string idl = readText(std::string(PLAN3D_SOURCE_DIR) + "/idl/ros/geographic_msgs.idl");
  // This package's own types, qualified in the .msg or not, are unqualified in its IDL.
  idl = std::regex_replace(idl, std::regex("geographic_msgs::msg::dds_::"), "");
  for (const auto& [type, text] : msgs) {
    INFO(type << ".msg");
    std::vector<std::pair<std::string, std::string>> fields = msgFields(text);
    for (auto& f : fields) f.first = std::regex_replace(f.first, std::regex("geographic_msgs::msg::dds_::"), "");
    CHECK(fields == idlFields(idl, type + "_"));
  }
}

TEST_CASE("rmw_dds_common's .msg files (Humble) match idl/ros/rmw_dds_common.idl member by member", "[dds][wire][ros]") {
  // rmw_dds_common/msg/*.msg on the humble branch of ros2/rmw_dds_common, verbatim.
  const std::map<std::string, std::string> msgs = {
      {"Gid", "char[24] data\n"},
      {"NodeEntitiesInfo",
       "string<=256 node_namespace\nstring<=256 node_name\nGid[] reader_gid_seq\nGid[] writer_gid_seq\n"},
      {"ParticipantEntitiesInfo", "Gid gid\nNodeEntitiesInfo[] node_entities_info_seq\n"}};
  const std::string idl = readText(std::string(PLAN3D_SOURCE_DIR) + "/idl/ros/rmw_dds_common.idl");
  for (const auto& [type, text] : msgs) {
    INFO(type << ".msg");
    CHECK(msgFields(text) == idlFields(idl, type + "_"));
  }
  CHECK(idlFields(idl, "Gid_") == std::vector<std::pair<std::string, std::string>>{{"octet", "data_[24]"}});
}

TEST_CASE("the plan in WGS84 (GeoPath): every vertex of the flown path through common/geo, views marked, the camera's x axis in ENU",
          "[dds][geo]") {
  const GeoOrigin origin{52.0, 4.37, 45.0};
  const EnuFrame frame(origin);
  Plan plan;
  plan.origin = origin;
  auto view = [](PlanViewpoint::Type type, Vec3 p, double yaw_deg, double pitch_deg) {
    PlanViewpoint v;
    v.type = type;
    v.pose.position_m = p;
    v.pose.yaw_rad = degToRad(yaw_deg);
    v.pose.pitch_rad = degToRad(pitch_deg);
    return v;
  };
  plan.viewpoints = {view(PlanViewpoint::Type::kHome, Vec3(-20, 0, 5), 0, 0),
                     view(PlanViewpoint::Type::kCapture, Vec3(0, -15, 12), 90, -30),  // facing north, 30 deg down
                     view(PlanViewpoint::Type::kMatching, Vec3(15, 0, 12), 180, -10),
                     view(PlanViewpoint::Type::kCapture, Vec3(0, 15, 8), -90, -90)};  // straight down
  plan.segments = {{Vec3(-20, 0, 5), Vec3(-10, -10, 9), Vec3(0, -15, 12)},          // an RRT* detour's vertices
                   {Vec3(0, -15, 12), Vec3(15, 0, 12)},
                   {Vec3(15, 0, 12), Vec3(10, 10, 10), Vec3(5, 14, 9), Vec3(0, 15, 8)}};
  const Time stamp{1700000000, 42};
  Owned<geographic_msgs_msg_dds__GeoPath_> g;
  toGeoPath(plan, stamp, &*g);
  CHECK(str(g->header_.frame_id_) == "wgs84");
  CHECK(g->header_.stamp_.sec_ == 1700000000);
  const std::vector<std::pair<std::string, Vec3>> expected = {
      {"home", Vec3(-20, 0, 5)},     {"path", Vec3(-10, -10, 9)}, {"capture", Vec3(0, -15, 12)},
      {"matching", Vec3(15, 0, 12)}, {"path", Vec3(10, 10, 10)},  {"path", Vec3(5, 14, 9)},
      {"capture", Vec3(0, 15, 8)}};
  REQUIRE(g->poses_._length == expected.size());
  auto xAxis = [](const geographic_msgs_msg_dds__GeoPoseStamped_& ps, const Vec3& axis) {
    const auto& q = ps.pose_.orientation_;
    return Vec3(Eigen::Quaterniond(q.w_, q.x_, q.y_, q.z_) * axis);
  };
  for (size_t i = 0; i < expected.size(); ++i) {
    INFO("pose " << i);
    const auto& ps = g->poses_._buffer[i];
    CHECK(str(ps.header_.frame_id_) == expected[i].first);
    CHECK(ps.header_.stamp_.nanosec_ == 42u);
    const GeoPoint at{ps.pose_.position_.latitude_, ps.pose_.position_.longitude_, ps.pose_.position_.altitude_};
    CHECK((frame.toLocal(at) - expected[i].second).norm() < 1e-6);  // ellipsoidal altitude, as GeoPoint says
    const auto& q = ps.pose_.orientation_;
    CHECK(std::abs(std::sqrt(q.x_ * q.x_ + q.y_ * q.y_ + q.z_ * q.z_ + q.w_ * q.w_) - 1) < 1e-12);
    CHECK(std::abs(xAxis(ps, Vec3::UnitY()).z()) < 1e-12);  // y stays level: no roll
  }
  // A capture: x along the optical axis, in ENU (x east, y north, z up).
  CHECK((xAxis(g->poses_._buffer[2], Vec3::UnitX()) - Vec3(0, std::cos(degToRad(30)), -0.5)).norm() < 1e-12);
  CHECK((xAxis(g->poses_._buffer[3], Vec3::UnitX()) - Vec3(-std::cos(degToRad(10)), 0, -std::sin(degToRad(10)))).norm() < 1e-12);
  CHECK((xAxis(g->poses_._buffer[6], Vec3::UnitX()) - Vec3(0, 0, -1)).norm() < 1e-12);
  // The others face where the drone flies next, level: the detour vertex towards the capture.
  const Vec3 travel = Vec3(10, -5, 0).normalized();
  CHECK((xAxis(g->poses_._buffer[1], Vec3::UnitX()) - travel).norm() < 1e-9);
  CHECK((xAxis(g->poses_._buffer[0], Vec3::UnitX()) - Vec3(10, -10, 0).normalized()).norm() < 1e-9);

  SECTION("the captures are the plan's, in flight order, as the Plan_ on rt/plan3d/plan numbers them") {
    std::vector<size_t> views;
    for (size_t i = 0; i < g->poses_._length; ++i)
      if (str(g->poses_._buffer[i].header_.frame_id_) != "path") views.push_back(i);
    CHECK(views == std::vector<size_t>{0, 2, 3, 6});
  }
  SECTION("a plan without an origin has no WGS84 path (the planner does not ask)") {
    plan.origin.reset();
    Owned<geographic_msgs_msg_dds__GeoPath_> none;
    CHECK_THROWS_AS(toGeoPath(plan, stamp, &*none), std::logic_error);
  }
}
