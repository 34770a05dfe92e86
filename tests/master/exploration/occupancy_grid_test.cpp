#include "exploration/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace comap::master::exploration {
namespace occupancy_grid_test {

GridOptions small_grid() {
  GridOptions o;
  o.origin = {0.0, 0.0};
  o.width = 6.0;
  o.height = 4.0;
  o.resolution = 0.1;
  return o;
}

TEST(OccupancyGrid, AWallInTheBandIsOccupiedAndTheRaysBeforeItAreFree) {
  OccupancyGrid g(small_grid());
  const Eigen::Vector3d o(1.05, 2.05, 0.6);
  std::vector<Eigen::Vector3f> pts;
  for (double y = 1.5; y <= 2.6; y += 0.02) pts.emplace_back(4.05f, static_cast<float>(y), 0.6f);
  g.integrate(o, pts);
  const auto wall = g.cell_of({4.05, 2.05});
  EXPECT_EQ(g.state(wall.x(), wall.y()), CellState::occupied);
  for (double x = 1.15; x < 3.95; x += 0.1) {
    const auto c = g.cell_of({x, 2.05});
    EXPECT_EQ(g.state(c.x(), c.y()), CellState::free) << x;
  }
  const auto behind = g.cell_of({4.55, 2.05});
  EXPECT_EQ(g.state(behind.x(), behind.y()), CellState::unknown);
  const auto aside = g.cell_of({2.05, 0.35});
  EXPECT_EQ(g.state(aside.x(), aside.y()), CellState::unknown);
}

TEST(OccupancyGrid, RaysAboveTheBandNeverClearWhatLiesUnderThem) {
  OccupancyGrid g(small_grid());
  const Eigen::Vector3d o(1.05, 2.05, 0.6);
  // A desk at x = 3: its side hit in the band...
  g.integrate(o, {Eigen::Vector3f(3.05f, 2.05f, 0.5f)});
  const auto desk = g.cell_of({3.05, 2.05});
  ASSERT_EQ(g.state(desk.x(), desk.y()), CellState::occupied);
  // ...then many rays over it to the ceiling at 2.6 m, 5 m away.
  std::vector<Eigen::Vector3f> ceiling(50, Eigen::Vector3f(5.55f, 2.05f, 2.6f));
  for (int k = 0; k < 5; ++k) g.integrate(o, ceiling);
  EXPECT_EQ(g.state(desk.x(), desk.y()), CellState::occupied);
  // The ray left the band (1.2 m) at t = 0.6 / 2.0 of its 4.5 m: 1.35 m from the sensor.
  const auto near = g.cell_of({1.95, 2.05});
  EXPECT_EQ(g.state(near.x(), near.y()), CellState::free);
}

TEST(OccupancyGrid, FloorReturnsClearTheirCellAndOneScanCountsOncePerCell) {
  OccupancyGrid g(small_grid());
  const Eigen::Vector3d o(1.05, 2.05, 0.6);
  std::vector<Eigen::Vector3f> floor(100, Eigen::Vector3f(2.55f, 2.05f, 0.003f));
  g.integrate(o, floor);
  const auto c = g.cell_of({2.55, 2.05});
  EXPECT_EQ(g.state(c.x(), c.y()), CellState::free);
  EXPECT_FLOAT_EQ(g.log_odds(c.x(), c.y()), g.options().miss);
}

TEST(OccupancyGrid, RejectsBadOptions) {
  GridOptions o = small_grid();
  o.resolution = 0.0;
  EXPECT_THROW(OccupancyGrid{o}, std::invalid_argument);
  o = small_grid();
  o.obstacle_max_z = 0.01;
  EXPECT_THROW(OccupancyGrid{o}, std::invalid_argument);
}

}  // namespace occupancy_grid_test
}  // namespace comap::master::exploration
