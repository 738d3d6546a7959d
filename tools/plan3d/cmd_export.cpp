// plan3d export: a checked plan as a mission (QGroundControl .plan, MAVLink WPL) or a map layer
// (KML, GeoJSON, CSV) in WGS84. plan3d pattern: the initial overhead pattern as such a mission.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "core/files.hpp"
#include "geo/geo_site.hpp"
#include "geo/mission.hpp"
#include "io/options_json.hpp"
#include "io/plan_json.hpp"

namespace plan3d::cli {
namespace {

// The format from --format, else from the file's extension (.plan .waypoints/.txt .kml .geojson .csv).
ExportFormat formatFor(const std::string& format, const std::string& out) {
  if (!format.empty()) return exportFormatFromName(format);
  const size_t dot = out.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : out.substr(dot + 1);
  if (ext == "plan") return ExportFormat::kQgc;
  if (ext == "waypoints" || ext == "txt" || ext == "mission") return ExportFormat::kWpl;
  if (ext == "kml") return ExportFormat::kKml;
  if (ext == "geojson") return ExportFormat::kGeoJson;
  if (ext == "csv") return ExportFormat::kCsv;
  throw InputError("format", "missing", "give --format qgc|wpl|kml|geojson|csv (the file name " + out + " does not say)");
}

const GeoOrigin& requireOrigin(const Job& job, const SiteOptions& site) {
  if (!job.origin)
    throw InputError(site.site_file.empty() ? "site" : site.site_file + ".origin", "missing",
                     "an export needs the site's WGS84 origin: add \"origin\": {\"latitude_deg\", \"longitude_deg\", "
                     "\"height_m\"} to the site file (docs/FORMATS.md)");
  return *job.origin;
}

// The plan's origin is where its positions are (the one source); its site's, if it has one,
// must be the same point. A plan without one (made on a site without an origin, or before plans
// carried it) takes its site's.
GeoOrigin exportOrigin(const Plan& plan, const std::string& plan_file, const Job& job, const SiteOptions& site) {
  if (!plan.origin) return requireOrigin(job, site);
  if (job.origin && !sameOrigin(*plan.origin, *job.origin))
    throw InputError(plan_file + ".origin", originText(*plan.origin),
                     "differs from the site's origin (" + originText(*job.origin) +
                         (site.site_file.empty() ? "" : ", " + site.site_file) +
                         "): the plan was made in another frame; export it with the site it was planned on");
  return *plan.origin;
}

void report(const Mission& m, const std::string& out, ExportFormat format) {
  for (const std::string& w : m.warnings) std::fprintf(stderr, "export: warning: %s\n", w.c_str());
  size_t captures = 0;
  for (const MissionWaypoint& w : m.waypoints)
    captures += w.action == MissionWaypoint::Action::kCapture || w.action == MissionWaypoint::Action::kMatch;
  char line[512];
  std::snprintf(line, sizeof(line), "export: %zu waypoints (%zu with a picture), %zu mission items, home %.7f, %.7f; wrote %s (%s)",
                m.waypoints.size(), captures, m.items.size(), m.home.latitude_deg, m.home.longitude_deg, out.c_str(),
                format == ExportFormat::kQgc       ? "QGroundControl plan"
                : format == ExportFormat::kWpl     ? "QGC WPL 110"
                : format == ExportFormat::kKml     ? "KML"
                : format == ExportFormat::kGeoJson ? "GeoJSON"
                                                   : "CSV");
  say(line);
}

struct ExportArgs {
  std::string plan_file;
  SiteOptions site;
  std::string format;
  std::string out;
};

void runExport(const ExportArgs& a, const CLI::App& cmd) {
  const ExportFormat format = formatFor(a.format, a.out);
  const Json j = parseJson(readFile(a.plan_file, "plan"), a.plan_file);
  // Only a plan that passed its safety recheck becomes a mission.
  const Json* check = j.is_object() && j.contains("check") ? &j["check"] : nullptr;
  if (!check || !check->is_object() || !check->contains("ok") || !(*check)["ok"].is_boolean())
    throw InputError(a.plan_file + ".check.ok", "missing", "the plan has no recheck result: re-plan with plan3d plan");
  if (!(*check)["ok"].get<bool>()) {
    std::string errors;
    if (check->contains("errors") && (*check)["errors"].is_array())
      for (const Json& e : (*check)["errors"]) errors += "; " + (e.is_string() ? e.get<std::string>() : e.dump());
    throw InputError(a.plan_file + ".check.ok", "false", "the plan failed its safety recheck, it is not exported" + errors);
  }
  const Plan plan = planFromJson(j, a.plan_file);
  // The site and trajectory model the plan was made with, unless the command line gives others.
  SiteOptions site = a.site;
  PlanJobOptions planned;
  if (j.contains("options") && j["options"].is_object()) {
    const Json& o = j["options"];
    if (o.contains("prepare") && o["prepare"].is_object() && o["prepare"].contains("site")) {
      // The recorded site options, with what this command line gives over them.
      Json merged = o["prepare"]["site"];
      const Json given = optionsToJson(a.site);
      SiteOptions keys;
      keys.fields([&](const Field& f, auto&) {
        if (f.flag[0] != '\0' && cmd.count(std::string("--") + f.flag) > 0) merged[f.key] = given[f.key];
      });
      // A site file given here is the site, in place of the one the request sent (a DDS plan's).
      if (cmd.count("--site") > 0) merged["inline_site"] = nullptr;
      optionsFromJson(merged, site, a.plan_file + ".options.prepare.site");
    }
    if (o.contains("plan")) optionsFromJson(o["plan"], planned, a.plan_file + ".options.plan");
  }
  const Job job = loadJob(site);
  const Mission m =
      buildMission(plan, job.missionSite(), exportOrigin(plan, a.plan_file, job, site), planned.assembly.trajectory);
  writeMission(m, format, a.out);
  report(m, a.out, format);
}

struct PatternArgs {
  SiteOptions site;
  ScanOptions scan;
  DroneModel drone;
  MotionParams motion;
  TrajectoryParams trajectory;
  std::string format;
  std::string out = "out/initial.plan";
  std::string plan_json;
};

void runPattern(const PatternArgs& a, const CLI::App& cmd) {
  const ExportFormat format = formatFor(a.format, a.out);
  // A real site (its file gives the ROI, no --scene): no mesh, so no built-in scene is checked
  // against; the first flight is the one that maps it.
  const bool real_site = cmd.count("--scene") == 0 && !a.site.site_file.empty() && loadGeoSite(a.site.site_file).has_roi;
  const Job job = real_site ? loadSiteJob(a.site, a.site.site_file) : loadJob(a.site);
  const GeoOrigin& origin = requireOrigin(job, a.site);
  const PatternPlan p = initialPatternPlan(job, a.scan, a.drone, a.trajectory, a.motion.check_step_m);
  if (!a.plan_json.empty()) {
    Json pj = planToJson(p.plan, p.check_errors);
    pj["options"] = {{"prepare", {{"site", optionsToJson(a.site)}}}};
    writeJsonFile(a.plan_json, pj);
  }
  if (!p.check_errors.empty()) {
    for (const auto& e : p.check_errors) std::fprintf(stderr, "check: %s\n", e.c_str());
    throw std::runtime_error("the " + p.pattern + " pattern failed its check: no mission written");
  }
  const Mission m = buildMission(p.plan, job.missionSite(), origin, a.trajectory);
  writeMission(m, format, a.out);
  char line[256];
  std::snprintf(line, sizeof(line), "pattern: %s, %zu views, %.0f m, %.0f s with %.0f s per view; check ok",
                p.pattern.c_str(), p.plan.viewpoints.size() > 1 ? p.plan.viewpoints.size() - 1 : p.plan.viewpoints.size(),
                p.plan.length_m, p.plan.total_time_s, a.trajectory.view_time_s);
  say(line);
  report(m, a.out, format);
}

}  // namespace

void addExportCommands(CLI::App& app) {
  {
    auto a = std::make_shared<ExportArgs>();
    CLI::App* cmd = app.add_subcommand(
        "export", "Write a checked plan as a mission or map layer in WGS84: qgc (.plan), wpl, kml, geojson, csv");
    cmd->add_option("--plan", a->plan_file, "plan file (plan.json; its recheck must have passed)")->required();
    bindFields(*cmd, a->site);
    cmd->add_option("--format", a->format, "qgc|wpl|kml|geojson|csv; default: from --out's extension")
        ->check(CLI::IsMember({"qgc", "wpl", "kml", "geojson", "csv"}));
    cmd->add_option("--out", a->out, "file to write (atomically)")->required();
    cmd->callback([a, cmd] { runExport(*a, *cmd); });
  }
  {
    auto a = std::make_shared<PatternArgs>();
    CLI::App* cmd = app.add_subcommand(
        "pattern", "Write the initial overhead pattern (circle or meander) as a checked mission: the first flight");
    bindFields(*cmd, a->site);
    bindFields(*cmd, a->scan, {"pattern", "views", "radius_m", "altitude_m", "extent_m"});
    bindFields(*cmd, a->drone);
    bindFields(*cmd, a->motion, {"check_step_m"});
    bindFields(*cmd, a->trajectory);
    cmd->add_option("--format", a->format, "qgc|wpl|kml|geojson|csv; default: from --out's extension")
        ->check(CLI::IsMember({"qgc", "wpl", "kml", "geojson", "csv"}));
    cmd->add_option("--out", a->out, "mission file to write (atomically)")->capture_default_str();
    cmd->add_option("--plan-json", a->plan_json, "also write the pattern as plan.json (with its check)");
    cmd->callback([a, cmd] { runPattern(*a, *cmd); });
  }
}

}  // namespace plan3d::cli
