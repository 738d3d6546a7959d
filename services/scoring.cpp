#include "services/scoring.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "services/dds/convert.hpp"
#include "scoring/scorer.hpp"

namespace plan3d::services {

using namespace std::chrono_literals;

// ---------------------------------------------------------------------------------- worker

// What a job's views are scored with: the same ScoringContext as the pipeline's, on the same
// surface of the same grid.
struct ScoringWorker::Context {
  std::unique_ptr<OccupancyMap> map;
  VoxelGrid grid;
  std::unique_ptr<ObservableSurface> surface;
  std::unique_ptr<ScoringContext> scoring;
};

ScoringWorker::ScoringWorker(const dds::Participant& p, StatusPublisher& status, size_t exit_after_tasks)
    : participant_(p),
      status_(status),
      exit_after_(exit_after_tasks),
      job_topic_(p, dds::topics::kScoringJobs),
      task_topic_(p, dds::topics::kScoringTasks),
      result_topic_(p, dds::topics::kScoringResults),
      jobs_(p, job_topic_, dds::Qos(dds::Profile::kLatched)),
      tasks_(p, task_topic_, dds::Qos(dds::Profile::kWorkQueue)),
      results_(p, result_topic_, dds::Qos(dds::Profile::kWorkQueue)) {}

ScoringWorker::~ScoringWorker() = default;

void ScoringWorker::handleJob(const plan3d_msgs_msg_dds__ScoringJob_& job) {
  if (contexts_.count(job.job_)) return;
  Stopwatch w;
  auto c = std::make_unique<Context>();
  c->map = std::make_unique<OccupancyMap>(dds::fromMsg(job.map_, MapParams()));
  const Region roi = dds::fromMsg(job.roi_, "scoring_job.roi");
  Box3 bounds(dds::fromMsg(job.bounds_min_), dds::fromMsg(job.bounds_max_));
  bounds.check("scoring_job.bounds");
  c->grid = VoxelGrid::fromMap(*c->map, bounds);
  c->surface = std::make_unique<ObservableSurface>(c->grid, roi);
  NormalsMesh normals;
  if (job.use_mesh_) normals.mesh = std::make_unique<MeshRaycaster>(dds::meshFromMsg(job));
  c->scoring = std::make_unique<ScoringContext>(*c->surface, std::move(normals), dds::infoParamsFromMsg(job));
  // Keep the newest jobs only.
  while (contexts_.size() >= 2) contexts_.erase(contexts_.begin());
  contexts_[job.job_] = std::move(c);
  log("scoring", "job " + toText(job.job_) + " ready in " + toText(w.seconds()) + " s");
}

void ScoringWorker::run(const std::atomic<bool>& stop) {
  log("scoring", "worker " + status_.instance() + " ready");
  while (!stop) {
    jobs_.take([&](const plan3d_msgs_msg_dds__ScoringJob_& j, const dds_sample_info_t&) {
      try {
        handleJob(j);
      } catch (const std::exception& e) {
        status_.error(e.what());
        log("scoring", std::string("bad job: ") + e.what());
      }
    });
    tasks_.take([&](const plan3d_msgs_msg_dds__ScoringTask_& t, const dds_sample_info_t&) {
      if (dds::str(t.worker_) != status_.instance()) return;
      Pending p{t.job_, t.task_, t.first_, {}};
      try {
        // A planner sends kTaskViews per task; anything bigger is not one of its tasks.
        if (t.views_._length > ScoringCoordinator::kTaskViews)
          throw InputError("scoring_task.views", toText(t.views_._length) + " views",
                           "a task has at most " + toText(ScoringCoordinator::kTaskViews));
        for (uint32_t i = 0; i < t.views_._length; ++i)
          p.views.push_back(dds::fromMsg(t.views_._buffer[i], "scoring_task.views[" + toText(i) + "]"));
        // Tasks may overtake their job, but a job that never comes must not pile them up: the
        // oldest go first (their planner redoes a task that gets no answer).
        if (pending_.size() >= kMaxPendingTasks) {
          pending_.erase(pending_.begin());
          if (++dropped_tasks_ % 100 == 1)
            log("scoring", "dropped the oldest waiting task: " + toText(kMaxPendingTasks) + " wait for their job");
        }
        pending_.push_back(std::move(p));
      } catch (const std::exception& e) {
        status_.error(e.what());
        log("scoring", std::string("bad task: ") + e.what());
      }
    });
    // Score the tasks whose job is here (a task can overtake its job).
    for (auto it = pending_.begin(); it != pending_.end();) {
      auto ctx = contexts_.find(it->job);
      if (ctx == contexts_.end()) {
        ++it;
        continue;
      }
      status_.setLoad(1.0);
      const std::vector<ViewObservations> obs = ctx->second->scoring->scorer->scoreAll(it->views);
      dds::Owned<plan3d_msgs_msg_dds__ScoringResult_> r;
      r->job_ = it->job;
      r->task_ = it->task;
      r->first_ = it->first;
      r->worker_ = dds::dupString(status_.instance());
      dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__ScoredView_, plan3d_msgs_msg_dds__ScoredView_>(r->views_,
                                                                                                         obs.size());
      for (size_t i = 0; i < obs.size(); ++i) dds::toMsg(obs[i], &r->views_._buffer[i]);
      results_.write(*r);
      status_.handled();
      status_.setLoad(0.0);
      it = pending_.erase(it);
      if (exit_after_ && ++done_ >= exit_after_) {
        log("scoring", "exiting abruptly after " + toText(done_) + " tasks (--exit-after-tasks)");
        std::_Exit(3);  // as a crash would: no goodbye on the status topic
      }
    }
    if (pending_.empty()) tasks_.waitForData(200ms);
  }
}

// --------------------------------------------------------------------------------- monitor

StatusMonitor::StatusMonitor(const dds::Participant& p)
    : topic_(p, dds::topics::kStatus), reader_(p, topic_, dds::Qos(dds::Profile::kDefault).history(100)) {
  thread_ = std::thread([this] {
    while (!stop_) {
      reader_.take(
          [&](const plan3d_msgs_msg_dds__ServiceStatus_& s, const dds_sample_info_t& info) {
            const std::string instance = dds::str(s.instance_);
            dds::ParticipantKey from;
            if (!dds::publicationParticipant(reader_.get(), info.publication_handle, &from)) {
              ++rejected_;  // a writer discovery does not know (it left already): nothing to trust
              return;
            }
            const auto now = std::chrono::steady_clock::now();
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = seen_.find(instance);
            if (it != seen_.end() && it->second.participant != from && now - it->second.at <= kFresh) {
              it->second.contested_until = now + kFresh;
              if (++rejected_ % 100 == 1)
                log("status", "rejected status: instance = " + instance +
                                  ": another participant holds it (contested: not used while claimed twice)");
              return;
            }
            if (it == seen_.end() && seen_.size() >= kMaxInstances) {
              auto stalest = seen_.begin();
              for (auto j = seen_.begin(); j != seen_.end(); ++j)
                if (j->second.at < stalest->second.at) stalest = j;
              seen_.erase(stalest);
            }
            Seen& e = seen_[instance];  // (a contest outlives the owner's next status)
            e.service = dds::str(s.service_);
            e.alive = s.alive_;
            e.at = now;
            e.participant = from;
          },
          64);
      reader_.waitForData(100ms);
    }
  });
}

StatusMonitor::~StatusMonitor() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::optional<dds::ParticipantKey> StatusMonitor::participantOf(const std::string& instance) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = seen_.find(instance);
  if (it == seen_.end() || std::chrono::steady_clock::now() < it->second.contested_until) return std::nullopt;
  return it->second.participant;
}

std::vector<std::string> StatusMonitor::alive(const std::string& service, std::chrono::milliseconds fresh) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  const auto now = std::chrono::steady_clock::now();
  for (const auto& [instance, s] : seen_)
    if (s.service == service && s.alive && now - s.at <= fresh && now >= s.contested_until) out.push_back(instance);
  return out;
}

bool StatusMonitor::waitFor(const std::string& service, size_t n, std::chrono::milliseconds timeout,
                            const StopToken& stop) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (alive(service, 3s).size() < n) {
    if (std::chrono::steady_clock::now() > deadline || stop.stop()) return false;
    reader_.waitForData(100ms);  // status samples arrive once a second per instance
    std::this_thread::yield();
  }
  return true;
}

// ----------------------------------------------------------------------------- coordinator

ScoringCoordinator::ScoringCoordinator(const dds::Participant& p, const StatusMonitor& monitor, size_t wait_workers,
                                       std::chrono::milliseconds wait_timeout)
    : monitor_(monitor),
      wait_workers_(wait_workers),
      wait_timeout_(wait_timeout),
      job_topic_(p, dds::topics::kScoringJobs),
      task_topic_(p, dds::topics::kScoringTasks),
      result_topic_(p, dds::topics::kScoringResults),
      jobs_(p, job_topic_, dds::Qos(dds::Profile::kLatched)),
      tasks_(p, task_topic_, dds::Qos(dds::Profile::kWorkQueue)),
      results_(p, result_topic_, dds::Qos(dds::Profile::kWorkQueue)),
      next_job_((static_cast<uint64_t>(getpid()) << 32) + 1) {}

ScoringContext::ScoreFunction ScoringCoordinator::scorerFor(Preparation& job) {
  return [this, &job](const std::vector<ViewPose>& views, ScoringStats* stats) { return score(job, views, stats); };
}

std::vector<ViewObservations> ScoringCoordinator::score(Preparation& job, const std::vector<ViewPose>& views,
                                                        ScoringStats* stats) {
  constexpr auto kFresh = StatusMonitor::kFresh;  // a worker silent for 3 s (status comes every second) is gone
  const StopToken& stop = job.stopToken();
  // Wait once, for the first job: later jobs go on with whoever is alive (a lost worker is not
  // waited for). A cancel or the request's deadline ends the wait (and the job).
  if (wait_workers_ > 0 && !std::exchange(waited_, true) &&
      !monitor_.waitFor("scoring", wait_workers_, wait_timeout_, stop)) {
    stop.check("the wait for scoring workers");
    log("planner", "scoring: fewer than " + toText(wait_workers_) + " workers after " +
                       toText(wait_timeout_.count() / 1000.0) + " s; going on with those alive");
  }
  std::vector<std::string> workers = monitor_.alive("scoring", kFresh);
  const ScoringContext& context = job.scoring();
  const RaycastScorer& local = *context.scorer;
  auto score_here = [&](const std::vector<ViewPose>& part, ScoringStats* st) {
    return local.scoreAll(part, st, {}, stop);
  };
  if (workers.empty()) {
    std::vector<ViewObservations> out = score_here(views, stats);
    stop.check("scoring");
    return out;
  }
  Stopwatch watch;
  const uint64_t job_id = next_job_++;
  {
    dds::Owned<plan3d_msgs_msg_dds__ScoringJob_> j;
    j->job_ = job_id;
    dds::toBinaryMsg(job.map(), &j->map_);  // the planner's states exactly, compact
    dds::toMsg(job.job().roi, &j->roi_);
    const Box3 b = planningBounds(job.job());  // the grid the workers must rebuild, exactly
    dds::toMsg(b.min_m, &j->bounds_min_);
    dds::toMsg(b.max_m, &j->bounds_max_);
    j->use_mesh_ = context.mesh != nullptr;
    if (context.mesh) dds::toMsg(context.mesh->mesh(), &*j);
    dds::toMsg(context.params, &*j);
    jobs_.write(*j);
  }
  // Tasks reach only matched readers: wait for the workers' task readers.
  tasks_.waitForMatch(workers.size(), 5s);
  struct Task {
    uint32_t first, count;
    std::string worker;
    std::chrono::steady_clock::time_point sent;
    bool done = false;
  };
  std::vector<Task> tasks;
  for (size_t first = 0, k = 0; first < views.size(); first += kTaskViews, ++k)
    tasks.push_back({static_cast<uint32_t>(first), static_cast<uint32_t>(std::min(kTaskViews, views.size() - first)),
                     workers[k % workers.size()], {}, false});
  auto send = [&](uint32_t index) {
    Task& t = tasks[index];
    dds::Owned<plan3d_msgs_msg_dds__ScoringTask_> m;
    m->job_ = job_id;
    m->task_ = index;
    m->worker_ = dds::dupString(t.worker);
    m->first_ = t.first;
    dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__ViewPose_, plan3d_msgs_msg_dds__ViewPose_>(m->views_, t.count);
    for (uint32_t i = 0; i < t.count; ++i) dds::toMsg(views[t.first + i], &m->views_._buffer[i]);
    t.sent = std::chrono::steady_clock::now();
    tasks_.write(*m);
  };
  for (uint32_t i = 0; i < tasks.size(); ++i) send(i);
  std::vector<ViewObservations> out(views.size());
  size_t remaining = tasks.size(), reassigned = 0;
  auto last_check = std::chrono::steady_clock::now();
  while (remaining > 0) {
    stop.check("scoring");  // the open tasks are left to the workers: their results go to no job
    results_.take(
        [&](const plan3d_msgs_msg_dds__ScoringResult_& r, const dds_sample_info_t& info) {
          if (r.job_ != job_id) return;  // another job's (a late answer of one before)
          // Rejected, logged, counted; the task stays open (its worker's answer, or the timeout
          // below, completes it).
          auto reject = [&](const std::string& field, const std::string& value, const std::string& why) {
            if (++rejected_ % 100 == 1) log("planner", "scoring: rejected result: " + field + " = " + value + ": " + why);
          };
          if (r.task_ >= tasks.size())
            return reject("scoring_result.task", toText(r.task_), "job " + toText(job_id) + " has " + toText(tasks.size()));
          Task& t = tasks[r.task_];
          if (t.done) return;  // a second answer (a task redone after a timeout)
          const std::string worker = dds::str(r.worker_);
          if (worker != t.worker) return reject("scoring_result.worker", worker, "the task went to " + t.worker);
          dds::ParticipantKey from;
          const std::optional<dds::ParticipantKey> owner = monitor_.participantOf(t.worker);
          if (!dds::publicationParticipant(results_.get(), info.publication_handle, &from) || !owner || from != *owner)
            return reject("scoring_result.worker", worker, "written by another participant than the worker's");
          if (r.first_ != t.first || r.views_._length != t.count)
            return reject("scoring_result.views", toText(r.first_) + "+" + toText(r.views_._length),
                          "the task is views " + toText(t.first) + "+" + toText(t.count));
          std::vector<ViewObservations> got(t.count);
          try {
            for (uint32_t i = 0; i < t.count; ++i)
              got[i] = dds::fromMsg(r.views_._buffer[i], context.surface.size(), context.params.discount,
                                    "scoring_result.views[" + toText(i) + "]");
          } catch (const InputError& e) {
            return reject("scoring_result", "task " + toText(r.task_), e.what());
          }
          std::move(got.begin(), got.end(), out.begin() + t.first);
          t.done = true;
          --remaining;
        },
        64);
    if (remaining == 0) break;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_check > 500ms) {
      last_check = now;
      workers = monitor_.alive("scoring", kFresh);
      for (uint32_t i = 0; i < tasks.size(); ++i) {
        Task& t = tasks[i];
        if (t.done) continue;
        const bool lost = std::find(workers.begin(), workers.end(), t.worker) == workers.end();
        const bool late = now - t.sent > std::chrono::seconds(60) + std::chrono::milliseconds(200) * t.count;
        if (!lost && !late) continue;
        ++reassigned;
        if (workers.empty()) {  // nobody left: score it here
          const std::vector<ViewPose> part(views.begin() + t.first, views.begin() + t.first + t.count);
          const auto obs = score_here(part, nullptr);
          for (uint32_t k = 0; k < t.count; ++k) out[t.first + k] = obs[k];
          t.done = true;
          --remaining;
        } else {
          t.worker = workers[i % workers.size()];
          send(i);
        }
      }
    }
    results_.waitForData(100ms);
  }
  if (reassigned) log("planner", "scoring: " + toText(reassigned) + " task(s) redone after a worker was lost");
  if (stats) {
    stats->views += views.size();
    stats->rays += views.size() * local.params().camera.pixelCount();
    stats->seconds += watch.seconds();
  }
  return out;
}

}  // namespace plan3d::services
