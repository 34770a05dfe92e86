#include "exploration/exploration_planner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace comap::master::exploration {
namespace exploration_planner_test {

// A 12 m x 3 m corridor (walls at its border) whose two ends (x < 2.5 and x > 9.5) nobody has
// seen yet; robot 0 stands at the west end, robot 1 at the east end.
ExplorationOptions corridor_options() {
  ExplorationOptions o;
  o.grid.origin = {0.0, 0.0};
  o.grid.width = 12.0;
  o.grid.height = 3.0;
  o.allocation.min_gain_cells = 20;
  o.candidates.min_gain_cells = 20;
  o.timeout_slack = 5.0;
  return o;
}

// Seen: the walls around the corridor's middle part and its inside, as one fake scan would.
void seed_middle(ExplorationPlanner& p, double now) {
  std::vector<Eigen::Vector3f> pts;
  for (double x = 2.5; x <= 9.5; x += 0.02) {
    pts.emplace_back(static_cast<float>(x), 0.05f, 0.5f);
    pts.emplace_back(static_cast<float>(x), 2.95f, 0.5f);
    pts.emplace_back(static_cast<float>(x), 1.5f, 0.0f);
    for (double y = 0.15; y < 2.9; y += 0.1)
      pts.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  }
  // Each point seen from right above it: rays straight down clear the floor cell only.
  for (const auto& q : pts)
    p.add_scan(0, {3.0, 1.5, 0.0}, Eigen::Vector3d(q.x(), q.y(), 1.0), {q}, now);
}

// Robot r's scan looking along +x or -x from (x, 1.5): it sees its end of the corridor.
void scan_end(ExplorationPlanner& p, int r, double x, bool east, double now) {
  std::vector<Eigen::Vector3f> pts;
  const double end = east ? 11.95 : 0.05;
  for (double y = 0.05; y <= 2.95; y += 0.02)
    pts.emplace_back(static_cast<float>(end), static_cast<float>(y), 0.5f);
  for (double xx = std::min(x, end); xx <= std::max(x, end); xx += 0.02) {
    pts.emplace_back(static_cast<float>(xx), 0.05f, 0.5f);
    pts.emplace_back(static_cast<float>(xx), 2.95f, 0.5f);
  }
  p.add_scan(r, {x, 1.5, east ? 0.0 : geometry::kPi}, Eigen::Vector3d(x, 1.5, 0.6), pts, now);
}

TEST(ExplorationPlanner, ATaskThatTimesOutGoesToAnotherSlave) {
  ExplorationPlanner p(corridor_options(), {"rosi-1", "rosi-2"});
  seed_middle(p, 0.0);
  p.report_pose(0, {3.0, 1.5, geometry::kPi}, 0.0);
  p.report_pose(1, {9.0, 1.5, 0.0}, 0.0);
  p.plan(0.0);
  ASSERT_TRUE(p.task(0).has_value());
  ASSERT_TRUE(p.task(1).has_value());
  EXPECT_LT(p.task(0)->target.x, 6.0);  // the west end to the west robot
  EXPECT_GT(p.task(1)->target.x, 6.0);
  // Robot 1 scans its end and reports; robot 0 falls silent.
  scan_end(p, 1, p.task(1)->target.x, true, 10.0);
  p.plan(10.0);
  ASSERT_TRUE(p.task(0).has_value());
  const double deadline = p.task(0)->deadline;
  EXPECT_TRUE(p.expire(deadline - 1.0).empty());
  p.report_pose(1, {9.0, 1.5, 0.0}, deadline + 1.0);
  const auto lost = p.expire(deadline + 1.0);
  ASSERT_EQ(lost, std::vector<int>{0});
  EXPECT_TRUE(p.lost(0));
  EXPECT_FALSE(p.task(0).has_value());
  p.plan(deadline + 1.0);
  // The west end is robot 1's now; the lost robot gets nothing until it reports again.
  ASSERT_TRUE(p.task(1).has_value());
  EXPECT_LT(p.task(1)->target.x, 6.0);
  EXPECT_FALSE(p.task(0).has_value());
  p.report_pose(0, {3.0, 1.5, geometry::kPi}, deadline + 2.0);
  EXPECT_FALSE(p.lost(0));
}

TEST(ExplorationPlanner, AnAreaThatFailsTwiceIsGivenUp) {
  ExplorationPlanner p(corridor_options(), {"rosi-1"});
  seed_middle(p, 0.0);
  scan_end(p, 0, 9.0, true, 0.0);  // only the west end is left
  p.report_pose(0, {3.0, 1.5, geometry::kPi}, 0.0);
  p.plan(0.0);
  ASSERT_TRUE(p.task(0).has_value());
  // Every target fails: no position is handed out more than twice, and the planner runs out.
  std::vector<std::pair<Eigen::Vector2d, int>> handed;
  int k = 0;
  for (; k < 200 && p.task(0); ++k) {
    const Eigen::Vector2d at(p.task(0)->target.x, p.task(0)->target.y);
    bool found = false;
    for (auto& [pos, n] : handed)
      if ((pos - at).norm() < 1e-9) {
        ++n;
        found = true;
        EXPECT_LE(n, 2) << "position " << at.transpose() << " handed out a third time";
      }
    if (!found) handed.push_back({at, 1});
    p.report_failure(0, p.task(0)->id, 1.0 + k);
    p.plan(1.0 + k);
  }
  EXPECT_FALSE(p.task(0).has_value());
  EXPECT_GT(k, 2);
  EXPECT_TRUE(p.finished());
  // A failure report for an old task changes nothing.
  p.report_failure(0, 999999, 500.0);
}

TEST(ExplorationPlanner, HeldTargetsNeverOverlapAcrossReplans) {
  ExplorationOptions o = corridor_options();
  ExplorationPlanner p(o, {"a", "b", "c", "d"});
  seed_middle(p, 0.0);
  const double xs[4] = {3.0, 4.0, 8.0, 9.0};
  for (int r = 0; r < 4; ++r) p.report_pose(r, {xs[r], 1.5, 0.0}, 0.0);
  for (int k = 0; k < 5; ++k) {
    p.plan(k);  // throws std::logic_error on overlap
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        if (!p.task(a) || !p.task(b)) continue;
        EXPECT_FALSE(
            targets_overlap(p.task(a)->target, p.task(b)->target, o.allocation.min_separation));
      }
  }
}

TEST(ExplorationPlanner, RobotsInUnseenSpaceFirstScanWhereTheyStandLookingDifferentWays) {
  ExplorationOptions o = corridor_options();
  o.grid.width = 20.0;
  o.grid.height = 20.0;
  ExplorationPlanner p(o, {"a", "b"});
  p.report_pose(0, {5.0, 5.0, 0.0}, 0.0);
  p.report_pose(1, {6.0, 5.0, 0.0}, 0.0);
  const auto tasks = p.plan(0.0);
  ASSERT_EQ(tasks.size(), 2u);
  for (const auto& t : tasks) EXPECT_LT(t.path_length, 0.2) << t.robot;
  // The second view is worth most where the first does not look.
  EXPECT_GT(std::abs(geometry::wrap_angle(tasks[0].target.yaw - tasks[1].target.yaw)), 1.0);
}

TEST(ExplorationPlanner, PlansBetweenScansReuseWhatTheGridGaveAndAScansMissedViewIsNotRepeated) {
  ExplorationPlanner p(corridor_options(), {"rosi-1"});
  seed_middle(p, 0.0);
  p.report_pose(0, {3.0, 1.5, geometry::kPi}, 0.0);
  p.plan(0.0);
  ASSERT_TRUE(p.task(0).has_value());
  const std::size_t full = p.full_plans();
  for (int k = 1; k <= 5; ++k) {
    p.report_pose(0, {3.0, 1.5, geometry::kPi}, k);  // the same cell: nothing new
    p.plan(k);
  }
  EXPECT_EQ(p.full_plans(), full);
  // The robot arrives and "scans" but sees nothing (an empty scan): the view's cells stay
  // unknown, become hidden, and the same target is not handed out again.
  const geometry::Pose2 target = p.task(0)->target;
  p.report_scanning(0, 6.0);
  p.add_scan(0, target, Eigen::Vector3d(target.x, target.y, 0.6), {}, 7.0);
  std::size_t hidden = 0;
  for (const auto h : p.hidden()) hidden += h;
  EXPECT_GE(hidden, static_cast<std::size_t>(corridor_options().candidates.min_gain_cells));
  p.plan(7.0);
  EXPECT_GT(p.full_plans(), full);
  if (p.task(0)) {
    EXPECT_FALSE(std::hypot(p.task(0)->target.x - target.x, p.task(0)->target.y - target.y) <
                     1e-6 &&
                 std::abs(geometry::wrap_angle(p.task(0)->target.yaw - target.yaw)) < 1e-6);
  }
}

TEST(ExplorationPlanner, ABumpMarksItsContactOccupied) {
  ExplorationPlanner p(corridor_options(), {"rosi-1"});
  seed_middle(p, 0.0);
  p.report_pose(0, {3.0, 1.5, 0.0}, 0.0);
  p.plan(0.0);
  ASSERT_TRUE(p.task(0).has_value());
  const Eigen::Vector2d contact(6.0, 1.5);
  const Eigen::Vector2i c = p.grid().cell_of(contact);
  ASSERT_EQ(p.grid().state(c.x(), c.y()), CellState::free);
  p.report_failure(0, p.task(0)->id, 1.0, contact);
  EXPECT_EQ(p.grid().state(c.x(), c.y()), CellState::occupied);
  // No contact (a stall), no change elsewhere.
  const std::size_t occupied = p.grid().count(CellState::occupied);
  p.plan(1.0);
  if (p.task(0)) p.report_failure(0, p.task(0)->id, 2.0);
  EXPECT_EQ(p.grid().count(CellState::occupied), occupied);
}

}  // namespace exploration_planner_test
}  // namespace comap::master::exploration
