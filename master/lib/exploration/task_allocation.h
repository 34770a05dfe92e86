#pragma once
// Which robot scans where next.
//
// Targets overlap when their positions are closer than min_separation (two robots would
// stand on each other); no allocation ever gives two robots overlapping targets, nor a
// target overlapping a `fixed` one (held by a robot that is not re-allocated now).
//
// `greedy` (Yamauchi 1998, frontier-based exploration per robot): each robot in turn takes the
// candidate it reaches at least cost (its nearest frontier view), ties to the larger gain,
// ignoring what the others will see.
//
// `coordinated`: a sequential auction with the overlap of views penalised (Burgard, Moors,
// Stachniss, Schneider 2005, "Coordinated multi-robot exploration", Alg. 1, with the
// utility reduction made exact): each round, every unassigned robot bids on every candidate
//     score(r, c) = new(c) * cell_area / (scan_seconds + cost_r(c) / speed)
// where new(c) counts the candidate's visible unknown cells not already claimed by targets
// assigned earlier (or fixed), i.e. expected new surface per second of the robot's time; the
// best (robot, candidate) pair wins, its cells are claimed, and the next round bids again.
// A robot's own current target bids keep_bonus times higher, so a re-plan does not make it
// dither between equal targets. Why not an optimal assignment (Hungarian): it needs one
// independent value per (robot, target) pair, and the value of a target is exactly what
// depends on the others' targets (two views of the same room); the auction discounts that
// overlap, the assignment cannot express it. With at most a few robots the rounds are cheap.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "geometry/planar_pose.h"
#include "scan_candidates.h"

namespace comap::master::exploration {

enum class Allocator { coordinated, greedy };
const char* to_string(Allocator allocator);
// "coordinated" or "greedy"; throws std::invalid_argument naming the text otherwise.
Allocator parse_allocator(const std::string& text);

struct AllocationOptions {
  double min_separation = 0.6;  // metres between any two held targets (2 bodies + 0.1)
  double speed = 0.5;           // m/s, to turn path cost into time
  double scan_seconds = 6.0;
  double cell_area = 0.01;  // m^2 (resolution^2)
  int min_gain_cells = 60;  // a target must still reveal this many cells
  double keep_bonus = 1.25;

  void validate() const;
};

struct AllocationRobot {
  const std::vector<double>* cost = nullptr;  // cost_field from the robot's cell, per grid cell
  int current = -1;                           // candidate index of the target it holds, or -1
};

bool targets_overlap(const geometry::Pose2& a, const geometry::Pose2& b, double min_separation);

// One candidate index per robot (-1: nothing worth doing that overlaps nobody).
std::vector<int> allocate(Allocator allocator, const std::vector<ScanCandidate>& candidates,
                          int grid_width, const std::vector<AllocationRobot>& robots,
                          const std::vector<geometry::Pose2>& fixed_targets,
                          const std::vector<int>& fixed_claimed_cells,
                          const AllocationOptions& options);

}  // namespace comap::master::exploration
