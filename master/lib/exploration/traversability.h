#pragma once
// Where the centre of a round robot may be, and what a grid step costs there.
//
// A cell is traversable when it is known free and no cell that is occupied or unknown lies
// within robot_radius of its centre (Euclidean distance transform of the non-free cells,
// Felzenszwalb-Huttenlocher as OpenCV computes it): the robot fits, and it never drives into
// space nobody has seen. Traversable cells closer than comfort_radius to a non-free cell cost
// more, linearly up to 1 + wall_penalty at robot_radius, so paths keep to the middle of
// corridors and doorways, where drifting odometry is least likely to touch a wall. Blocked
// cells cost +infinity; every other cost is >= 1 (A*'s octile heuristic stays admissible).
#include <vector>

#include "occupancy_grid.h"

namespace comap::master::exploration {

struct TraversabilityOptions {
  double robot_radius = 0.25;   // metres
  double comfort_radius = 0.6;  // metres, >= robot_radius
  double wall_penalty = 4.0;    // extra cost factor at robot_radius

  void validate() const;
};

struct CostGrid {
  int nx = 0, ny = 0;
  std::vector<float> cost;  // per cell, +inf where blocked
  bool traversable(int ix, int iy) const {
    return ix >= 0 && iy >= 0 && ix < nx && iy < ny && cost[iy * nx + ix] < 1e30f;
  }
};

CostGrid traversability(const OccupancyGrid& grid, const TraversabilityOptions& options);

}  // namespace comap::master::exploration
