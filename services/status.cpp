#include "services/status.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>

#include "services/dds/convert.hpp"

namespace plan3d::services {

void log(const std::string& service, const std::string& line) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  const std::time_t t = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%H:%M:%S", std::localtime(&t));
  std::fprintf(stderr, "%s [%s] %s\n", stamp, service.c_str(), line.c_str());
  std::fflush(stderr);
}

std::string instanceName(const std::string& service) {
  char host[256] = "host";
  gethostname(host, sizeof(host) - 1);
  // Several instances in one process (tests) get a counter; a random tag keeps containers apart
  // (host networking: the same host name, and every container's service is pid 1).
  static std::atomic<int> count{0};
  const int k = ++count;
  static const unsigned tag = std::random_device{}() & 0xFFFFu;
  char tag_text[8];
  std::snprintf(tag_text, sizeof(tag_text), "%04x", tag);
  return service + "@" + host + ":" + std::to_string(getpid()) + (k > 1 ? "." + std::to_string(k) : "") + "-" +
         tag_text;
}

StatusPublisher::StatusPublisher(const dds::Participant& p, std::string service, std::string instance)
    : service_(std::move(service)),
      instance_(instance.empty() ? instanceName(service_) : std::move(instance)),
      topic_(p, dds::topics::kStatus),
      writer_(p, topic_, dds::Qos(dds::Profile::kDefault)) {
  thread_ = std::thread([this] {
    while (!stop_) {
      publish();
      for (int i = 0; i < 10 && !stop_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
}

StatusPublisher::~StatusPublisher() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // A last word: not alive any more.
  try {
    dds::Owned<plan3d_msgs_msg_dds__ServiceStatus_> s;
    dds::setHeader(&s->header_, "world");
    s->service_ = dds::dupString(service_);
    s->instance_ = dds::dupString(instance_);
    s->version_ = dds::dupString(kVersion);
    s->alive_ = false;
    s->last_error_ = dds::dupString("");
    writer_.write(*s);
  } catch (const std::exception&) {
  }
}

void StatusPublisher::error(const std::string& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_error_ = e;
}

void StatusPublisher::publish() {
  dds::Owned<plan3d_msgs_msg_dds__ServiceStatus_> s;
  dds::setHeader(&s->header_, "world");
  s->service_ = dds::dupString(service_);
  s->instance_ = dds::dupString(instance_);
  s->version_ = dds::dupString(kVersion);
  s->alive_ = true;
  s->load_ = load_;
  s->handled_ = handled_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s->last_error_ = dds::dupString(last_error_);
  }
  writer_.write(*s);
}

}  // namespace plan3d::services
