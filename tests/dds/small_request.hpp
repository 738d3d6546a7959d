#pragma once
// A small, quick plan request on builtin:house (low-resolution camera, few candidates): a real
// plan in seconds, for the DDS service tests.
#include "services/requests.hpp"

namespace plan3d::test {

inline services::PlanRequestOptions smallRequest() {
  services::PlanRequestOptions a;
  a.prepare.site.scene = "builtin:house";
  a.plan.budget.value = 150;
  a.prepare.graph.candidates.max_count = 300;
  a.prepare.scan.views = 10;
  a.prepare.scan.camera = {120, 90, 69};
  a.prepare.graph.candidates.seed = 3;
  return a;
}

}  // namespace plan3d::test
