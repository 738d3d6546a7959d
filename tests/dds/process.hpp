#pragma once
// What the process tests share (test_processes.cpp, test_fly.cpp): plan3d run as a child process
// with its output in a log file, a fresh work folder per test case with its own ROS_DOMAIN_ID.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/json_io.hpp"

namespace plan3d::test {

namespace fs = std::filesystem;

inline const std::string kPlan3d = std::string(PLAN3D_BINARY_DIR) + "/bin/plan3d";

/// A child process running plan3d with the given arguments; output goes to `log`. Killed (SIGTERM,
/// then SIGKILL) when it goes out of scope if still running.
class Process {
 public:
  /// @param prefix run plan3d through this command (e.g. ip netns exec NS env VAR=...), if given
  Process(const std::vector<std::string>& args, const fs::path& log,
          const std::vector<std::string>& prefix = {})
      : log_(log) {
    pid_ = fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      for (const auto& a : prefix) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(const_cast<char*>(kPlan3d.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execvp(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Process() {
    if (running()) {
      kill(pid_, SIGTERM);
      if (!waitExit(std::chrono::seconds(10))) {
        kill(pid_, SIGKILL);
        waitExit(std::chrono::seconds(10));
      }
    }
  }
  bool running() {
    if (exited_) return false;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return !exited_;
  }
  /// Waits for the process to end (polling its state; the process's own work is not timed).
  bool waitExit(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }
  int exitCode() const { return code_; }
  std::string output() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  void stop() {
    kill(pid_, SIGTERM);
    REQUIRE(waitExit(std::chrono::seconds(20)));
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

/// Runs plan3d to completion; REQUIREs exit code 0 and returns the output.
inline std::string run(const std::vector<std::string>& args, const fs::path& log, int timeout_s = 600,
                       const std::vector<std::string>& prefix = {}) {
  Process p(args, log, prefix);
  REQUIRE(p.waitExit(std::chrono::seconds(timeout_s)));
  INFO("plan3d " << args[0] << " output:\n" << p.output());
  REQUIRE(p.exitCode() == 0);
  return p.output();
}

inline fs::path workDir(const std::string& name, int domain) {
  const fs::path d = fs::path(PLAN3D_BINARY_DIR) / "test_out" / ("dds_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  return d;
}

inline std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

inline Json readJson(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE(in.good());
  return Json::parse(in);
}

}  // namespace plan3d::test
