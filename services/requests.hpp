#pragma once
/// The plan request (plan3d_msgs/srv/Plan) <-> the pipeline's options. Every field is checked
/// here, so a malformed request becomes an error reply naming the field, never a crash.

#include <string>

#include "dds/types.hpp"
#include "pipeline/plan_job.hpp"
#include "pipeline/prepare.hpp"

namespace plan3d::services {

struct PlanRequestOptions {
  PrepareOptions prepare;
  PlanJobOptions plan;
  double deadline_s = 0;  ///< 0: none
};

/// Throws InputError naming the request field ("request.budget", "request.roi.max.x", ...).
PlanRequestOptions fromRequest(const plan3d_msgs_srv_dds__Plan_Request_& r);

/// What `plan3d call plan` sends (the inverse of fromRequest for the fields it sets).
struct CallArgs {
  std::string scene = "builtin:house";
  std::optional<Box3> roi;
  std::vector<Box3> no_fly;
  std::optional<Box3> flight_box;
  double min_altitude_m = -1;  ///< < 0: default
  std::string budget_kind = "distance";
  double budget = 900;
  std::string method = "recursive";
  std::optional<Vec3> start;
  double deadline_s = 0;
  uint32_t max_candidates = 0;  ///< 0: default
  uint64_t seed = 0;            ///< 0: default
  uint32_t initial_views = 0, width = 0, height = 0;
  double focal_px = 0;
};
void toRequest(const CallArgs& a, dds::Owned<plan3d_msgs_srv_dds__Plan_Request_>& out);

}  // namespace plan3d::services
