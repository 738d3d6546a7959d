// Cancel and deadline reach every stage of a job's preparation (core/stop.hpp): each stage stops
// with an error naming it, and what was built before it stays usable.
#include <catch2/catch.hpp>

#include "../house_fixture.hpp"
#include "core/stop.hpp"
#include "pipeline/prepare.hpp"

namespace plan3d {
namespace {

TEST_CASE("a cancel stops a job's preparation in the stage it came in, and says which", "[pipeline][stop]") {
  // Each stage's progress report sets the flag: the stage that reported must be the one that stops.
  for (const std::string stage : {"the initial scan", "the map", "candidates", "scoring", "motions"}) {
    INFO("cancelled when " << stage << " began");
    std::atomic<bool> cancel{false};
    size_t reports_after = 0;
    Preparation p(test::smallHouseOptions(300), [&](const std::string& s, size_t, size_t) {
      if (cancel) ++reports_after;
      if (s == stage) cancel = true;
    });
    p.setStop(StopToken{StopToken::Clock::time_point::max(), &cancel});
    try {
      p.graph();
      FAIL("the preparation ran to the end");
    } catch (const Stopped& e) {
      CHECK(e.stage == stage);
      CHECK(e.cancelled);
      CHECK(std::string(e.what()) == "cancelled during " + stage);
    }
    CHECK_FALSE(p.hasGraph());
    CHECK(reports_after <= 2);  // scoring may report the batch that was running
  }
}

TEST_CASE("a deadline stops a job's preparation, and the stages built before it stay valid", "[pipeline][stop]") {
  Preparation p(test::smallHouseOptions(300));
  const size_t voxels = p.map().tree().size();  // built without a deadline
  StopToken passed;
  passed.deadline = StopToken::Clock::now() - std::chrono::seconds(1);
  p.setStop(passed);
  try {
    p.graph();
    FAIL("the preparation ran past its deadline");
  } catch (const Stopped& e) {
    CHECK_FALSE(e.cancelled);
    CHECK(e.stage == "the free space");  // the first stage not built yet
    CHECK(std::string(e.what()).rfind("deadline passed during", 0) == 0);
  }
  CHECK(p.map().tree().size() == voxels);
  p.setStop({});
  CHECK(p.graph().nodeCount() > 0);  // picked up where it stopped
}

TEST_CASE("a cancelled scoring skips the views not scored yet", "[scoring][stop]") {
  const test::House& h = test::house(300);
  const std::vector<ViewPose> views(500, h.scan().views.front());
  std::atomic<bool> cancel{false};
  size_t scored = 0;
  try {
    h.scoring().scorer->scoreAll(
        views, nullptr,
        [&](size_t done, size_t) {
          scored = done;
          cancel = true;
        },
        StopToken{StopToken::Clock::time_point::max(), &cancel});
    FAIL("scored to the end");
  } catch (const Stopped& e) {
    CHECK(e.stage == "scoring");
  }
  CHECK(scored < views.size());
}

}  // namespace
}  // namespace plan3d
