#include "services/requests.hpp"

#include <cmath>

#include "core/error.hpp"
#include "geo/geo_site.hpp"
#include "io/options_json.hpp"
#include "services/dds/convert.hpp"

namespace plan3d::services {
namespace {

// Settings of the options JSON that a request must not carry: files on the service's machine,
// and what the typed fields say (one source for each).
void refuseKeys(const Json& options) {
  struct Refused {
    const char* path[3];
    const char* reason;
  };
  static const Refused refused[] = {
      {{"prepare", "map_file", nullptr}, "files are the service's own"},
      {{"prepare", "graph_file", nullptr}, "files are the service's own"},
      {{"prepare", "site", "site_file"}, "files are the service's own"},
      {{"prepare", "scan", "colmap_workspace"}, "files are the service's own"},
      {{"prepare", "scan", "colmap_transform"}, "files are the service's own"},
      {{"prepare", "site", "scene"}, "set through request.scene"},
      {{"prepare", "site", "roi"}, "set through request.roi"},
      {{"prepare", "site", "no_fly"}, "set through request.no_fly"},
      {{"prepare", "site", "flight_bounds"}, "set through request.flight_min/flight_max"},
      {{"prepare", "site", "min_altitude_m"}, "set through request.min_altitude_m"},
      {{"prepare", "site", "inline_site"}, "set through request.site"},
      {{"plan", "method", nullptr}, "set through request.method"},
      {{"plan", "budget", nullptr}, "set through request.budget_kind and request.budget"},
      {{"plan", "home_m", nullptr}, "set through request.start"},
      {{"plan", "time_limit_s", nullptr}, "set through request.deadline_s"},
      {{"plan", "flown", nullptr}, "set through request.flown"},
  };
  for (const Refused& r : refused) {
    const Json* at = &options;
    std::string field = "request.options";
    bool present = true;
    for (const char* key : r.path) {
      if (!key) break;
      if (!at->is_object() || !at->contains(key)) {
        present = false;
        break;
      }
      at = &(*at)[key];
      field += std::string(".") + key;
    }
    if (present) throw InputError(field, at->dump().substr(0, 80), std::string("not accepted in a request: ") + r.reason);
  }
}

// The work a request may ask for (the service is shared).
void checkLimits(const PlanRequestOptions& o) {
  const GraphOptions& g = o.prepare.graph;
  checkGraphWork(g, o.prepare.scan.camera, "request.options.prepare.graph", "request.options.prepare.scan.camera");
  if (!isNormalsKeyword(g.normals))
    throw InputError("request.options.prepare.graph.normals", g.normals,
                     "must be initial-scan, scene or map (mesh files are the service's own)");
  if (o.prepare.scan.views > 10000)
    throw InputError("request.options.prepare.scan.views", toText(o.prepare.scan.views), "at most 10000");
}

}  // namespace

void checkGraphWork(const GraphOptions& graph, const CameraSettings& camera, const std::string& graph_field,
                    const std::string& camera_field) {
  if (graph.candidates.max_count > 100000)
    throw InputError(graph_field + ".candidates.max_count", toText(graph.candidates.max_count), "at most 100000");
  if (camera.width_px > 4096 || camera.height_px > 4096)
    throw InputError(camera_field, toText(camera.width_px) + "x" + toText(camera.height_px),
                     "width and height must both be at most 4096");
}

// The size of a request's site (placing it is quadratic in a polygon's vertices: the
// self-intersection check), before it is parsed further.
constexpr size_t kMaxSiteVertices = 10000, kMaxSiteZones = 1000;

void checkSiteSize(const Json& site, const std::string& field) {
  auto region = [](const Json& r, const std::string& at) {
    if (!r.is_object()) return;  // the site's reader names it
    for (const char* key : {"polygon_lonlat", "polygon"})
      if (r.contains(key) && r[key].is_array() && r[key].size() > kMaxSiteVertices)
        throw InputError(at + "." + key, toText(r[key].size()) + " vertices", "at most " + toText(kMaxSiteVertices));
  };
  if (!site.is_object()) return;
  if (site.contains("roi")) region(site["roi"], field + ".roi");
  if (site.contains("no_fly") && site["no_fly"].is_array()) {
    const Json& zones = site["no_fly"];
    if (zones.size() > kMaxSiteZones)
      throw InputError(field + ".no_fly", toText(zones.size()) + " zones", "at most " + toText(kMaxSiteZones) + " zones");
    for (size_t i = 0; i < zones.size(); ++i) region(zones[i], field + ".no_fly[" + toText(i) + "]");
  }
  if (site.contains("flight_space") && site["flight_space"].is_object() && site["flight_space"].contains("area"))
    region(site["flight_space"]["area"], field + ".flight_space.area");
}

PlanRequestOptions fromRequest(const plan3d_msgs_srv_dds__Plan_Request_& r) {
  PlanRequestOptions o;
  const std::string options_text = dds::str(r.options_);
  if (options_text.size() > 1 << 20)
    throw InputError("request.options", toText(options_text.size()) + " bytes", "at most 1 MiB");
  if (!options_text.empty()) {
    const Json options = parseJson(options_text, "request.options");
    refuseKeys(options);
    optionsFromJson(options, o, "request.options");
  }
  SiteOptions& site = o.prepare.site;
  site.scene = dds::str(r.scene_);
  if (site.scene.empty()) site.scene = SiteOptions{}.scene;
  // Large strings are surely not scene names: refuse before touching the file system.
  if (site.scene.size() > 4096) throw InputError("request.scene", toText(site.scene.size()) + " characters", "too long");
  if (r.has_roi_) site.roi = dds::fromMsg(r.roi_, "request.roi");
  if (r.no_fly_._length > 1000)
    throw InputError("request.no_fly", toText(r.no_fly_._length) + " zones", "at most 1000 zones");
  for (uint32_t i = 0; i < r.no_fly_._length; ++i)
    site.no_fly.push_back(dds::fromMsg(r.no_fly_._buffer[i], "request.no_fly[" + toText(i) + "]"));
  if (r.has_flight_box_) {
    Box3 b(dds::fromMsg(r.flight_min_), dds::fromMsg(r.flight_max_));
    b.check("request.flight_box");
    site.flight_bounds = b;
  }
  requireFinite(r.min_altitude_m_, "request.min_altitude_m");
  if (r.min_altitude_m_ >= 0) site.min_altitude_m = r.min_altitude_m_;

  const std::string kind = dds::str(r.budget_kind_);
  if (!kind.empty()) o.plan.budget.kind = enumFromName<Budget::Kind>(kind, "request.budget_kind");
  if (!std::isfinite(r.budget_)) throw InputError("request.budget", toText(r.budget_), "must be a finite number");
  if (!(r.budget_ > 0)) throw InputError("request.budget", toText(r.budget_), "must be greater than 0");
  if (r.budget_ > 1e6) throw InputError("request.budget", toText(r.budget_), "at most 1e6 (m or s)");
  o.plan.budget.value = r.budget_;
  if (!dds::str(r.method_).empty()) o.plan.method = dds::str(r.method_);
  findPlanMethod(o.plan.method, "request.method");
  if (r.has_start_) {
    const Vec3 s = dds::fromMsg(r.start_);
    if (!s.allFinite()) throw InputError("request.start", "non-finite", "must be finite");
    o.plan.home_m = s;
  }
  requireFinite(r.deadline_s_, "request.deadline_s");
  requireNonNegative(r.deadline_s_, "request.deadline_s");
  o.deadline_s = r.deadline_s_;
  o.plan.time_limit_s = r.deadline_s_;
  const std::string source = dds::str(r.map_source_);
  if (!source.empty()) o.map_source = enumFromName<MapSource>(source, "request.map_source");
  o.map_file = dds::str(r.map_file_);
  if (o.map_source == MapSource::kFile) {
    // A name in the planner's data folder, nothing else (no path, no way out of it).
    if (o.map_file.empty() || o.map_file.size() > 255 || o.map_file.find('/') != std::string::npos ||
        o.map_file.find('\\') != std::string::npos || o.map_file[0] == '.')
      throw InputError("request.map_file", o.map_file.substr(0, 80),
                       "must be the name of a map file in the planner's data folder (no path)");
  } else if (!o.map_file.empty()) {
    throw InputError("request.map_file", o.map_file.substr(0, 80), "is only for map_source file");
  }
  if (o.map_source != MapSource::kScene && !dds::str(r.scene_).empty())
    throw InputError("request.scene", dds::str(r.scene_).substr(0, 80),
                     "is only for map_source scene (a " + std::string(enumName(o.map_source)) + " map has no scene)");
  const std::string site_text = dds::str(r.site_);
  if (!site_text.empty()) {
    if (site_text.size() > 1 << 20) throw InputError("request.site", toText(site_text.size()) + " bytes", "at most 1 MiB");
    Json given = parseJson(site_text, "request.site");
    checkSiteSize(given, "request.site");
    // Placed here, at the boundary, when it can be: with its own origin, or on a scene (whose frame
    // is the site's). A live or saved map's site without one is placed in the planner's frame
    // when the request is prepared (PlannerService::prepare).
    if (!given.is_object() || given.contains("origin") || o.map_source == MapSource::kScene)
      (void)geoSiteFromJson(given, "request.site");
    site.inline_site = std::move(given);
  }
  if (r.flown_._length > 100000) throw InputError("request.flown", toText(r.flown_._length) + " views", "at most 100000");
  for (uint32_t i = 0; i < r.flown_._length; ++i)
    o.plan.flown.push_back(dds::fromMsg(r.flown_._buffer[i], "request.flown[" + toText(i) + "]"));
  checkLimits(o);
  o.prepare.check();
  o.plan.check();
  return o;
}

void toRequest(const PlanRequestOptions& o, dds::Owned<plan3d_msgs_srv_dds__Plan_Request_>& out) {
  const SiteOptions& site = o.prepare.site;
  out->scene_ = dds::dupString(o.map_source == MapSource::kScene ? site.scene : "");  // a site has no scene
  out->has_roi_ = site.roi.has_value();
  if (site.roi) dds::toMsg(*site.roi, &out->roi_);
  dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__Region_, plan3d_msgs_msg_dds__Region_>(out->no_fly_,
                                                                                               site.no_fly.size());
  for (size_t i = 0; i < site.no_fly.size(); ++i) dds::toMsg(site.no_fly[i], &out->no_fly_._buffer[i]);
  out->has_flight_box_ = site.flight_bounds.has_value();
  if (site.flight_bounds) {
    dds::toMsg(site.flight_bounds->min_m, &out->flight_min_);
    dds::toMsg(site.flight_bounds->max_m, &out->flight_max_);
  }
  out->min_altitude_m_ = site.min_altitude_m.value_or(-1.0);
  out->budget_kind_ = dds::dupString(enumName(o.plan.budget.kind));
  out->budget_ = o.plan.budget.value;
  out->method_ = dds::dupString(o.plan.method);
  out->has_start_ = o.plan.home_m.has_value();
  if (o.plan.home_m) dds::toMsg(*o.plan.home_m, &out->start_);
  out->deadline_s_ = o.deadline_s;
  // Everything else as its JSON form, less what the typed fields carry.
  Json options = optionsToJson(o);
  options["prepare"].erase("map_file");
  options["prepare"].erase("graph_file");
  Json& s = options["prepare"]["site"];
  for (const char* key : {"site_file", "inline_site", "scene", "roi", "no_fly", "flight_bounds", "min_altitude_m"})
    s.erase(key);
  options["prepare"]["scan"].erase("colmap_workspace");
  options["prepare"]["scan"].erase("colmap_transform");
  for (const char* key : {"method", "budget", "home_m", "time_limit_s", "flown"}) options["plan"].erase(key);
  out->options_ = dds::dupString(options.dump());
  out->map_source_ = dds::dupString(enumName(o.map_source));
  out->map_file_ = dds::dupString(o.map_file);
  out->site_ = dds::dupString(site.inline_site.is_null() ? "" : site.inline_site.dump());
  dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__ViewPose_, plan3d_msgs_msg_dds__ViewPose_>(out->flown_,
                                                                                                   o.plan.flown.size());
  for (size_t i = 0; i < o.plan.flown.size(); ++i) dds::toMsg(o.plan.flown[i], &out->flown_._buffer[i]);
}

}  // namespace plan3d::services
