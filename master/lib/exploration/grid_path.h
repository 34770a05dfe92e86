#pragma once
// Shortest paths on a cost grid, 8-connected without cutting corners (a diagonal step needs
// both orthogonal neighbours traversable). The step from cell a to its neighbour b costs
// |a - b| * resolution * (cost(a) + cost(b)) / 2 (length times the mean cell cost).
//
// A* (Hart, Nilsson, Raphael 1968) with the octile distance times the least cell cost (1) as
// heuristic: admissible and consistent, so the first time the goal is expanded its cost is
// optimal. cost_field is Dijkstra from one start to every cell: the path costs the allocator
// compares for every robot and every candidate at once.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "traversability.h"

namespace comap::master::exploration {

struct GridPath {
  std::vector<Eigen::Vector2i> cells;  // start to goal, both included
  double cost = 0.0;                   // metres times cell cost
};

std::optional<GridPath> astar(const CostGrid& grid, const Eigen::Vector2i& start,
                              const Eigen::Vector2i& goal, double resolution);

// Cost from start to every cell (+inf where unreachable).
std::vector<double> cost_field(const CostGrid& grid, const Eigen::Vector2i& start,
                               double resolution);

// The traversable cell nearest to c within max_cells (Chebyshev rings), or nullopt: a robot
// whose estimate sits in a blocked cell (next to a wall) starts from there.
std::optional<Eigen::Vector2i> nearest_traversable(const CostGrid& grid, const Eigen::Vector2i& c,
                                                   int max_cells);

}  // namespace comap::master::exploration
