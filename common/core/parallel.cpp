#include "core/parallel.hpp"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <mutex>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_scheduler_observer.h>

namespace plan3d {

struct ThreadLimit::Impl {
  std::unique_ptr<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
  if (threads > 0) {
    impl_->control = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  }
}

ThreadLimit::~ThreadLimit() = default;

int activeThreads() {
  return static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

void setFlushDenormals() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

namespace {
class FlushDenormalsObserver : public tbb::task_scheduler_observer {
 public:
  FlushDenormalsObserver() { observe(true); }
  void on_scheduler_entry(bool /*is_worker*/) override { setFlushDenormals(); }
};
}  // namespace

void enableFlushDenormalsInWorkers() {
  static std::once_flag once;
  std::call_once(once, [] {
    // A static object: it detaches itself from TBB at process exit.
    static FlushDenormalsObserver observer;
    setFlushDenormals();
  });
}

}  // namespace plan3d
