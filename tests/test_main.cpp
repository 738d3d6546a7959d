// The tests' main: Catch2's, with an optional TBB thread limit for the whole process.
// PLAN3D_THREADS=N limits TBB to N threads, as plan3d --threads reads it. ./tools/test --tsan sets
// 1: Debian's oneTBB is not built with ThreadSanitizer, so the ordering its tasks and waits give is
// invisible to it and every parallel loop would be reported; with one thread the loops run in the
// thread that calls them, and TSan checks plan3d's own threads (services, DDS waits, the map sync).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdlib>
#include <memory>

#include "core/parallel.hpp"

int main(int argc, char* argv[]) {
  std::unique_ptr<plan3d::ThreadLimit> limit;
  if (const char* threads = std::getenv("PLAN3D_THREADS"))
    limit = std::make_unique<plan3d::ThreadLimit>(std::atoi(threads));
  return Catch::Session().run(argc, argv);
}
