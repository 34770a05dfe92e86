#pragma once
// Candidate scan poses and what each is expected to reveal.
//
// Positions: traversable cells on a lattice of `spacing` metres that lie within
// `frontier_reach` of a frontier cell, plus the cells the robots stand on (a robot may scan
// where it is). Headings: `headings` evenly spaced yaws. Expected new surface of a pose: the
// unknown cells a RoSi there would see, counted by 2D visibility in the occupancy grid: rays
// every ray_step over the scanner's horizontal fan (fan_degrees about the heading) out to
// gain_range, each stopping at the first occupied cell; the unknown cells the rays cross are
// the pose's `visible` set (each once). Unknown space is where the unseen surfaces are (its
// walls, furniture, floor), so the cells stand in for the surface a scan adds; a cell is
// area, resolution^2. A pose with fewer than min_gain_cells is not a candidate.
#include <Eigen/Core>
#include <vector>

#include "geometry/planar_pose.h"
#include "occupancy_grid.h"
#include "traversability.h"

namespace comap::master::exploration {

struct CandidateOptions {
  double spacing = 0.5;         // lattice, metres
  double frontier_reach = 3.0;  // metres from a frontier cell
  int headings = 8;             // yaws per position
  double fan_degrees = 100.0;   // the RoSi's fan (range/range_image.h RosiModel)
  double gain_range = 6.0;      // metres
  double ray_step_degrees = 2.0;
  int min_gain_cells = 60;  // 0.6 m^2 at 0.1 m cells

  void validate() const;
};

struct ScanCandidate {
  geometry::Pose2 pose;
  Eigen::Vector2i cell = Eigen::Vector2i::Zero();
  std::vector<int> visible;  // unknown cell indices a scan here is expected to see
};

std::vector<ScanCandidate> scan_candidates(const OccupancyGrid& grid, const CostGrid& costs,
                                           const std::vector<Eigen::Vector2i>& robot_cells,
                                           const CandidateOptions& options);

// The unknown cells a scan at `pose` is expected to see (the rule above).
std::vector<int> visible_unknown(const OccupancyGrid& grid, const geometry::Pose2& pose,
                                 const CandidateOptions& options);

}  // namespace comap::master::exploration
