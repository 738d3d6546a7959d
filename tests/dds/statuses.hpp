#pragma once
// Reading what a service says on rt/plan3d/status in the tests.
#include <chrono>
#include <string>

#include "services/dds/service.hpp"
#include "services/dds/types.hpp"

namespace plan3d::test {

using StatusMsg = plan3d_msgs_msg_dds__ServiceStatus_;

/// The last error of the statuses read (1 Hz per service) once it names `what`; after 30 s
/// without it, the last one seen.
inline std::string statusError(const dds::Reader<StatusMsg>& statuses, const std::string& what) {
  std::string last;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (last.find(what) == std::string::npos && std::chrono::steady_clock::now() < until) {
    statuses.waitForData(std::chrono::seconds(1));
    statuses.take([&](const StatusMsg& m, const dds_sample_info_t&) { last = dds::str(m.last_error_); });
  }
  return last;
}

}  // namespace plan3d::test
