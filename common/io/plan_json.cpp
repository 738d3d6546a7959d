#include "io/plan_json.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"

namespace plan3d {

Json planToJson(const Plan& plan, const std::vector<std::string>& check_errors) {
  Json j;
  j["schema"] = "plan3d.plan";
  j["version"] = kPlanSchemaVersion;
  j["method"] = plan.method;
  j["seed"] = plan.seed;
  j["status"] = toString(plan.status);
  j["budget"] = {{"kind", plan.budget.kind == Budget::Kind::kDistance ? "distance" : "time"},
                 {"value", plan.budget.value},
                 {"unit", plan.budget.unit()}};
  j["length_m"] = plan.length_m;
  j["flight_time_s"] = plan.flight_time_s;
  j["total_time_s"] = plan.total_time_s;
  j["objective"] = plan.objective;
  j["objective_model"] = plan.objective_model;
  j["captures"] = plan.captures();
  j["roi_voxels"] = {{"nonfree", plan.roi_voxels},
                     {"surface", plan.surface_voxels},
                     {"observed", plan.roi_voxels_observed},
                     {"observed_share", plan.surface_voxels ? double(plan.roi_voxels_observed) / plan.surface_voxels : 0.0}};
  j["planning_s"] = plan.planning_s;
  j["evaluations"] = plan.evaluations;
  if (plan.origin) j["origin"] = toJson(*plan.origin);
  Json views = Json::array();
  for (const PlanViewpoint& v : plan.viewpoints) {
    Json e = toJson(v.pose);
    e["type"] = toString(v.type);
    e["information"] = v.information;
    e["node"] = v.node;
    views.push_back(e);
  }
  j["viewpoints"] = views;
  Json segs = Json::array();
  for (size_t i = 0; i < plan.segments.size(); ++i) {
    Json pts = Json::array();
    double len = 0;
    for (size_t k = 0; k < plan.segments[i].size(); ++k) {
      pts.push_back(toJson(plan.segments[i][k]));
      if (k > 0) len += (plan.segments[i][k] - plan.segments[i][k - 1]).norm();
    }
    segs.push_back({{"from", i}, {"to", i + 1}, {"length_m", len}, {"points", pts}});
  }
  j["segments"] = segs;
  j["check"] = {{"ok", check_errors.empty()}, {"errors", check_errors}};
  return j;
}

namespace {

// A string member, or `fallback` where it is absent; any other type is an error naming it.
std::string stringMember(const Json& j, const char* key, const std::string& fallback, const std::string& field) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_string()) throw InputError(field + "." + key, it->dump(), "must be a string");
  return it->get_ref<const std::string&>();
}

// A number member, or `fallback` where it is absent; any other type is an error naming it
// (nlohmann's value() would throw its own type_error, which names neither).
double numberMember(const Json& j, const char* key, double fallback, const std::string& field) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_number()) throw InputError(field + "." + key, it->dump().substr(0, 80), "must be a number");
  return it->get<double>();
}

}  // namespace

Plan planFromJson(const Json& j, const std::string& field) {
  if (!j.is_object()) throw InputError(field, "not an object", "a plan file is a JSON object");
  if (const std::string schema = stringMember(j, "schema", "missing", field); schema != "plan3d.plan")
    throw InputError(field + ".schema", schema, "must be \"plan3d.plan\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() > kPlanSchemaVersion)
    throw InputError(field + ".version", j.contains("version") ? j["version"].dump() : "missing",
                     "must be an integer <= " + toText(kPlanSchemaVersion));
  Plan plan;
  plan.method = stringMember(j, "method", "", field);
  plan.seed = stringMember(j, "seed", plan.method, field);
  if (j.contains("budget") && j["budget"].is_object()) {
    plan.budget.kind = stringMember(j["budget"], "kind", "distance", field + ".budget") == "time" ? Budget::Kind::kTime : Budget::Kind::kDistance;
    plan.budget.value = numberMember(j["budget"], "value", 0.0, field + ".budget");
  }
  plan.length_m = numberMember(j, "length_m", 0.0, field);
  plan.objective = numberMember(j, "objective", 0.0, field);
  // Plans written before best views became the default have no model: theirs was the paper's.
  plan.objective_model = stringMember(j, "objective_model", "paper", field);
  // Plans made on a site without an origin, or before plans carried it, have none.
  if (j.contains("origin")) plan.origin = geoOriginFromJson(j["origin"], field + ".origin");
  if (!j.contains("viewpoints") || !j["viewpoints"].is_array())
    throw InputError(field + ".viewpoints", "missing", "must be an array");
  const Json& views = j["viewpoints"];
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string f = field + ".viewpoints[" + toText(i) + "]";
    PlanViewpoint v;
    v.pose = viewPoseFromJson(views[i], f);
    const std::string type = stringMember(views[i], "type", "capture", f);
    if (type == "capture") {
      v.type = PlanViewpoint::Type::kCapture;
    } else if (type == "matching") {
      v.type = PlanViewpoint::Type::kMatching;
    } else if (type == "home") {
      v.type = PlanViewpoint::Type::kHome;
    } else {
      throw InputError(f + ".type", type, "must be capture, matching or home");
    }
    v.information = numberMember(views[i], "information", 0.0, f);
    // The graph node: meaningful only against the graph the plan was made on (whoever uses it
    // checks it there); here only that it is a node id.
    const double node = numberMember(views[i], "node", 0.0, f);
    if (!(node >= 0 && node <= 4294967295.0) || node != std::floor(node))
      throw InputError(f + ".node", views[i]["node"].dump(), "must be an integer in [0, 2^32)");
    v.node = static_cast<uint32_t>(node);
    plan.viewpoints.push_back(v);
  }
  if (j.contains("segments") && j["segments"].is_array()) {
    for (size_t i = 0; i < j["segments"].size(); ++i) {
      const std::string f = field + ".segments[" + toText(i) + "]";
      const Json& seg_json = j["segments"][i];
      if (!seg_json.is_object()) throw InputError(f, seg_json.dump().substr(0, 80), "must be an object");
      const Json pts = seg_json.contains("points") ? seg_json["points"] : Json::array();
      if (!pts.is_array()) throw InputError(f + ".points", pts.dump().substr(0, 80), "must be an array");
      std::vector<Vec3> seg;
      for (size_t k = 0; k < pts.size(); ++k)
        seg.push_back(vec3FromJson(pts[k], field + ".segments[" + toText(i) + "].points[" + toText(k) + "]"));
      plan.segments.push_back(seg);
    }
  }
  return plan;
}

Plan loadPlan(const std::string& path) { return planFromJson(parseJson(readFile(path, "plan"), path), path); }

}  // namespace plan3d
