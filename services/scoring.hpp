#pragma once
/// Scoring that scales past one machine, through DDS itself: a coordinator (in the planner)
/// publishes a scoring job (the map, ROI, bounds, normals mesh, camera) and tasks (views) for the
/// live workers it sees on the status topic; workers score their tasks with the TBB/Embree scorer
/// and publish the observations. A task whose worker stops reporting is given to another worker
/// (or scored locally), so a lost worker's share is redone.

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/stop.hpp"
#include "services/dds/service.hpp"
#include "services/dds/types.hpp"
#include "pipeline/prepare.hpp"
#include "services/status.hpp"

namespace plan3d::services {

class ScoringWorker {
 public:
  /// @param exit_after_tasks for tests: the process exits abruptly after this many tasks (0: never)
  ScoringWorker(const dds::Participant& p, StatusPublisher& status, size_t exit_after_tasks = 0);
  ~ScoringWorker();
  void run(const std::atomic<bool>& stop);

 private:
  struct Context;
  void handleJob(const plan3d_msgs_msg_dds__ScoringJob_& job);
  void handleTask(const plan3d_msgs_msg_dds__ScoringTask_& task);

  const dds::Participant& participant_;
  StatusPublisher& status_;
  size_t exit_after_;
  size_t done_ = 0;
  dds::Topic<plan3d_msgs_msg_dds__ScoringJob_> job_topic_;
  dds::Topic<plan3d_msgs_msg_dds__ScoringTask_> task_topic_;
  dds::Topic<plan3d_msgs_msg_dds__ScoringResult_> result_topic_;
  dds::Reader<plan3d_msgs_msg_dds__ScoringJob_> jobs_;
  dds::Reader<plan3d_msgs_msg_dds__ScoringTask_> tasks_;
  dds::Writer<plan3d_msgs_msg_dds__ScoringResult_> results_;
  std::map<uint64_t, std::unique_ptr<Context>> contexts_;
  struct Pending {
    uint64_t job;
    uint32_t task, first;
    std::vector<ViewPose> views;
  };
  std::vector<Pending> pending_;
  /// Tasks kept while their job has not come (a planner has ~views / 32 tasks of one job out).
  static constexpr size_t kMaxPendingTasks = 1024;
  size_t dropped_tasks_ = 0;
};

/// Tracks the services' status topic: which instances are alive, and which participant each
/// one is (its status writer's, from discovery). A name claimed by a second participant while
/// its first one is fresh is contested (a spoof, or two instances with one name) for kFresh
/// after the last such status: it is not alive and has no participant, so nothing is sent to it
/// and no result in its name is taken (a spoofer can only make the planner score without that
/// worker). A name silent for kFresh may pass to another participant (a restart).
class StatusMonitor {
 public:
  explicit StatusMonitor(const dds::Participant& p);
  ~StatusMonitor();
  /// Instances of `service` alive and heard from within `fresh`.
  std::vector<std::string> alive(const std::string& service, std::chrono::milliseconds fresh) const;
  /// Blocks until at least n instances of `service` are alive (or the timeout, or `stop`: a
  /// cancelled request or its deadline ends the wait too). False unless they are.
  bool waitFor(const std::string& service, size_t n, std::chrono::milliseconds timeout,
               const StopToken& stop = {}) const;
  /// The participant whose status names `instance`; nullopt if none is known or it is contested.
  std::optional<dds::ParticipantKey> participantOf(const std::string& instance) const;
  /// Status samples rejected (an instance another participant holds, malformed).
  size_t rejected() const { return rejected_; }
  /// Instances tracked at most (the stalest go first): a flood of names cannot grow the table.
  static constexpr size_t kMaxInstances = 1024;
  static constexpr std::chrono::seconds kFresh{3};

 private:
  dds::Topic<plan3d_msgs_msg_dds__ServiceStatus_> topic_;
  dds::Reader<plan3d_msgs_msg_dds__ServiceStatus_> reader_;
  mutable std::mutex mutex_;
  struct Seen {
    std::string service;
    bool alive;
    std::chrono::steady_clock::time_point at;
    dds::ParticipantKey participant;
    std::chrono::steady_clock::time_point contested_until{};
  };
  std::map<std::string, Seen> seen_;
  std::atomic<size_t> rejected_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class ScoringCoordinator {
 public:
  /// @param wait_workers before the first job, wait (up to wait_timeout) until this many workers are
  ///        alive; 0: use whoever is alive now
  ScoringCoordinator(const dds::Participant& p, const StatusMonitor& monitor, size_t wait_workers = 0,
                     std::chrono::milliseconds wait_timeout = std::chrono::seconds(30));
  /// A scoring function for the job: remote workers if any are alive, else the local scorer.
  ScoringContext::ScoreFunction scorerFor(Preparation& job);
  /// Views per task.
  static constexpr size_t kTaskViews = 32;
  /// Results rejected: of no task, from another participant than the task's worker, views that
  /// do not fit the task or the job (voxel ids past the surface, another discount).
  size_t rejected() const { return rejected_; }

 private:
  std::vector<ViewObservations> score(Preparation& job, const std::vector<ViewPose>& views, ScoringStats* stats);
  const StatusMonitor& monitor_;
  size_t wait_workers_;
  std::chrono::milliseconds wait_timeout_;
  bool waited_ = false;
  dds::Topic<plan3d_msgs_msg_dds__ScoringJob_> job_topic_;
  dds::Topic<plan3d_msgs_msg_dds__ScoringTask_> task_topic_;
  dds::Topic<plan3d_msgs_msg_dds__ScoringResult_> result_topic_;
  dds::Writer<plan3d_msgs_msg_dds__ScoringJob_> jobs_;
  dds::Writer<plan3d_msgs_msg_dds__ScoringTask_> tasks_;
  dds::Reader<plan3d_msgs_msg_dds__ScoringResult_> results_;
  uint64_t next_job_;
  std::atomic<size_t> rejected_{0};
};

}  // namespace plan3d::services
