#pragma once
/// What every service shares: a participant, a stop flag, and a status topic (alive, version,
/// load, requests handled, last error), published once a second from its own thread.

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "services/dds/types.hpp"

namespace plan3d::services {

constexpr const char* kVersion = "plan3d 0.1.0";

/// Logs a line to stderr with the service's name (thread safe).
void log(const std::string& service, const std::string& line);

class StatusPublisher {
 public:
  /// @param instance this instance's name ("": instanceName(service))
  StatusPublisher(const dds::Participant& p, std::string service, std::string instance = "");
  ~StatusPublisher();
  StatusPublisher(const StatusPublisher&) = delete;
  StatusPublisher& operator=(const StatusPublisher&) = delete;

  void setLoad(double busy_fraction) { load_ = busy_fraction; }
  void handled() { ++handled_; }
  void error(const std::string& e);
  const std::string& instance() const { return instance_; }
  /// Publishes one status now (also done every second).
  void publish();

 private:
  std::string service_, instance_;
  std::atomic<double> load_{0};
  std::atomic<uint64_t> handled_{0};
  std::mutex mutex_;
  std::string last_error_;
  dds::Topic<plan3d_msgs_msg_dds__ServiceStatus_> topic_;
  dds::Writer<plan3d_msgs_msg_dds__ServiceStatus_> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// A unique name for this process's instance of a service: host:pid.
std::string instanceName(const std::string& service);

}  // namespace plan3d::services
