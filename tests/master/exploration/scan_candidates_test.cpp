#include "exploration/scan_candidates.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace comap::master::exploration {
namespace scan_candidates_test {

// A 10 m x 10 m grid of 0.1 m cells, all unknown.
OccupancyGrid empty_grid() {
  GridOptions o;
  o.width = 10.0;
  o.height = 10.0;
  return OccupancyGrid(o);
}

CandidateOptions east_view() {
  CandidateOptions o;
  o.gain_range = 4.0;
  o.min_gain_cells = 1;
  return o;
}

bool has(const std::vector<int>& cells, int i) {
  return std::binary_search(cells.begin(), cells.end(), i);
}

TEST(ScanCandidates, AWallOfDiagonalCellsHasNoHolesForTheRays) {
  OccupancyGrid g = empty_grid();
  // A staircase wall x + y = 60 (cells touching only at their corners), 2 m from the pose.
  for (int k = 0; k <= 60; ++k) g.set(k, 60 - k, CellState::occupied);
  const geometry::Pose2 pose{1.05, 1.05, geometry::kPi / 4};  // looking at the wall
  const auto cells = visible_unknown(g, pose, east_view());
  ASSERT_FALSE(cells.empty());
  for (const int i : cells) {
    const int ix = i % g.nx(), iy = i / g.nx();
    EXPECT_LT(ix + iy, 60) << "ray passed the wall at (" << ix << ", " << iy << ")";
  }
}

TEST(ScanCandidates, TheFanLeavesItsMarginOutAndTheRangeStopsAtTheGridsMaxRange) {
  OccupancyGrid g = empty_grid();
  CandidateOptions o = east_view();
  o.gain_range = 9.0;  // beyond the grid's max_range (8 m)
  const geometry::Pose2 pose{0.05, 5.05, 0.0};
  const auto cells = visible_unknown(g, pose, o);
  for (const int i : cells) {
    const Eigen::Vector2d c = g.centre(i % g.nx(), i / g.nx());
    const Eigen::Vector2d d = c - Eigen::Vector2d(pose.x, pose.y);
    EXPECT_LE(d.norm(), g.options().max_range + 0.1);
    if (d.norm() > 1.0) {
      EXPECT_LE(std::abs(std::atan2(d.y(), d.x())), 46.0 * geometry::kDeg + 0.1 / d.norm())
          << "cell at " << c.transpose()
          << " is in the margin of the 100 deg fan (its 46 rays reach -46..44 deg)";
    }
  }
  // The fan's rays do reach out to 8 m straight ahead.
  EXPECT_TRUE(has(cells, g.index(g.cell_of({7.9, 5.05}).x(), g.cell_of({7.9, 5.05}).y())));
  EXPECT_FALSE(has(cells, g.index(g.cell_of({8.3, 5.05}).x(), g.cell_of({8.3, 5.05}).y())));
}

TEST(ScanCandidates, CellsAScanLeftUnknownAreNeverPredictedFromThereAgain) {
  OccupancyGrid g = empty_grid();
  const CandidateOptions o = east_view();
  const geometry::Pose2 pose{1.05, 5.05, 0.0};
  const auto before = visible_unknown(g, pose, o);
  // A "scan" that reveals only the near half of the view: the rest stays unknown.
  for (const int i : before) {
    const int ix = i % g.nx(), iy = i / g.nx();
    if (g.centre(ix, iy).x() < 3.0) g.set(ix, iy, CellState::free);
  }
  HiddenCells hidden;
  const std::size_t marked = mark_hidden(g, pose, o, hidden);
  EXPECT_GT(marked, 100u);
  EXPECT_TRUE(visible_unknown(g, pose, o, hidden).empty());
  // A second scan of the same view marks nothing new, and the candidate is gone.
  EXPECT_EQ(mark_hidden(g, pose, o, hidden), 0u);
  CostGrid costs;
  costs.nx = g.nx();
  costs.ny = g.ny();
  costs.cost.assign(static_cast<std::size_t>(g.nx()) * g.ny(), 1.0f);
  const auto here = candidates_at(g, {g.cell_of({pose.x, pose.y})}, o, hidden);
  for (const auto& c : here)
    EXPECT_GT(std::abs(geometry::wrap_angle(c.pose.yaw - pose.yaw)), 0.1)
        << "the scanned view is offered again with " << c.visible.size() << " cells";
  // Hidden cells do not stop rays: from elsewhere the cells behind them still count.
  // (Out of the first view's 4 m: east of x = 5.1 near y = 5.)
  const geometry::Pose2 other{2.05, 3.55, geometry::kPi / 4};
  const auto from_other = visible_unknown(g, other, o, hidden);
  for (const int i : from_other) EXPECT_FALSE(hidden[i]);
  bool beyond = false;
  for (const int i : from_other) {
    const Eigen::Vector2d c = g.centre(i % g.nx(), i / g.nx());
    beyond |= c.x() > 5.2 && std::abs(c.y() - 5.05) < 0.5;
  }
  EXPECT_TRUE(beyond);
}

TEST(ScanCandidates, VisibleUnknownIsTheCandidatesOwnSet) {
  OccupancyGrid g = empty_grid();
  for (int k = 20; k < 80; ++k) g.set(k, 70, CellState::occupied);
  CostGrid costs;
  costs.nx = g.nx();
  costs.ny = g.ny();
  costs.cost.assign(static_cast<std::size_t>(g.nx()) * g.ny(), 1.0f);
  const auto cands = candidates_at(g, {{50, 50}, {23, 31}}, east_view());
  ASSERT_EQ(cands.size(), 16u);
  for (const auto& c : cands) EXPECT_EQ(visible_unknown(g, c.pose, east_view()), c.visible);
}

TEST(ScanCandidates, RejectsAMarginThatLeavesNoFan) {
  CandidateOptions o;
  o.fan_margin_degrees = 50.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.fan_margin_degrees = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace scan_candidates_test
}  // namespace comap::master::exploration
