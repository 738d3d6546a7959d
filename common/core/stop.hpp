#pragma once
/// Stopping long work early: a cancel flag and a deadline, checked between units of work (an image
/// integrated, a batch of views scored, a motion planned, an optimiser move). Header-only: every
/// module polls it, none owns it.
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>

namespace plan3d {

/// Thrown by StopToken::check: the work stopped in `stage`, cancelled or past its deadline.
struct Stopped : std::runtime_error {
  Stopped(const std::string& in_stage, bool by_cancel)
      : std::runtime_error(std::string(by_cancel ? "cancelled" : "deadline passed") + " during " + in_stage),
        stage(in_stage),
        cancelled(by_cancel) {}
  std::string stage;
  bool cancelled;
};

struct StopToken {
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline = Clock::time_point::max();
  const std::atomic<bool>* cancel = nullptr;

  bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  bool expired() const { return deadline != Clock::time_point::max() && Clock::now() > deadline; }
  bool stop() const { return cancelled() || expired(); }
  /// Throws Stopped naming `stage` if cancelled or past the deadline.
  void check(const std::string& stage) const {
    if (cancelled()) throw Stopped(stage, true);
    if (expired()) throw Stopped(stage, false);
  }
  /// The same cancel flag, with the earlier of the two deadlines.
  StopToken within(double seconds) const {
    StopToken t = *this;
    if (seconds > 0)
      t.deadline = std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                         std::chrono::duration<double>(seconds)));
    return t;
  }
};

}  // namespace plan3d
