#pragma once
/// Thread-count control for the TBB-parallel parts of plan3d.

#include <memory>

namespace plan3d {

/// Limits TBB to `threads` worker threads while alive (0 = TBB's default: all cores).
/// NOT thread safe: create it on the main thread, around the parallel work.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The number of threads TBB uses at this point.
int activeThreads();

/// Sets flush-to-zero and denormals-are-zero in the calling thread. Embree asks for it in every
/// thread that traces rays (denormals make traversal many times slower).
void setFlushDenormals();

/// Installs, once per process, a TBB observer that calls setFlushDenormals() in every worker.
void enableFlushDenormalsInWorkers();

}  // namespace plan3d
