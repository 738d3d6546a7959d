#pragma once
// What the process tests share (test_processes.cpp, test_fly.cpp, test_security.cpp,
// test_faults.cpp): plan3d run as a child process with its output in a log file, a fresh work
// folder per test case with its own ROS_DOMAIN_ID, two hosts made of network namespaces.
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
  pid_t pid() const { return pid_; }
  const fs::path& logPath() const { return log_; }
  std::string output() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Sends a signal (SIGKILL: the process dies as in a crash, with no clean-up of its own).
  void sendSignal(int sig) { kill(pid_, sig); }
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

/// Runs plan3d to completion; REQUIREs exit code 0 and returns the output. On failure the message
/// holds its output and that of `services` (the processes it talked to): a CI log then says why.
inline std::string run(const std::vector<std::string>& args, const fs::path& log, int timeout_s = 600,
                       const std::vector<std::string>& prefix = {}, const std::vector<const Process*>& services = {}) {
  Process p(args, log, prefix);
  const bool ended = p.waitExit(std::chrono::seconds(timeout_s));
  std::string beside;
  if (!ended || p.exitCode() != 0)
    for (const Process* s : services) beside += "\n--- " + s->logPath().filename().string() + ":\n" + s->output();
  INFO("plan3d " << args[0] << " output:\n" << p.output() << beside);
  REQUIRE(ended);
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

/// Two network namespaces joined by a veth pair: two hosts on one machine.
class TwoHosts {
 public:
  TwoHosts() {
    const std::string id = std::to_string(getpid() % 100000);
    ns_[0] = "p3d_a_" + id;
    ns_[1] = "p3d_b_" + id;
    veth_[0] = "p3da" + id;
    veth_[1] = "p3db" + id;
    ok_ = sh("ip netns add " + ns_[0]) && sh("ip netns add " + ns_[1]) &&
          sh("ip link add " + veth_[0] + " type veth peer name " + veth_[1]);
    for (int h = 0; ok_ && h < 2; ++h) {
      const std::string in = "ip -n " + ns_[h] + " ";
      ok_ = sh("ip link set " + veth_[h] + " netns " + ns_[h]) &&
            sh(in + "addr add " + address(h) + "/24 dev " + veth_[h]) && sh(in + "link set " + veth_[h] + " up") &&
            sh(in + "link set lo up");
    }
  }
  ~TwoHosts() {
    for (int h = 0; h < 2; ++h) sh("ip netns del " + ns_[h] + " 2>/dev/null");  // takes the veth pair with it
  }
  bool ok() const { return ok_; }
  static std::string address(int h) { return h == 0 ? "10.231.77.1" : "10.231.77.2"; }
  /// Runs plan3d on host h with deploy/cyclonedds/ground-station.xml: its veth, the other host as peer.
  /// @param more_config a configuration to put after it in CYCLONEDDS_URI (e.g. an identity's security)
  std::vector<std::string> on(int h, const std::string& more_config = "") const {
    return {"ip", "netns", "exec", ns_[h], "env",
            "CYCLONEDDS_URI=file://" + std::string(PLAN3D_SOURCE_DIR) + "/deploy/cyclonedds/ground-station.xml" +
                (more_config.empty() ? "" : ",file://" + more_config),
            "PLAN3D_IFACE=" + veth_[h], "PLAN3D_PEER=" + address(1 - h)};
  }

 private:
  static bool sh(const std::string& c) { return std::system((c + " >/dev/null 2>&1").c_str()) == 0; }
  std::string ns_[2], veth_[2];
  bool ok_ = false;
};

}  // namespace plan3d::test
