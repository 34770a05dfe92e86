#include "exploration_run.h"

#include <gtest/gtest.h>

#include "../test_worlds.h"
#include "world_reader.h"

namespace comap::sim {
namespace exploration_run_test {

ExplorationRunOptions room_options(int slaves) {
  ExplorationRunOptions o;
  o.slaves = slaves;
  o.start = {1.5, 3.0, 0.0};
  o.max_seconds = 900.0;
  o.seed = 3;
  return o;
}

TEST(ExplorationRun, TwoSlavesExploreTheRoomWithoutOverlappingTargets) {
  const World w = parse_world(testing::kRoomYaml, "room");
  SurfaceCoverage coverage(w);
  const ExplorationRunOptions o = room_options(2);
  survey_reference(coverage, w,
                   reference_stations(w, {o.start.x, o.start.y}, 0.25, 1.5, 4, o.T_robot_sensor),
                   o.model);
  // run_exploration throws std::logic_error if two held targets ever overlap.
  const ExplorationRunResult r = run_exploration(w, coverage, o);
  EXPECT_TRUE(r.finished);
  EXPECT_GT(r.scans, 2);
  EXPECT_GT(r.completeness, 0.8);
  EXPECT_GT(r.overlap_checks, r.scans);
  EXPECT_EQ(r.robots.size(), 2u);
  EXPECT_GT(r.robots[0].scans + r.robots[1].scans, 0);
  // The curve never falls.
  for (std::size_t i = 1; i < r.curve.size(); ++i)
    EXPECT_GE(r.curve[i].completeness, r.curve[i - 1].completeness);
}

TEST(ExplorationRun, ASilentSlavesTaskIsReleasedAndTheOtherCarriesOn) {
  const World w = parse_world(testing::kRoomYaml, "room");
  SurfaceCoverage coverage(w);
  ExplorationRunOptions o = room_options(2);
  o.silent_slave = 1;
  o.silent_at = 1.0;  // after its first task was handed out, before its first scan
  survey_reference(coverage, w,
                   reference_stations(w, {o.start.x, o.start.y}, 0.25, 1.5, 4, o.T_robot_sensor),
                   o.model);
  const ExplorationRunResult r = run_exploration(w, coverage, o);
  // The silent slave held a task when it fell silent. The run can only finish once no task is
  // held, so its task was released: by its deadline (a timeout) or, as the coordinated
  // allocator re-auctions on every scan, taken over before it (the timeout itself is the
  // planner's own test, ExplorationPlanner.ATaskThatTimesOutGoesToAnotherSlave).
  EXPECT_EQ(r.robots[1].tasks, 1);
  EXPECT_EQ(r.robots[1].scans, 0);
  EXPECT_GT(r.robots[0].scans, 2);
  EXPECT_TRUE(r.finished);
  EXPECT_GT(r.completeness, 0.8);
}

}  // namespace exploration_run_test
}  // namespace comap::sim
