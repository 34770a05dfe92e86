#pragma once
// Candidate scan poses and what each is expected to reveal.
//
// Positions: traversable cells on a lattice of `spacing` metres that lie within
// `frontier_reach` of a frontier cell, plus the cells the robots stand on (a robot may scan
// where it is). Headings: `headings` evenly spaced yaws. Expected new surface of a pose: the
// unknown cells a RoSi there would make known, counted by 2D visibility in the occupancy grid:
// rays every ray_step over the scanner's horizontal fan (fan_degrees about the heading, less
// fan_margin_degrees on each side) out to gain_range (within the range the grid takes returns
// from), each stopping at the first occupied cell and where it would pass diagonally between
// two cells of which one is occupied (a wall drawn as a staircase of cells has no holes for a
// ray to slip through); the unknown cells the rays cross, hidden ones (below) left out, are
// the pose's `visible` set (each once). Unknown space is where the unseen surfaces are (its walls,
// furniture, floor), so the cells stand in for the surface a scan adds; a cell is area,
// resolution^2. A pose with fewer than min_gain_cells is not a candidate.
//
// Hidden cells: the 2D rays are a model of a 3D scan and the grid's band rule
// (occupancy_grid.h), and the two do not always agree: a return beyond the range clears
// nothing, a surface the band rule did not mark leaves a gap in a wall. A cell that a scan was
// predicted to reveal (this rule, on the grid after the scan, from the pose the robot reported)
// but that the scan left unknown is `hidden` (mark_hidden): it counts for nothing until some
// scan makes it known (rays pass it: it may be hidden from one place only). So a view the
// scans cannot deliver is never predicted twice, and the planner never sends a robot back.
#include <Eigen/Core>
#include <cstdint>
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
  // Left out of the fan on each side: a robot stands at its target within the follower's yaw
  // tolerance (3 deg) and a few cm, and the fan's very edge holds only its horizontal beams.
  double fan_margin_degrees = 5.0;
  double gain_range = 6.0;  // metres
  double ray_step_degrees = 2.0;
  int min_gain_cells = 60;  // 0.6 m^2 at 0.1 m cells

  double gain_fan_degrees() const { return fan_degrees - 2.0 * fan_margin_degrees; }

  void validate() const;
};

struct ScanCandidate {
  geometry::Pose2 pose;
  Eigen::Vector2i cell = Eigen::Vector2i::Zero();
  std::vector<int> visible;  // unknown cell indices a scan here is expected to see
};

// Per grid cell, 1 where hidden (empty: none is).
using HiddenCells = std::vector<std::uint8_t>;

std::vector<ScanCandidate> scan_candidates(const OccupancyGrid& grid, const CostGrid& costs,
                                           const std::vector<Eigen::Vector2i>& robot_cells,
                                           const CandidateOptions& options,
                                           const HiddenCells& hidden = {});

// The two halves of scan_candidates: the lattice positions near frontiers (robot cells not
// included), and the candidates (every heading worth min_gain_cells) at given positions.
std::vector<Eigen::Vector2i> candidate_positions(const OccupancyGrid& grid, const CostGrid& costs,
                                                 const CandidateOptions& options);
std::vector<ScanCandidate> candidates_at(const OccupancyGrid& grid,
                                         const std::vector<Eigen::Vector2i>& positions,
                                         const CandidateOptions& options,
                                         const HiddenCells& hidden = {});

// The unknown cells a scan at `pose` is expected to see (the rule above).
std::vector<int> visible_unknown(const OccupancyGrid& grid, const geometry::Pose2& pose,
                                 const CandidateOptions& options, const HiddenCells& hidden = {});

// After a scan from `pose` was fused into `grid`: marks hidden the cells still predicted
// visible from there (they are all unknown). Returns how many were marked. hidden is sized to
// the grid on first use.
std::size_t mark_hidden(const OccupancyGrid& grid, const geometry::Pose2& pose,
                        const CandidateOptions& options, HiddenCells& hidden);

}  // namespace comap::master::exploration
