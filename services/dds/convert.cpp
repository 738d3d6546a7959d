#include "services/dds/convert.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/error.hpp"
#include "geo/mission.hpp"
#include "io/options_json.hpp"
#include "mapping/octree_data.hpp"

namespace plan3d::dds {

Time now() {
  const auto t = std::chrono::system_clock::now().time_since_epoch();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t).count();
  Time out;
  out.sec_ = static_cast<int32_t>(ns / 1000000000);
  out.nanosec_ = static_cast<uint32_t>(ns % 1000000000);
  return out;
}

void setHeader(std_msgs_msg_dds__Header_* h, const std::string& frame) {
  h->stamp_ = now();
  dds_free(h->frame_id_);
  h->frame_id_ = dupString(frame);
}

void toMsg(const Vec3& v, geometry_msgs_msg_dds__Point_* out) {
  out->x_ = v.x();
  out->y_ = v.y();
  out->z_ = v.z();
}

Vec3 fromMsg(const geometry_msgs_msg_dds__Point_& p) { return Vec3(p.x_, p.y_, p.z_); }

void toMsg(const ViewPose& v, plan3d_msgs_msg_dds__ViewPose_* out) {
  toMsg(v.position_m, &out->position_);
  out->yaw_deg_ = radToDeg(v.yaw_rad);
  out->pitch_deg_ = radToDeg(v.pitch_rad);
}

ViewPose fromMsg(const plan3d_msgs_msg_dds__ViewPose_& m, const std::string& field) {
  ViewPose v;
  v.position_m = fromMsg(m.position_);
  v.yaw_rad = degToRad(m.yaw_deg_);
  v.pitch_rad = degToRad(m.pitch_deg_);
  v.check(field);
  return v;
}

namespace {
// The ROS body frame (x forward, y left, z up) of a view: yaw about z, then the pitch about y
// (ROS pitch is positive nose-down, so it is minus plan3d's). Its x axis is the view direction.
Eigen::Quaterniond bodyOrientation(double yaw_rad, double pitch_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(-pitch_rad, Vec3::UnitY()));
}
}  // namespace

void toMsg(const ViewPose& v, geometry_msgs_msg_dds__Pose_* out) {
  toMsg(v.position_m, &out->position_);
  const Eigen::Quaterniond q = bodyOrientation(v.yaw_rad, v.pitch_rad);
  out->orientation_.x_ = q.x();
  out->orientation_.y_ = q.y();
  out->orientation_.z_ = q.z();
  out->orientation_.w_ = q.w();
}

void toMsg(const Region& r, plan3d_msgs_msg_dds__Region_* out) {
  if (r.kind == Region::Kind::kBox) {
    out->kind_ = 0;
    toMsg(r.box.min_m, &out->min_);
    toMsg(r.box.max_m, &out->max_);
    return;
  }
  out->kind_ = 1;
  allocSequence<dds_sequence_double, double>(out->footprint_xy_, 2 * r.prism.footprint_m.size());
  for (size_t i = 0; i < r.prism.footprint_m.size(); ++i) {
    out->footprint_xy_._buffer[2 * i] = r.prism.footprint_m[i].x();
    out->footprint_xy_._buffer[2 * i + 1] = r.prism.footprint_m[i].y();
  }
  out->z_min_ = r.prism.z_min_m;
  out->z_max_ = r.prism.z_max_m;
}

Region fromMsg(const plan3d_msgs_msg_dds__Region_& m, const std::string& field) {
  if (m.kind_ == 0) {
    const Box3 b(fromMsg(m.min_), fromMsg(m.max_));
    b.check(field);
    return Region::fromBox(b);
  }
  if (m.kind_ != 1) throw InputError(field + ".kind", toText(int(m.kind_)), "must be 0 (box) or 1 (prism)");
  if (m.footprint_xy_._length % 2 != 0)
    throw InputError(field + ".footprint_xy", toText(m.footprint_xy_._length) + " numbers", "must hold x, y pairs");
  PolygonPrism p;
  for (uint32_t i = 0; i + 1 < m.footprint_xy_._length; i += 2)
    p.footprint_m.emplace_back(m.footprint_xy_._buffer[i], m.footprint_xy_._buffer[i + 1]);
  p.z_min_m = m.z_min_;
  p.z_max_m = m.z_max_;
  p.check(field);
  return Region::fromPrism(p);
}

void toMsg(const Plan& plan, const std::vector<std::string>& errors, plan3d_msgs_msg_dds__Plan_* out,
           const std::string& options_json) {
  setHeader(&out->header_, "world");
  out->method_ = dupString(plan.method);
  out->seed_ = dupString(plan.seed);
  out->objective_model_ = dupString(plan.objective_model);
  out->roi_voxels_ = static_cast<uint32_t>(plan.roi_voxels);
  out->evaluations_ = plan.evaluations;
  out->options_ = dupString(options_json);
  out->status_ = dupString(toString(plan.status));
  out->budget_kind_ = dupString(plan.budget.kind == Budget::Kind::kDistance ? "distance" : "time");
  out->budget_ = plan.budget.value;
  out->length_m_ = plan.length_m;
  out->flight_time_s_ = plan.flight_time_s;
  out->total_time_s_ = plan.total_time_s;
  out->objective_ = plan.objective;
  out->surface_voxels_ = static_cast<uint32_t>(plan.surface_voxels);
  out->observed_voxels_ = static_cast<uint32_t>(plan.roi_voxels_observed);
  allocSequence<dds_sequence_plan3d_msgs_msg_dds__PlanViewpoint_, plan3d_msgs_msg_dds__PlanViewpoint_>(
      out->viewpoints_, plan.viewpoints.size());
  for (size_t i = 0; i < plan.viewpoints.size(); ++i) {
    auto& v = out->viewpoints_._buffer[i];
    toMsg(plan.viewpoints[i].pose, &v.pose_);
    v.type_ = static_cast<uint8_t>(plan.viewpoints[i].type);
    v.information_ = plan.viewpoints[i].information;
    v.node_ = plan.viewpoints[i].node;
  }
  allocSequence<dds_sequence_plan3d_msgs_msg_dds__Segment_, plan3d_msgs_msg_dds__Segment_>(out->segments_,
                                                                                           plan.segments.size());
  for (size_t i = 0; i < plan.segments.size(); ++i) {
    auto& s = out->segments_._buffer[i].points_;
    allocSequence<dds_sequence_geometry_msgs_msg_dds__Point_, geometry_msgs_msg_dds__Point_>(s, plan.segments[i].size());
    for (size_t k = 0; k < plan.segments[i].size(); ++k) toMsg(plan.segments[i][k], &s._buffer[k]);
  }
  out->check_ok_ = errors.empty();
  allocSequence<dds_sequence_string, char*>(out->check_errors_, errors.size());
  for (size_t i = 0; i < errors.size(); ++i) out->check_errors_._buffer[i] = dupString(errors[i]);
  out->planning_s_ = plan.planning_s;
  out->has_origin_ = plan.origin.has_value();
  const GeoOrigin o = plan.origin.value_or(GeoOrigin{});
  out->origin_latitude_deg_ = o.latitude_deg;
  out->origin_longitude_deg_ = o.longitude_deg;
  out->origin_height_m_ = o.height_m;
}

Plan fromMsg(const plan3d_msgs_msg_dds__Plan_& m, std::vector<std::string>* check_errors) {
  Plan p;
  p.method = str(m.method_);
  p.seed = str(m.seed_);
  p.objective_model = str(m.objective_model_);
  p.roi_voxels = m.roi_voxels_;
  p.evaluations = m.evaluations_;
  p.budget.kind = str(m.budget_kind_) == "time" ? Budget::Kind::kTime : Budget::Kind::kDistance;
  p.budget.value = m.budget_;
  p.length_m = m.length_m_;
  p.flight_time_s = m.flight_time_s_;
  p.total_time_s = m.total_time_s_;
  p.objective = m.objective_;
  p.surface_voxels = m.surface_voxels_;
  p.roi_voxels_observed = m.observed_voxels_;
  p.planning_s = m.planning_s_;
  if (m.has_origin_) {
    p.origin = GeoOrigin{m.origin_latitude_deg_, m.origin_longitude_deg_, m.origin_height_m_};
    p.origin->check("plan.origin");  // a NaN or out-of-range origin would place the plan anywhere
  }
  const std::string status = str(m.status_);
  for (PlanStatus s : {PlanStatus::kComplete, PlanStatus::kTimeout, PlanStatus::kCancelled, PlanStatus::kInvalidStart,
                       PlanStatus::kBudgetTooSmall})
    if (status == toString(s)) p.status = s;
  for (uint32_t i = 0; i < m.viewpoints_._length; ++i) {
    const auto& v = m.viewpoints_._buffer[i];
    PlanViewpoint pv;
    pv.pose = fromMsg(v.pose_, "plan.viewpoints[" + toText(i) + "]");
    if (v.type_ > 2) throw InputError("plan.viewpoints[" + toText(i) + "].type", toText(int(v.type_)), "must be 0, 1 or 2");
    pv.type = static_cast<PlanViewpoint::Type>(v.type_);
    pv.information = v.information_;
    pv.node = v.node_;
    p.viewpoints.push_back(pv);
  }
  for (uint32_t i = 0; i < m.segments_._length; ++i) {
    std::vector<Vec3> seg;
    for (uint32_t k = 0; k < m.segments_._buffer[i].points_._length; ++k)
      seg.push_back(fromMsg(m.segments_._buffer[i].points_._buffer[k]));
    p.segments.push_back(seg);
  }
  if (check_errors) {
    check_errors->clear();
    for (uint32_t i = 0; i < m.check_errors_._length; ++i) check_errors->push_back(str(m.check_errors_._buffer[i]));
    if (!m.check_ok_ && check_errors->empty()) check_errors->push_back("the service's recheck failed (no reason given)");
  }
  return p;
}

void toPath(const Plan& plan, nav_msgs_msg_dds__Path_* out) {
  setHeader(&out->header_, "world");
  allocSequence<dds_sequence_geometry_msgs_msg_dds__PoseStamped_, geometry_msgs_msg_dds__PoseStamped_>(
      out->poses_, plan.viewpoints.size());
  for (size_t i = 0; i < plan.viewpoints.size(); ++i) {
    auto& ps = out->poses_._buffer[i];
    ps.header_.stamp_ = out->header_.stamp_;
    ps.header_.frame_id_ = dupString("world");
    toMsg(plan.viewpoints[i].pose, &ps.pose_);
  }
}

namespace {
const char* geoPoseKind(const Plan& plan, const MissionWaypoint& w) {
  if (w.viewpoint < 0) return "path";
  switch (plan.viewpoints[static_cast<size_t>(w.viewpoint)].type) {
    case PlanViewpoint::Type::kCapture: return "capture";
    case PlanViewpoint::Type::kMatching: return "matching";
    case PlanViewpoint::Type::kHome: return "home";
  }
  return "path";
}
}  // namespace

void toGeoPath(const Plan& plan, const Time& stamp, geographic_msgs_msg_dds__GeoPath_* out) {
  if (!plan.origin) throw std::logic_error("toGeoPath: a plan without an origin has no WGS84 path");
  const EnuFrame frame(*plan.origin);
  const std::vector<MissionWaypoint> path = flownPath(plan, frame, 0.0);
  setHeader(&out->header_, kGeoPathFrame);
  out->header_.stamp_ = stamp;
  allocSequence<dds_sequence_geographic_msgs_msg_dds__GeoPoseStamped_, geographic_msgs_msg_dds__GeoPoseStamped_>(
      out->poses_, path.size());
  for (size_t i = 0; i < path.size(); ++i) {
    const MissionWaypoint& w = path[i];
    auto& ps = out->poses_._buffer[i];
    ps.header_.stamp_ = stamp;
    ps.header_.frame_id_ = dupString(geoPoseKind(plan, w));
    ps.pose_.position_ = {w.geo.latitude_deg, w.geo.longitude_deg, w.geo.height_m};
    // Captures and matching views: the camera's pose (x along its optical axis); the others face
    // where the drone flies next, level (the heading the mission exports give them).
    const bool view = w.action == MissionWaypoint::Action::kCapture || w.action == MissionWaypoint::Action::kMatch;
    const Eigen::Quaterniond q =
        view ? bodyOrientation(plan.viewpoints[static_cast<size_t>(w.viewpoint)].pose.yaw_rad,
                               plan.viewpoints[static_cast<size_t>(w.viewpoint)].pose.pitch_rad)
             : bodyOrientation(yawFromCompassDeg(w.heading_deg), 0.0);
    ps.pose_.orientation_ = {q.x(), q.y(), q.z(), q.w()};
  }
}

namespace {

void initMarker(visualization_msgs_msg_dds__Marker_* m, const std::string& ns, int32_t id, int32_t type, double scale,
                std::array<float, 4> rgba) {
  setHeader(&m->header_, "world");
  m->ns_ = dupString(ns);
  m->id_ = id;
  m->type_ = type;
  m->action_ = 0;  // ADD
  m->pose_.orientation_.w_ = 1.0;
  m->scale_.x_ = m->scale_.y_ = m->scale_.z_ = scale;
  m->color_.r_ = rgba[0];
  m->color_.g_ = rgba[1];
  m->color_.b_ = rgba[2];
  m->color_.a_ = rgba[3];
  m->texture_resource_ = dupString("");
  m->texture_.header_.frame_id_ = dupString("");
  m->texture_.format_ = dupString("");
  m->text_ = dupString("");
  m->mesh_resource_ = dupString("");
  m->mesh_file_.filename_ = dupString("");
}

constexpr int32_t kLineStrip = 4, kSphereList = 7, kPoints = 8;

void pointsOf(const std::vector<Vec3>& pts, visualization_msgs_msg_dds__Marker_* m) {
  allocSequence<dds_sequence_geometry_msgs_msg_dds__Point_, geometry_msgs_msg_dds__Point_>(m->points_, pts.size());
  for (size_t i = 0; i < pts.size(); ++i) toMsg(pts[i], &m->points_._buffer[i]);
}

}  // namespace

void toMarkers(const Plan& plan, visualization_msgs_msg_dds__MarkerArray_* out) {
  allocSequence<dds_sequence_visualization_msgs_msg_dds__Marker_, visualization_msgs_msg_dds__Marker_>(out->markers_, 3);
  std::vector<Vec3> line, captures, matching;
  for (const auto& seg : plan.segments) line.insert(line.end(), seg.begin(), seg.end());
  for (const auto& v : plan.viewpoints)
    (v.type == PlanViewpoint::Type::kMatching ? matching : captures).push_back(v.pose.position_m);
  initMarker(&out->markers_._buffer[0], "plan3d_path", 0, kLineStrip, 0.1, {0.12f, 0.47f, 0.71f, 1.f});
  pointsOf(line, &out->markers_._buffer[0]);
  initMarker(&out->markers_._buffer[1], "plan3d_captures", 1, kSphereList, 0.4, {0.84f, 0.15f, 0.16f, 1.f});
  pointsOf(captures, &out->markers_._buffer[1]);
  initMarker(&out->markers_._buffer[2], "plan3d_matching", 2, kSphereList, 0.3, {1.f, 0.5f, 0.05f, 1.f});
  pointsOf(matching, &out->markers_._buffer[2]);
}

void toMarkers(const ViewpointGraph& g, visualization_msgs_msg_dds__MarkerArray_* out) {
  allocSequence<dds_sequence_visualization_msgs_msg_dds__Marker_, visualization_msgs_msg_dds__Marker_>(out->markers_, 1);
  auto* m = &out->markers_._buffer[0];
  initMarker(m, "plan3d_candidates", 0, kPoints, 0.15, {1.f, 1.f, 1.f, 1.f});
  std::vector<Vec3> pts;
  double top = 1e-9;
  for (size_t i = 0; i < g.nodeCount(); ++i) {
    pts.push_back(g.views[i].position_m);
    top = std::max(top, g.observations[i].totalInformation());
  }
  pointsOf(pts, m);
  allocSequence<dds_sequence_std_msgs_msg_dds__ColorRGBA_, std_msgs_msg_dds__ColorRGBA_>(m->colors_, pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const float t = static_cast<float>(g.observations[i].totalInformation() / top);
    m->colors_._buffer[i] = {t, 0.2f, 1.f - t, 1.f};
  }
}

void toMsg(const ViewpointGraph& g, double scoring_s, double motions_s, plan3d_msgs_msg_dds__CandidateGraph_* out) {
  setHeader(&out->header_, "world");
  allocSequence<dds_sequence_plan3d_msgs_msg_dds__ViewPose_, plan3d_msgs_msg_dds__ViewPose_>(out->views_, g.nodeCount());
  allocSequence<dds_sequence_float, float>(out->information_, g.nodeCount());
  for (size_t i = 0; i < g.nodeCount(); ++i) {
    toMsg(g.views[i], &out->views_._buffer[i]);
    out->information_._buffer[i] = static_cast<float>(g.observations[i].totalInformation());
  }
  allocSequence<dds_sequence_uint32, uint32_t>(out->edge_a_, g.edges.size());
  allocSequence<dds_sequence_uint32, uint32_t>(out->edge_b_, g.edges.size());
  allocSequence<dds_sequence_float, float>(out->edge_length_m_, g.edges.size());
  for (size_t i = 0; i < g.edges.size(); ++i) {
    out->edge_a_._buffer[i] = g.edges[i].a;
    out->edge_b_._buffer[i] = g.edges[i].b;
    out->edge_length_m_._buffer[i] = g.edges[i].length_m;
  }
  out->rrt_edges_ = static_cast<uint32_t>(g.rrt_paths.size());
  out->components_ = static_cast<uint32_t>(g.componentCount());
  out->largest_component_ = static_cast<uint32_t>(g.largestComponentSize());
  out->voxel_size_m_ = g.voxel_size_m;
  out->surface_voxels_ = static_cast<uint32_t>(g.voxel_centers_m.size());
  out->roi_nonfree_voxels_ = static_cast<uint32_t>(g.roi_nonfree_voxels);
  out->scoring_s_ = scoring_s;
  out->motions_s_ = motions_s;
}

std::string toString(const dds_sequence_octet& s) {
  return std::string(reinterpret_cast<const char*>(s._buffer), s._length);
}

void toMsg(const std::string& bytes, dds_sequence_octet* out) {
  allocSequence<dds_sequence_octet, uint8_t>(*out, bytes.size());
  if (!bytes.empty()) std::memcpy(out->_buffer, bytes.data(), bytes.size());
}

namespace {

// OctoMap's full (.ot data) form, as OcTreeBaseImpl::writeData writes an OcTree: each node in
// depth-first order as its float log-odds, then one byte whose bit i says child i exists, then
// the existing children. Written straight from the ObservedOcTree (its nodes' log-odds; the
// observation counts are plan3d's own and stay out), so no copy of a large map is made.
void writeFullNode(const ObservedOcTree& tree, const ObservedNode* node, std::string& out) {
  const float value = node->getLogOdds();
  out.append(reinterpret_cast<const char*>(&value), sizeof(value));
  uint8_t children = 0;
  for (unsigned i = 0; i < 8; ++i)
    if (tree.nodeChildExists(node, i)) children |= static_cast<uint8_t>(1u << i);
  out.push_back(static_cast<char>(children));
  for (unsigned i = 0; i < 8; ++i)
    if (children & (1u << i)) writeFullNode(tree, tree.getNodeChild(node, i), out);
}

}  // namespace

void toMsg(const OccupancyMap& map, octomap_msgs_msg_dds__Octomap_* out) {
  setHeader(&out->header_, "world");
  out->binary_ = false;
  out->id_ = dupString("OcTree");  // octomap_msgs' fullMapToMsg of an OcTree; msgToMap creates one
  out->resolution_ = map.resolution();
  std::string data;
  const ObservedOcTree& tree = map.tree();
  if (tree.getRoot()) {
    data.reserve(tree.size() * 5);
    writeFullNode(tree, tree.getRoot(), data);
  }
  toMsg(data, &out->data_);
}

void toBinaryMsg(const OccupancyMap& map, octomap_msgs_msg_dds__Octomap_* out) {
  setHeader(&out->header_, "world");
  out->binary_ = true;
  out->id_ = dupString("OcTree");  // what octomap_msgs' binaryMapToMsg writes
  out->resolution_ = map.resolution();
  std::ostringstream s;
  map.tree().writeBinaryData(s);  // occupied = not free by the map's own free_below
  toMsg(s.str(), &out->data_);
}

OccupancyMap fromMsg(const octomap_msgs_msg_dds__Octomap_& msg, const MapParams& params) {
  if (!(msg.resolution_ > 0) || !std::isfinite(msg.resolution_))
    throw InputError("octomap.resolution", toText(msg.resolution_), "must be positive");
  MapParams p = params;
  p.resolution_m = msg.resolution_;
  octomap::OcTree tree(msg.resolution_);
  // Binary data holds states only: leaves read back at the clamping bounds, here p's (the same
  // log-odds OccupancyMap::setState gives a voxel, so that equal states prune together).
  configureTree(tree, p);
  std::istringstream in(toString(msg.data_));
  // No data is an empty map (nothing observed yet), as OctoMap writes one.
  if (msg.binary_) {
    if (msg.data_._length > 0) {
      checkOctreeBinaryData(msg.data_._buffer, msg.data_._length, "octomap.data");
      if (!tree.readBinaryData(in))
        throw InputError("octomap.data", toText(msg.data_._length) + " bytes", "not OctoMap binary data");
    }
  } else {
    const std::string id = str(msg.id_);
    if (id != "OcTree")
      throw InputError("octomap.id", id, "a full (non-binary) octomap is read only as an OcTree (log-odds per node)");
    if (msg.data_._length > 0) {
      checkOctreeFullData(msg.data_._buffer, msg.data_._length, sizeof(float), "octomap.data");
      if (!tree.readData(in))
        throw InputError("octomap.data", toText(msg.data_._length) + " bytes", "not OctoMap OcTree data");
    }
  }
  OccupancyMap map(p);
  // Binary: free / occupied leaves at the clamping bounds; full: the writer's log-odds, which the
  // map classifies with its own free_below (the planner's states).
  map.tree().assignFrom(tree, 1);
  return map;
}

DepthImage depthFromMsg(const sensor_msgs_msg_dds__Image_& image, uint64_t max_pixels) {
  const std::string enc = str(image.encoding_);
  const size_t bytes = enc == "32FC1" ? 4 : (enc == "16UC1" ? 2 : 0);
  if (!bytes) throw InputError("image.encoding", enc, "must be 32FC1 (m) or 16UC1 (mm)");
  // Each side as the camera model allows it (CameraIntrinsics::check), the whole as the reader does.
  if (image.width_ == 0 || image.height_ == 0 || image.width_ > 16384 || image.height_ > 16384)
    throw InputError("image.width", toText(image.width_) + "x" + toText(image.height_), "must be within [1, 16384]");
  const uint64_t pixels = static_cast<uint64_t>(image.width_) * image.height_;
  if (pixels > max_pixels)
    throw InputError("image.width", toText(image.width_) + "x" + toText(image.height_) + " = " + toText(pixels) + " pixels",
                     "more than max_image_pixels = " + toText(max_pixels));
  if (image.step_ < image.width_ * bytes || static_cast<uint64_t>(image.step_) * image.height_ > image.data_._length)
    throw InputError("image.data", toText(image.data_._length) + " bytes",
                     "too short for " + toText(image.height_) + " rows of step " + toText(image.step_));
  if (image.is_bigendian_) throw InputError("image.is_bigendian", "1", "big-endian depth is not supported");
  DepthImage d(static_cast<int>(image.width_), static_cast<int>(image.height_));
  for (uint32_t v = 0; v < image.height_; ++v) {
    const uint8_t* row = image.data_._buffer + static_cast<size_t>(v) * image.step_;
    for (uint32_t u = 0; u < image.width_; ++u) {
      float z;
      if (bytes == 4) {
        std::memcpy(&z, row + 4 * u, 4);
      } else {
        uint16_t mm;
        std::memcpy(&mm, row + 2 * u, 2);
        z = mm * 1e-3f;
      }
      d.at(static_cast<int>(u), static_cast<int>(v)) = std::isfinite(z) && z > 0 ? z : 0.f;
    }
  }
  return d;
}

CameraIntrinsics intrinsicsFromMsg(const sensor_msgs_msg_dds__CameraInfo_& info) {
  CameraIntrinsics k;
  k.width_px = static_cast<int>(std::min<uint32_t>(info.width_, 1u << 30));
  k.height_px = static_cast<int>(std::min<uint32_t>(info.height_, 1u << 30));
  // ROS K = [fx 0 cx; 0 fy cy; 0 0 1] with pixel centres at integers: +0.5 for plan3d's.
  k.fx_px = info.k_[0];
  k.fy_px = info.k_[4];
  k.cx_px = info.k_[2] + 0.5;
  k.cy_px = info.k_[5] + 0.5;
  k.check("camera_info");
  return k;
}

Eigen::Isometry3d poseFromMsg(const geometry_msgs_msg_dds__Pose_& p, const std::string& field) {
  const Eigen::Quaterniond q(p.orientation_.w_, p.orientation_.x_, p.orientation_.y_, p.orientation_.z_);
  if (!(std::abs(q.norm() - 1.0) < 1e-3)) throw InputError(field + ".orientation", toText(q.norm()), "must be a unit quaternion");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = fromMsg(p.position_);
  if (!t.translation().allFinite()) throw InputError(field + ".position", "non-finite", "must be finite");
  return t;
}

PosedDepth fromMsgs(const sensor_msgs_msg_dds__Image_& image, const sensor_msgs_msg_dds__CameraInfo_& info,
                    const geometry_msgs_msg_dds__PoseStamped_& pose, uint64_t max_pixels) {
  PosedDepth d;
  d.depth = depthFromMsg(image, max_pixels);
  d.intrinsics = intrinsicsFromMsg(info);
  if (d.intrinsics.width_px != d.depth.width_px || d.intrinsics.height_px != d.depth.height_px)
    throw InputError("camera_info.width", toText(info.width_) + "x" + toText(info.height_), "differs from the image's size");
  d.world_from_camera = poseFromMsg(pose.pose_, "pose");
  return d;
}

void toMsgs(const PosedDepth& d, sensor_msgs_msg_dds__Image_* image, sensor_msgs_msg_dds__CameraInfo_* info,
            geometry_msgs_msg_dds__PoseStamped_* pose) {
  setHeader(&image->header_, "camera");
  image->height_ = static_cast<uint32_t>(d.depth.height_px);
  image->width_ = static_cast<uint32_t>(d.depth.width_px);
  image->encoding_ = dupString("32FC1");
  image->is_bigendian_ = 0;
  image->step_ = image->width_ * 4;
  std::string bytes(d.depth.depth_m.size() * 4, '\0');
  std::memcpy(bytes.data(), d.depth.depth_m.data(), bytes.size());
  toMsg(bytes, &image->data_);
  setHeader(&info->header_, "camera");
  info->header_.stamp_ = image->header_.stamp_;
  info->width_ = image->width_;
  info->height_ = image->height_;
  info->distortion_model_ = dupString("plumb_bob");
  allocSequence<dds_sequence_double, double>(info->d_, 5);
  std::memset(info->k_, 0, sizeof(info->k_));
  info->k_[0] = d.intrinsics.fx_px;
  info->k_[2] = d.intrinsics.cx_px - 0.5;
  info->k_[4] = d.intrinsics.fy_px;
  info->k_[5] = d.intrinsics.cy_px - 0.5;
  info->k_[8] = 1;
  std::memset(info->r_, 0, sizeof(info->r_));
  info->r_[0] = info->r_[4] = info->r_[8] = 1;
  std::memset(info->p_, 0, sizeof(info->p_));
  info->p_[0] = info->k_[0];
  info->p_[2] = info->k_[2];
  info->p_[5] = info->k_[4];
  info->p_[6] = info->k_[5];
  info->p_[10] = 1;
  setHeader(&pose->header_, "world");
  pose->header_.stamp_ = image->header_.stamp_;
  toMsg(Vec3(d.world_from_camera.translation()), &pose->pose_.position_);
  const Eigen::Quaterniond q(d.world_from_camera.linear());
  pose->pose_.orientation_ = {q.x(), q.y(), q.z(), q.w()};
}

ScanPoints fromMsg(const sensor_msgs_msg_dds__PointCloud2_& c, const Vec3& origin, uint64_t max_points) {
  int off[3] = {-1, -1, -1};
  for (uint32_t i = 0; i < c.fields_._length; ++i) {
    const auto& f = c.fields_._buffer[i];
    const std::string name = str(f.name_);
    const int axis = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
    if (axis < 0) continue;
    if (f.datatype_ != 7 || f.count_ != 1)  // FLOAT32
      throw InputError("points.fields." + name, "datatype " + toText(int(f.datatype_)), "must be FLOAT32 (7), count 1");
    off[axis] = static_cast<int>(f.offset_);
  }
  for (int a = 0; a < 3; ++a)
    if (off[a] < 0) throw InputError("points.fields", "missing x, y or z", "needs float32 x, y and z");
  if (c.is_bigendian_) throw InputError("points.is_bigendian", "true", "big-endian clouds are not supported");
  const uint64_t n = static_cast<uint64_t>(c.width_) * c.height_;
  if (n > max_points)
    throw InputError("points.width", toText(c.width_) + "x" + toText(c.height_) + " = " + toText(n) + " points",
                     "more than max_cloud_points = " + toText(max_points));
  if (c.point_step_ < 12) throw InputError("points.point_step", toText(c.point_step_), "must be at least 12 (x, y, z)");
  // n * point_step can wrap (found by fuzzing: a reserve of 2^60 bytes); compare by division.
  if (n > c.data_._length / c.point_step_)
    throw InputError("points.data", toText(c.data_._length) + " bytes",
                     "too short for " + toText(c.width_) + "x" + toText(c.height_) + " points of " +
                         toText(c.point_step_) + " bytes");
  for (int a = 0; a < 3; ++a)
    if (static_cast<uint32_t>(off[a]) + 4 > c.point_step_)
      throw InputError("points.fields", "offset " + toText(off[a]), "beyond point_step " + toText(c.point_step_));
  ScanPoints s;
  s.origins_m.push_back(origin.cast<float>());
  s.points_m.reserve(n);
  for (uint64_t i = 0; i < n; ++i) {
    float xyz[3];
    for (int a = 0; a < 3; ++a) std::memcpy(&xyz[a], c.data_._buffer + i * c.point_step_ + off[a], 4);
    if (std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]))
      s.points_m.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  return s;
}

void toMsg(const std::vector<Eigen::Vector3f>& pts, sensor_msgs_msg_dds__PointCloud2_* out) {
  setHeader(&out->header_, "world");
  out->height_ = 1;
  out->width_ = static_cast<uint32_t>(pts.size());
  allocSequence<dds_sequence_sensor_msgs_msg_dds__PointField_, sensor_msgs_msg_dds__PointField_>(out->fields_, 3);
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) out->fields_._buffer[a] = {dupString(names[a]), static_cast<uint32_t>(4 * a), 7, 1};
  out->is_bigendian_ = false;
  out->point_step_ = 12;
  out->row_step_ = 12 * out->width_;
  std::string bytes(pts.size() * 12, '\0');
  for (size_t i = 0; i < pts.size(); ++i) std::memcpy(bytes.data() + 12 * i, pts[i].data(), 12);
  toMsg(bytes, &out->data_);
  out->is_dense_ = true;
}

void toMsg(const ViewObservations& o, plan3d_msgs_msg_dds__ScoredView_* out) {
  out->discount_ = o.discount();
  toMsg(std::string(o.encodedVoxels().begin(), o.encodedVoxels().end()), &out->voxels_);
  toMsg(std::string(o.encodedCoarse().begin(), o.encodedCoarse().end()), &out->coarse_);
}

ViewObservations fromMsg(const plan3d_msgs_msg_dds__ScoredView_& v, size_t surface_voxels, double discount,
                         const std::string& field) {
  if (v.voxels_._length > 0 && v.voxels_._buffer == nullptr) throw InputError(field + ".voxels", toText(v.voxels_._length) + " bytes", "no data");
  if (v.coarse_._length > 0 && v.coarse_._buffer == nullptr) throw InputError(field + ".coarse", toText(v.coarse_._length) + " bytes", "no data");
  if (v.discount_ != static_cast<float>(discount))
    throw InputError(field + ".discount", toText(v.discount_), "differs from the job's " + toText(discount));
  std::vector<uint8_t> voxels(v.voxels_._buffer, v.voxels_._buffer + v.voxels_._length);
  std::vector<uint8_t> coarse(v.coarse_._buffer, v.coarse_._buffer + v.coarse_._length);
  ViewObservations o;
  try {
    o = ViewObservations::fromEncoded(std::move(voxels), std::move(coarse), v.discount_);
  } catch (const std::exception& e) {
    throw InputError(field, "encoded data", e.what());
  }
  // Ids index the objective's per-voxel arrays: one past the surface is a write past them.
  uint32_t beyond = 0;
  bool ok = true;
  o.forEachVoxel([&](uint32_t id, float) {
    if (ok && id >= surface_voxels) {
      ok = false;
      beyond = id;
    }
  });
  if (!ok)
    throw InputError(field + ".voxels", "id " + toText(beyond),
                     "beyond the job's " + toText(surface_voxels) + " surface voxels");
  return o;
}

void toMsg(const TriangleMesh& mesh, plan3d_msgs_msg_dds__ScoringJob_* out) {
  allocSequence<dds_sequence_float, float>(out->mesh_vertices_, 3 * mesh.vertices_m.size());
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i)
    for (int a = 0; a < 3; ++a) out->mesh_vertices_._buffer[3 * i + a] = mesh.vertices_m[i][a];
  allocSequence<dds_sequence_uint32, uint32_t>(out->mesh_triangles_, 3 * mesh.triangles.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int a = 0; a < 3; ++a) out->mesh_triangles_._buffer[3 * i + a] = mesh.triangles[i][a];
}

void toMsg(const InfoParams& params, plan3d_msgs_msg_dds__ScoringJob_* out) {
  out->width_ = static_cast<uint32_t>(params.camera.width_px);
  out->height_ = static_cast<uint32_t>(params.camera.height_px);
  out->focal_px_ = params.camera.fx_px;
  out->params_ = dupString(optionsToJson(params).dump());
}

InfoParams infoParamsFromMsg(const plan3d_msgs_msg_dds__ScoringJob_& job) {
  InfoParams p;
  if (job.width_ == 0 || job.height_ == 0 || job.width_ > 8192 || job.height_ > 8192)
    throw InputError("scoring_job.width", toText(job.width_) + "x" + toText(job.height_),
                     "width and height must both be within [1, 8192]");
  requirePositive(job.focal_px_, "scoring_job.focal_px");
  p.camera = CameraIntrinsics::make(static_cast<int>(job.width_), static_cast<int>(job.height_), job.focal_px_);
  const std::string text = str(job.params_);
  if (text.size() > 65536) throw InputError("scoring_job.params", toText(text.size()) + " bytes", "at most 65536");
  optionsFromJson(parseJson(text, "scoring_job.params"), p, "scoring_job.params");
  p.check();
  return p;
}

TriangleMesh meshFromMsg(const plan3d_msgs_msg_dds__ScoringJob_& job) {
  TriangleMesh mesh;
  if (job.mesh_vertices_._length % 3 || job.mesh_triangles_._length % 3)
    throw InputError("scoring_job.mesh", "length", "vertices and triangles come in threes");
  for (uint32_t i = 0; i < job.mesh_vertices_._length; i += 3)
    mesh.vertices_m.emplace_back(job.mesh_vertices_._buffer[i], job.mesh_vertices_._buffer[i + 1],
                                 job.mesh_vertices_._buffer[i + 2]);
  for (uint32_t i = 0; i < job.mesh_triangles_._length; i += 3) {
    std::array<uint32_t, 3> t = {job.mesh_triangles_._buffer[i], job.mesh_triangles_._buffer[i + 1],
                                 job.mesh_triangles_._buffer[i + 2]};
    for (uint32_t k : t)
      if (k >= mesh.vertices_m.size()) throw InputError("scoring_job.mesh_triangles", toText(k), "names no vertex");
    mesh.triangles.push_back(t);
  }
  return mesh;
}

}  // namespace plan3d::dds
