#pragma once
/// A checked plan as a flyable mission in WGS84, and its exports: QGroundControl .plan, MAVLink
/// plain-text mission (QGC WPL 110), KML, GeoJSON and CSV.
///
/// Conventions (MAVLink / QGroundControl): altitudes relative to the home position
/// (MAV_FRAME_GLOBAL_RELATIVE_ALT = 3); headings are compass headings (0 = north, clockwise);
/// gimbal pitch is MAVLink's (0 = level, negative = down, -90 = nadir). Home is on the ground
/// (the site's ground_z_m) below the plan's home viewpoint, else below its first viewpoint.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "geo/enu.hpp"
#include "planning/plan.hpp"
#include "planning/trajectory.hpp"

namespace plan3d {

/// MAVLink numbers used (common.xml).
namespace mav {
constexpr uint16_t kNavWaypoint = 16, kNavReturnToLaunch = 20, kNavLand = 21, kNavTakeoff = 22,
                   kDoChangeSpeed = 178, kDoMountControl = 205, kImageStartCapture = 2000;
constexpr uint8_t kFrameGlobal = 0, kFrameMission = 2, kFrameGlobalRelativeAlt = 3;
constexpr int kMountModeMavlinkTargeting = 2;
}  // namespace mav

/// One vertex of the flown path (every vertex of every checked segment).
struct MissionWaypoint {
  enum class Action { kTakeoff, kPass, kCapture, kMatch, kLand };
  Action action = Action::kPass;
  Vec3 local_m;                 ///< ENU at the site's origin
  GeoPoint geo;                 ///< WGS84 (ellipsoidal height)
  double altitude_above_home_m = 0;  ///< ellipsoidal height minus home's
  double heading_deg = 0;       ///< compass
  double gimbal_pitch_deg = 0;  ///< captures and matching views; else the travel's pitch 0
  double hold_s = 0;
  int viewpoint = -1;           ///< the plan's viewpoint index, or -1 between them
};
const char* toString(MissionWaypoint::Action a);

/// A MAVLink mission item as QGC and the WPL format store it.
struct MissionItem {
  uint16_t command = 0;
  uint8_t frame = mav::kFrameGlobalRelativeAlt;
  std::array<double, 7> params{};  ///< NaN: "unchanged" (QGC writes null)
  bool auto_continue = true;
};

/// A zone for the exports: footprint in WGS84, floor/ceiling above home.
struct MissionZone {
  std::string role;  ///< "roi", "no_fly" or "flight_area"
  std::vector<GeoPoint> footprint;
  double floor_above_home_m = 0, ceiling_above_home_m = 0;
  bool in_geofence = true;  ///< a no-fly zone the path passes over is left out of the 2D fence
};

struct Mission {
  GeoOrigin origin;
  GeoPoint home;  ///< on the ground
  double cruise_speed_m_s = 0, hover_speed_m_s = 0;
  std::vector<MissionWaypoint> waypoints;  ///< takeoff, the path, land
  std::vector<MissionItem> items;          ///< after the home position
  std::vector<MissionZone> zones;          ///< roi, flight area (or the flight box), no-fly zones
  std::vector<std::string> warnings;
};

/// What the exports show of a site: its ROI, flight space with the zones it drew, and its flight
/// area's footprint (empty: the flight box is the area).
struct MissionSite {
  Region roi;
  FlightSpace space;
  std::vector<Vec2> flight_area_m;
};

/// The flown path of a plan in WGS84 (at `frame`): every viewpoint and, between them, every inner
/// vertex of its checked segment, in flight order (so RRT* detours are there as checked); captures
/// and matching views with their heading, gimbal pitch and a hold of view_time_s, the others
/// (home, pass-through vertices) facing where they go next with no pitch (NaN). No take-off or
/// landing; altitude_above_home_m is 0. Throws InputError("plan.segments...") if the segments do
/// not join the viewpoints end to end. Thread-safe.
std::vector<MissionWaypoint> flownPath(const Plan& plan, const EnuFrame& frame, double view_time_s);

/// Builds the mission of a plan. The plan must be complete and rechecked (its segments join its
/// viewpoints end to end); throws InputError("plan.segments...") if they do not. Thread-safe.
Mission buildMission(const Plan& plan, const MissionSite& site, const GeoOrigin& origin,
                     const TrajectoryParams& trajectory);

enum class ExportFormat { kQgc, kWpl, kKml, kGeoJson, kCsv };
/// "qgc" | "wpl" | "kml" | "geojson" | "csv"; throws InputError("format", ...) otherwise.
ExportFormat exportFormatFromName(const std::string& name);
/// Writes the mission in the format, atomically (a failure leaves no file).
void writeMission(const Mission& mission, ExportFormat format, const std::string& path);
/// The mission's text in the format (what writeMission writes).
std::string missionText(const Mission& mission, ExportFormat format);

}  // namespace plan3d
