#include "traversability.h"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace comap::master::exploration {

void TraversabilityOptions::validate() const {
  if (!(robot_radius > 0.0))
    throw std::invalid_argument("traversability: robot_radius must be > 0");
  if (!(comfort_radius >= robot_radius))
    throw std::invalid_argument("traversability: comfort_radius must be >= robot_radius");
  if (!(wall_penalty >= 0.0))
    throw std::invalid_argument("traversability: wall_penalty must be >= 0");
}

CostGrid traversability(const OccupancyGrid& grid, const TraversabilityOptions& options) {
  options.validate();
  const int nx = grid.nx(), ny = grid.ny();
  // distanceTransform measures to the nearest zero pixel: non-free cells are 0.
  cv::Mat free_mask(ny, nx, CV_8U);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
      free_mask.at<std::uint8_t>(iy, ix) = grid.state(ix, iy) == CellState::free ? 255 : 0;
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double res = grid.options().resolution;
  CostGrid out;
  out.nx = nx;
  out.ny = ny;
  out.cost.assign(static_cast<std::size_t>(nx) * ny, std::numeric_limits<float>::infinity());
  const double span = std::max(options.comfort_radius - options.robot_radius, 1e-9);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      // The distance from the cell centre to the nearest non-free cell's nearest edge.
      const double d = (dist.at<float>(iy, ix) - 0.5) * res;
      if (grid.state(ix, iy) != CellState::free || d < options.robot_radius - 1e-6) continue;
      const double closeness = std::clamp((options.comfort_radius - d) / span, 0.0, 1.0);
      out.cost[iy * nx + ix] = static_cast<float>(1.0 + options.wall_penalty * closeness);
    }
  return out;
}

}  // namespace comap::master::exploration
