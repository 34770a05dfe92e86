#pragma once
// The master's side of the cooperation loop: it keeps the occupancy grid from the scans that
// arrive, and holds at most one task per slave: "drive to this pose along these waypoints and
// scan there". It re-plans when a scan arrives, when a slave reports failure (the target's
// area counts a failure; after max_target_failures it is given up) and when a task times out
// (no scan before its deadline: the slave is taken as lost, its task released for the
// others, and it gets no task until it reports again). Every plan is checked: no two held
// targets overlap (task_allocation.h), or plan() throws std::logic_error.
//
// A plan: the traversability of the grid (traversability.h; the floor within
// footprint_radius of every reported robot pose is taken as free where nothing was seen: the
// robot stands there, its body is 0.25 m, and at the start nothing has been scanned yet;
// a cell once seen occupied stays as the scans say), each active robot's cost field
// from its estimated cell, the scan candidates (scan_candidates.h) minus the given-up areas,
// then the allocator over the robots that may be re-allocated: `coordinated` re-auctions
// every robot that is not scanning (a scan that arrived changes what everyone's target is
// worth); `greedy` keeps a robot's target until it is done or no longer worth a scan. A robot
// whose new target equals its current one keeps its task (same id); otherwise it gets a new
// task with an A* path. The planner uses only what the robots report (estimated poses, scan
// points at the estimated pose), never the truth.
//
// Hidden cells (scan_candidates.h): after each scan, the cells its target's view was
// predicted to reveal but that stayed unknown count for nothing from then on.
// A failure may come with the point where the robot's bumper touched something
// (report_failure's contact, at the robot's estimated pose): that cell is marked occupied, as
// a scan's hit would, so the next path keeps the robot's radius from it.
//
// Cost: what a plan computes from the grid alone (traversability, the lattice candidates, the
// robots' cost fields per start cell) is kept while the grid's version and the hidden cells
// stay; a plan between two scans only sweeps the cells the robots stand on and re-runs the
// allocation.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frontiers.h"
#include "geometry/planar_pose.h"
#include "grid_path.h"
#include "occupancy_grid.h"
#include "scan_candidates.h"
#include "task_allocation.h"
#include "traversability.h"

namespace comap::master::exploration {

struct ExplorationOptions {
  GridOptions grid;
  TraversabilityOptions traversability;
  CandidateOptions candidates;
  AllocationOptions allocation;
  Allocator allocator = Allocator::coordinated;
  double waypoint_spacing = 0.5;  // metres between waypoints of a task's path
  double timeout_factor = 3.0;    // deadline: factor x expected drive time + scan + slack
  double timeout_slack = 20.0;    // seconds
  int max_target_failures = 2;    // an area that failed this often is given up
  double failure_radius = 0.6;    // metres: failures within it count for the same area
  double footprint_radius = 0.4;  // metres of floor taken as free around a reported pose

  void validate() const;
};

struct Task {
  std::uint64_t id = 0;
  int robot = -1;
  geometry::Pose2 target;
  std::vector<Eigen::Vector2d> waypoints;  // from the robot's cell to the target, world xy
  double path_length = 0.0;                // metres
  double issued_at = 0.0, deadline = 0.0;  // seconds
  std::size_t expected_cells = 0;          // unknown cells the target's view holds
};

class ExplorationPlanner {
 public:
  ExplorationPlanner(const ExplorationOptions& options, std::vector<std::string> robot_ids);

  // A heartbeat: the robot's estimated pose (revives a robot taken as lost).
  void report_pose(int robot, const geometry::Pose2& estimate, double now);
  // The robot stands at its target and scans: its task is no longer re-allocated.
  void report_scanning(int robot, double now);
  // A scan arrived, points in the world frame at the pose the robot estimated: fused into
  // the grid; the robot's task is done.
  void add_scan(int robot, const geometry::Pose2& estimate, const Eigen::Vector3d& sensor_origin,
                const std::vector<Eigen::Vector3f>& points, double now);
  // The robot could not reach its target (blocked, no progress): counted against the area.
  // contact: where the robot touched an obstacle (world xy at its estimate), when it did.
  void report_failure(int robot, std::uint64_t task_id, double now,
                      const std::optional<Eigen::Vector2d>& contact = std::nullopt);
  // Releases the tasks whose deadline passed; returns the robots now taken as lost.
  std::vector<int> expire(double now);
  // Re-plans: the tasks issued this call (new ids). Throws std::logic_error when two held
  // targets would overlap.
  std::vector<Task> plan(double now);

  const std::optional<Task>& task(int robot) const { return robots_[robot].task; }
  bool lost(int robot) const { return robots_[robot].lost; }
  // No task held and no candidate left for any active robot (after the last plan).
  bool finished() const;
  const OccupancyGrid& grid() const { return grid_; }
  std::size_t num_robots() const { return robots_.size(); }
  const std::string& robot_id(int robot) const { return robots_[robot].id; }
  std::size_t last_candidates() const { return last_candidates_; }
  const HiddenCells& hidden() const { return hidden_; }
  // Plans that recomputed the grid's traversability and lattice candidates (the rest reused).
  std::size_t full_plans() const { return full_plans_; }

 private:
  struct Robot {
    std::string id;
    std::optional<geometry::Pose2> estimate;
    std::optional<Task> task;
    bool scanning = false;
    bool lost = false;
  };
  struct FailedArea {
    Eigen::Vector2d centre;
    int failures = 0;
  };
  void mark_footprint(const geometry::Pose2& pose);
  bool given_up(const geometry::Pose2& pose) const;
  void check_no_overlap() const;

  ExplorationOptions options_;
  OccupancyGrid grid_;
  HiddenCells hidden_;
  std::uint64_t hidden_version_ = 0;
  // What the last full plan computed from the grid (valid for cache_version_ / cache_hidden_).
  struct Cache {
    bool valid = false;
    std::uint64_t version = 0, hidden_version = 0;
    CostGrid costs;
    std::vector<Eigen::Vector2i> positions;                   // lattice positions near frontiers
    std::vector<ScanCandidate> candidates;                    // at those positions
    std::vector<std::pair<int, std::vector<double>>> fields;  // cost field per start cell index
  } cache_;
  std::size_t full_plans_ = 0;
  std::vector<Robot> robots_;
  std::vector<FailedArea> failed_;
  std::uint64_t next_task_id_ = 1;
  std::size_t last_candidates_ = 0;
  bool planned_ = false;
};

}  // namespace comap::master::exploration
