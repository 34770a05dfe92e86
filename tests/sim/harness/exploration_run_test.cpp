#include "exploration_run.h"

#include <gtest/gtest.h>

#include <cstdio>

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

// The test room and its reference survey from the options' start, for run_exploration.
struct SurveyedRoom {
  World world = parse_world(testing::kRoomYaml, "room");
  SurfaceCoverage coverage{world};

  explicit SurveyedRoom(const ExplorationRunOptions& o) {
    survey_reference(
        coverage, world,
        reference_stations(world, {o.start.x, o.start.y}, 0.25, 1.5, 4, o.T_robot_sensor), o.model);
  }
  ExplorationRunResult run(const ExplorationRunOptions& o) {
    return run_exploration(world, coverage, o);
  }
};

TEST(ExplorationRun, TwoSlavesExploreTheRoomWithoutOverlappingTargets) {
  const ExplorationRunOptions o = room_options(2);
  SurveyedRoom room(o);
  // run_exploration throws std::logic_error if two held targets ever overlap.
  const ExplorationRunResult r = room.run(o);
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
  ExplorationRunOptions o = room_options(2);
  o.silent_slave = 1;
  o.silent_at = 1.0;  // after its first task was handed out, before its first scan
  SurveyedRoom room(o);
  const ExplorationRunResult r = room.run(o);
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

// With four times the shipped wheel-odometry error, the master registers every scan and the
// slaves drive on their odometry corrected by it: every scan is registered, registrations are
// applied, and the localized estimates are not the raw odometry. Whether the correction
// helps is a figure, not a claim of this test: comap-sim explore-bench with and without
// --no-registration (the final errors are printed here).
TEST(ExplorationRun, TheMastersRegistrationCorrectsTheSlavesOdometry) {
  ExplorationRunOptions o = room_options(2);
  o.drive.drift_scale = 4.0;
  SurveyedRoom room(o);
  const ExplorationRunResult r = room.run(o);
  bool corrected = false;
  for (const auto& robot : r.robots) {
    std::printf("[ measured ] %s: raw odometry %.3f m off, localized %.3f m off\n",
                robot.id.c_str(), robot.final_drift, robot.final_error);
    corrected |= std::abs(robot.final_error - robot.final_drift) > 1e-3;
  }
  EXPECT_EQ(r.registered_scans, r.scans);
  EXPECT_GT(r.registrations_applied, 0);
  EXPECT_TRUE(corrected);
  EXPECT_TRUE(r.finished);
  EXPECT_GT(r.completeness, 0.8);
}

TEST(ExplorationRun, WithoutRegistrationTheSlavesDriveOnTheirOdometry) {
  ExplorationRunOptions o = room_options(1);
  o.drive.drift_scale = 4.0;
  o.register_scans = false;
  SurveyedRoom room(o);
  const ExplorationRunResult r = room.run(o);
  EXPECT_EQ(r.registered_scans, 0);
  EXPECT_DOUBLE_EQ(r.robots[0].final_error, r.robots[0].final_drift);
}

}  // namespace exploration_run_test
}  // namespace comap::sim
