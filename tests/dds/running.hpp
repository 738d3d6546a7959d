#pragma once
// Runs a service's run(stop) loop on a thread for the life of the object (in-process DDS tests).
#include <atomic>
#include <thread>

namespace plan3d::test {

class Running {
 public:
  template <typename S>
  explicit Running(S& s) : thread_([this, &s] { s.run(stop_); }) {}
  ~Running() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace plan3d::test
