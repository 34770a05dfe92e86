#pragma once
// Frontiers (Yamauchi 1997): the known free cells that touch unknown space (a 4-neighbour is
// unknown), grouped into 8-connected clusters; clusters smaller than min_cells are dropped
// (a single unseen cell behind a table leg is not worth a trip).
#include <Eigen/Core>
#include <vector>

#include "occupancy_grid.h"

namespace comap::master::exploration {

struct Frontier {
  std::vector<Eigen::Vector2i> cells;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // world xy, metres
};

std::vector<Frontier> extract_frontiers(const OccupancyGrid& grid, int min_cells = 3);

// True when (ix, iy) is a frontier cell.
bool is_frontier_cell(const OccupancyGrid& grid, int ix, int iy);

}  // namespace comap::master::exploration
