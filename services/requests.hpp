#pragma once
/// The plan request (plan3d_msgs/srv/Plan) <-> the pipeline's options. Every field is checked
/// here, so a malformed request becomes an error reply naming the field, never a crash.

#include <string>

#include "services/dds/types.hpp"
#include "pipeline/plan_job.hpp"
#include "pipeline/prepare.hpp"

namespace plan3d::services {

/// Which map a request plans on.
enum class MapSource {
  kScene,  ///< simulate the scene's initial scan (built-in scenes, tests, demos)
  kLive,   ///< the mapping service's current map (what the drone's images built)
  kFile    ///< a saved map in the planner's data folder
};

/// What a plan request asks for: the options of `plan3d plan`, from the request's typed fields
/// and its options_ (their JSON form, as plan.json's "options").
struct PlanRequestOptions {
  PrepareOptions prepare;
  PlanJobOptions plan;
  double deadline_s = 0;  ///< 0: none
  MapSource map_source = MapSource::kScene;
  std::string map_file;  ///< kFile: a file name in the planner's data folder
  template <class V>
  void fields(V&& v) {
    v(Field{"prepare", "", "map and graph"}, prepare);
    v(Field{"plan", "", "planning"}, plan);
  }
};

}  // namespace plan3d::services
template <>
struct plan3d::EnumNames<plan3d::services::MapSource> {
  static constexpr std::array<std::pair<services::MapSource, const char*>, 3> values{
      {{services::MapSource::kScene, "scene"}, {services::MapSource::kLive, "live"}, {services::MapSource::kFile, "file"}}};
};
namespace plan3d::services {

/// The work a graph may ask of a shared service (plan or graph request): candidates and the
/// scoring camera's size. Throws InputError naming graph_field.candidates.max_count or camera_field.
void checkGraphWork(const GraphOptions& graph, const CameraSettings& camera, const std::string& graph_field,
                    const std::string& camera_field);
/// The size of a site given in a request (placing it is quadratic in a polygon's vertices),
/// before it is parsed further. Throws InputError naming field.roi, field.no_fly ...
void checkSiteSize(const Json& site, const std::string& field);

/// Throws InputError naming the request field ("request.budget", "request.roi.max.x",
/// "request.options.prepare.graph.candidates.max_count" ...).
PlanRequestOptions fromRequest(const plan3d_msgs_srv_dds__Plan_Request_& r);

/// The request for these options (what `plan3d call plan` sends): the inverse of fromRequest.
/// Settings a request cannot carry (files on the service's machine) must be unset.
void toRequest(const PlanRequestOptions& o, dds::Owned<plan3d_msgs_srv_dds__Plan_Request_>& out);

}  // namespace plan3d::services
